#pragma once
// From a desired acceleration and heading to the collective thrust and attitude
// that produce it: the body z axis goes along the required specific force, tilt
// is limited while keeping the vertical component (altitude is safety), and the
// heading fixes the rotation about that axis.
#include "bondline/agents/control/control_status.hpp"
#include "bondline/agents/control/controller_parameters.hpp"

namespace bondline::control {

struct ThrustAttitudeSetpoint {
  Quaternion attitude = Quaternion::Identity();
  double thrust = 0.0;  // N along body z
};

class ThrustAttitudeMapping {
 public:
  // mass: the controller's model of the vehicle; max_thrust: all rotors at full speed.
  ThrustAttitudeMapping(const PositionControlParameters& parameters, double mass, double max_thrust, double gravity);
  Result<ThrustAttitudeSetpoint, ControlCode> update(const Quaternion& attitude, const Vector3& acceleration_setpoint,
                                                     double yaw_setpoint) const;
  // The vehicle's mass changed (a sensor mounted or released).
  void setMass(double mass) { mass_ = mass; }
  double mass() const { return mass_; }

 private:
  PositionControlParameters parameters_;
  double mass_;
  double max_thrust_;
  double gravity_;
};

}  // namespace bondline::control
