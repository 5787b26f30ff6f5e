#include "bondline/agents/control/thrust_attitude_mapping.hpp"

#include <algorithm>
#include <cmath>

namespace bondline::control {

ThrustAttitudeMapping::ThrustAttitudeMapping(const PositionControlParameters& parameters, double mass,
                                             double max_thrust, double gravity)
    : parameters_(parameters), mass_(mass), max_thrust_(max_thrust), gravity_(gravity) {}

Result<ThrustAttitudeSetpoint, ControlCode> ThrustAttitudeMapping::update(const Quaternion& attitude,
                                                                          const Vector3& acceleration_setpoint,
                                                                          double yaw_setpoint) const {
  if (!attitude.coeffs().allFinite() || !acceleration_setpoint.allFinite() || !std::isfinite(yaw_setpoint)) {
    return failure(ControlCode::non_finite_input);
  }
  // Specific force the rotors must provide; never let it point down.
  Vector3 specific_force = acceleration_setpoint + Vector3(0.0, 0.0, gravity_);
  specific_force.z() = std::max(specific_force.z(), 0.1 * gravity_);
  const double horizontal = specific_force.head<2>().norm();
  const double max_horizontal = specific_force.z() * std::tan(parameters_.max_tilt);
  if (horizontal > max_horizontal) specific_force.head<2>() *= max_horizontal / horizontal;

  const Vector3 body_z = specific_force.normalized();
  const Vector3 heading(std::cos(yaw_setpoint), std::sin(yaw_setpoint), 0.0);
  Vector3 body_y = body_z.cross(heading);
  if (body_y.norm() < 1e-6) body_y = Vector3::UnitY();
  body_y.normalize();
  const Vector3 body_x = body_y.cross(body_z);
  Matrix3 rotation;
  rotation.col(0) = body_x;
  rotation.col(1) = body_y;
  rotation.col(2) = body_z;

  // Thrust along the current body axis, so tracking does not overshoot while tilting.
  const Vector3 current_z = attitude.normalized() * Vector3::UnitZ();
  const double projected = mass_ * specific_force.dot(current_z);
  const double thrust = std::clamp(projected, parameters_.min_thrust_fraction * max_thrust_,
                                   parameters_.max_thrust_fraction * max_thrust_);
  return ThrustAttitudeSetpoint{Quaternion(rotation).normalized(), thrust};
}

}  // namespace bondline::control
