#pragma once
// Quaternion attitude error to a body-rate setpoint (proportional, per axis),
// as in PX4's AttitudeControl; rates are limited per axis.
#include "bondline/agents/control/control_status.hpp"
#include "bondline/agents/control/controller_parameters.hpp"

namespace bondline::control {

class AttitudeController {
 public:
  explicit AttitudeController(const AttitudeControlParameters& parameters) : parameters_(parameters) {}
  Result<Vector3, ControlCode> update(const Quaternion& attitude, const Quaternion& attitude_setpoint) const;

 private:
  AttitudeControlParameters parameters_;
};

}  // namespace bondline::control
