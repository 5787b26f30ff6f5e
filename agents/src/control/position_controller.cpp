#include "bondline/agents/control/position_controller.hpp"

#include <algorithm>
#include <cmath>

namespace bondline::control {
namespace {

// Limits the horizontal part by norm (direction kept) and the vertical part per side.
Vector3 limitHorizontalVertical(Vector3 vector, double horizontal_max, double up_max, double down_max) {
  const double horizontal = vector.head<2>().norm();
  if (horizontal > horizontal_max) vector.head<2>() *= horizontal_max / horizontal;
  vector.z() = std::clamp(vector.z(), -down_max, up_max);
  return vector;
}

}  // namespace

Result<Vector3, ControlCode> PositionController::update(const TranslationalState& state,
                                                        const TranslationalSetpoint& setpoint) const {
  if (!state.position.allFinite() || !state.velocity.allFinite() || !setpoint.position.allFinite() ||
      !setpoint.velocity.allFinite()) {
    return {failure(ControlCode::non_finite_input), Vector3::Zero()};
  }
  const Vector3 velocity_setpoint =
      setpoint.velocity + parameters_.position_gain.cwiseProduct(setpoint.position - state.position);
  return limitHorizontalVertical(velocity_setpoint, parameters_.max_horizontal_speed, parameters_.max_ascent_speed,
                                 parameters_.max_descent_speed);
}

Result<Vector3, ControlCode> VelocityController::update(const Vector3& velocity, const Vector3& velocity_setpoint,
                                                        const Vector3& acceleration_feedforward, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) return {failure(ControlCode::non_positive_dt), Vector3::Zero()};
  if (!velocity.allFinite() || !velocity_setpoint.allFinite() || !acceleration_feedforward.allFinite()) {
    return {failure(ControlCode::non_finite_input), Vector3::Zero()};
  }
  const Vector3 error = velocity_setpoint - velocity;
  if (has_previous_) {
    // First-order filter on the error rate (10 ms), since velocity estimates are noisy.
    const double alpha = dt / (dt + 0.01);
    filtered_error_rate_ += alpha * ((error - previous_error_) / dt - filtered_error_rate_);
  }
  previous_error_ = error;
  has_previous_ = true;

  const Vector3 unsaturated = acceleration_feedforward + parameters_.velocity_gain.cwiseProduct(error) + integral_ +
                              parameters_.velocity_derivative_gain.cwiseProduct(filtered_error_rate_);
  const Vector3 limited =
      limitHorizontalVertical(unsaturated, parameters_.max_horizontal_acceleration,
                              parameters_.max_vertical_acceleration, parameters_.max_vertical_acceleration);
  // Conditional integration: an axis pushing further into its limit does not wind up.
  const Vector3 integral_before = integral_;
  for (int axis = 0; axis < 3; ++axis) {
    const bool saturated = std::abs(limited[axis] - unsaturated[axis]) > 1e-9;
    const bool winding = saturated && error[axis] * unsaturated[axis] > 0.0;
    if (!winding) {
      integral_[axis] = std::clamp(integral_[axis] + parameters_.velocity_integral_gain[axis] * error[axis] * dt,
                                   -parameters_.integral_limit, parameters_.integral_limit);
    }
  }
  if (!frozen_direction_.isZero()) {
    const Vector3 increment = integral_ - integral_before;
    integral_ -= increment.dot(frozen_direction_) * frozen_direction_;
  }
  return limited;
}

void VelocityController::setFrozenDirection(const Vector3& direction) {
  frozen_input_ = direction;
  frozen_direction_ = direction.allFinite() && direction.norm() > 1e-9 ? Vector3(direction.normalized()) : Vector3::Zero();
}

void VelocityController::reset() {
  integral_.setZero();
  previous_error_.setZero();
  filtered_error_rate_.setZero();
  has_previous_ = false;
}

}  // namespace bondline::control
