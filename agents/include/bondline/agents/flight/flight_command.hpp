#pragma once
// What a skill asks of the control stack for one tick: the flight setpoint,
// whether the motors run, the arm's joint setpoint and, while pressing, the
// normal along which the position loop must not integrate.
#include <optional>

#include "bondline/agents/control/flight_control_stack.hpp"

namespace bondline::flight {

struct FlightCommand {
  control::FlightSetpoint setpoint;
  bool armed = false;
  bool tracking = false;  // the setpoint is a flown reference (for tracking statistics)
  std::optional<Vector3> joints;  // arm joint setpoint, when the skill moves the arm
  // While pressing: the inward normal, along which the position loop's integral
  // holds (there a position error is the force, not a disturbance). Zero otherwise.
  Vector3 contact_normal = Vector3::Zero();
};

}  // namespace bondline::flight
