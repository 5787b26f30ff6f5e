#pragma once
// What the sensor presses on the surface with, from the simulation's truth:
// the arm's force on the tool less what holds the tool up (its and the
// payload's weight; tool accelerations neglected). Along the inward normal it
// is the contact force; the raw F/T reading along the tool axis adds the
// weight's share, most of it on a surface seen from below (0.8 N of the 5 N on
// the 68 degree girder). One definition for the contact scenarios, the mission
// reports and the telemetry.
#include "bondline/core/frames.hpp"
#include "bondline/core/vehicle_parameters.hpp"
#include "bondline/sim/simulated_vehicle.hpp"

namespace bondline::runner {

// The rod's and the sensor's weight (the sensor the vehicle starts with).
inline double toolWeightNewtons(const ArmParameters& arm, double gravity) {
  return (arm.tool_mass + arm.sensor.mass_kg) * gravity;
}

// The same for the sensor on the rod now (the one a mission's crew mounted;
// none once released).
inline double toolWeightNewtons(const ArmParameters& arm, const sim::VehicleTruth& truth, double gravity) {
  return (arm.tool_mass + (truth.payload_released ? 0.0 : truth.sensor.mass_kg)) * gravity;
}

inline Vector3 pressingForce(const sim::VehicleTruth& truth, double tool_weight_n) {
  return truth.force_torque.force_world - Vector3(0.0, 0.0, tool_weight_n);
}

}  // namespace bondline::runner
