#pragma once
// The on-board agent of one vehicle: reads its hardware, keeps an estimate,
// asks its route for a setpoint, runs the control stack and writes the result.
// It knows its vehicle only through the hardware interface.
#include "bondline/agents/control/flight_control_stack.hpp"
#include "bondline/agents/flight/route_follower.hpp"
#include "bondline/core/scenario_parameters.hpp"
#include "bondline/core/vehicle_hardware.hpp"

namespace bondline {

class VehicleAgent {
 public:
  VehicleAgent(VehicleHardware& hardware, const VehicleSetup& setup, double gravity);

  void update(double time_s);

  const control::VehicleEstimate& estimate() const { return estimate_; }
  const flight::RouteCommand& lastCommand() const { return last_command_; }
  flight::RoutePhase phase() const { return route_.phase(); }
  bool finished() const { return route_.finished(); }
  const control::FlightControlStack& controlStack() const { return stack_; }
  const std::string& id() const { return hardware_.parameters().id; }
  const BatterySample& battery() const { return battery_; }

 private:
  void absorb(const SensorReadings& readings);

  VehicleHardware& hardware_;
  control::FlightControlStack stack_;
  flight::RouteFollower route_;
  control::VehicleEstimate estimate_;
  flight::RouteCommand last_command_;
  BatterySample battery_;
};

}  // namespace bondline
