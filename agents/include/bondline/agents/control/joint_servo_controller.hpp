#pragma once
// Position servos of the three arm joints: PID to joint torque, derivative on
// the rate error (the measured joint rate against the reference's, zero when
// holding a pose), integral bounded, plus a torque feed-forward (the arm's
// gravity load), the sum limited to the servo torque.
#include "bondline/agents/control/control_status.hpp"
#include "bondline/agents/control/controller_parameters.hpp"

namespace bondline::control {

class JointServoController {
 public:
  JointServoController(const JointServoParameters& parameters, const Vector3& torque_limits);
  Result<Vector3, ControlCode> update(const Vector3& position, const Vector3& velocity, const Vector3& position_setpoint,
                                      double dt, const Vector3& velocity_setpoint = Vector3::Zero(),
                                      const Vector3& torque_feed_forward = Vector3::Zero());
  void reset();
  // Each joint's damping times this (>= 0): the stack schedules it with the
  // load's inertia (ArmLoadModel), so a heavier sensor decays as fast.
  void setDerivativeScale(const Vector3& scale) { derivative_scale_ = scale; }
  const Vector3& derivativeScale() const { return derivative_scale_; }
  const Vector3& integral() const { return integral_; }

 private:
  JointServoParameters parameters_;
  Vector3 derivative_scale_ = Vector3::Ones();
  Vector3 torque_limits_;
  Vector3 integral_ = Vector3::Zero();
};

}  // namespace bondline::control
