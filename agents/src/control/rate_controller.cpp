#include "bondline/agents/control/rate_controller.hpp"

#include <algorithm>
#include <cmath>

namespace bondline::control {

RateController::RateController(const AttitudeControlParameters& parameters, const Vector3& inertia_diagonal)
    : parameters_(parameters), inertia_(inertia_diagonal) {}

Result<Vector3, ControlCode> RateController::update(const Vector3& rate, const Vector3& rate_setpoint, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) return {failure(ControlCode::non_positive_dt), Vector3::Zero()};
  if (!rate.allFinite() || !rate_setpoint.allFinite()) return {failure(ControlCode::non_finite_input), Vector3::Zero()};
  const Vector3 error = rate_setpoint - rate;
  const Vector3 rate_derivative = has_previous_ ? Vector3((rate - previous_rate_) / dt) : Vector3::Zero();
  previous_rate_ = rate;
  has_previous_ = true;
  for (int axis = 0; axis < 3; ++axis) {
    integral_[axis] = std::clamp(integral_[axis] + parameters_.rate_integral_gain[axis] * error[axis] * dt,
                                 -parameters_.rate_integral_limit, parameters_.rate_integral_limit);
  }
  const Vector3 angular_acceleration = parameters_.rate_gain.cwiseProduct(error) + integral_ -
                                       parameters_.rate_derivative_gain.cwiseProduct(rate_derivative);
  const Vector3 angular_momentum = inertia_.cwiseProduct(rate);
  return Vector3(inertia_.cwiseProduct(angular_acceleration) + rate.cross(angular_momentum));
}

void RateController::reset() {
  integral_.setZero();
  previous_rate_.setZero();
  has_previous_ = false;
}

}  // namespace bondline::control
