#pragma once
// Body-rate PID to the torque that produces the wanted angular acceleration,
// with the gyroscopic term of the rigid body added (rate_controller in PX4 lib/).
// Derivative acts on the measurement so that setpoint steps do not kick.
#include "bondline/agents/control/control_status.hpp"
#include "bondline/agents/control/controller_parameters.hpp"

namespace bondline::control {

class RateController {
 public:
  RateController(const AttitudeControlParameters& parameters, const Vector3& inertia_diagonal);
  Result<Vector3, ControlCode> update(const Vector3& rate, const Vector3& rate_setpoint, double dt);
  void reset();
  const Vector3& integral() const { return integral_; }
  // The vehicle's inertia changed (a sensor mounted or released).
  void setInertia(const Vector3& inertia_diagonal) { inertia_ = inertia_diagonal; }
  const Vector3& inertia() const { return inertia_; }

 private:
  AttitudeControlParameters parameters_;
  Vector3 inertia_;
  Vector3 integral_ = Vector3::Zero();
  Vector3 previous_rate_ = Vector3::Zero();
  bool has_previous_ = false;
};

}  // namespace bondline::control
