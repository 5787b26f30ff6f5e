#include "bondline/agents/control/joint_servo_controller.hpp"

#include <algorithm>
#include <cmath>

namespace bondline::control {

JointServoController::JointServoController(const JointServoParameters& parameters, const Vector3& torque_limits)
    : parameters_(parameters), torque_limits_(torque_limits) {}

Result<Vector3, ControlCode> JointServoController::update(const Vector3& position, const Vector3& velocity,
                                                          const Vector3& position_setpoint, double dt,
                                                          const Vector3& velocity_setpoint,
                                                          const Vector3& torque_feed_forward) {
  if (!(dt > 0.0) || !std::isfinite(dt)) return {failure(ControlCode::non_positive_dt), Vector3::Zero()};
  if (!position.allFinite() || !velocity.allFinite() || !position_setpoint.allFinite() ||
      !velocity_setpoint.allFinite() || !torque_feed_forward.allFinite()) {
    return {failure(ControlCode::non_finite_input), Vector3::Zero()};
  }
  const Vector3 error = position_setpoint - position;
  Vector3 torque;
  for (int joint = 0; joint < 3; ++joint) {
    integral_[joint] = std::clamp(integral_[joint] + parameters_.integral_gain[joint] * error[joint] * dt,
                                  -parameters_.integral_limit, parameters_.integral_limit);
    torque[joint] = std::clamp(torque_feed_forward[joint] + parameters_.proportional_gain[joint] * error[joint] +
                                   integral_[joint] -
                                   derivative_scale_[joint] * parameters_.derivative_gain[joint] *
                                       (velocity[joint] - velocity_setpoint[joint]),
                               -torque_limits_[joint], torque_limits_[joint]);
  }
  return torque;
}

void JointServoController::reset() { integral_.setZero(); }

}  // namespace bondline::control
