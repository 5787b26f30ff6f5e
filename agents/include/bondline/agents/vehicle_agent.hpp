#pragma once
// The on-board agent of one vehicle: reads its hardware, keeps an estimate,
// asks its route for a setpoint, runs the control stack and writes the result.
// It knows its vehicle only through the hardware interface. Its task is a
// route, or a contact task when the scenario gives one. With a perception
// section it runs the blob perception on the frames its camera streams (the
// route's camera_on waypoints), and the route's spray_on waypoints open the
// sprayer's nozzle.
#include <optional>
#include <vector>

#include "bondline/agents/contact/contact_mission.hpp"
#include "bondline/agents/control/flight_control_stack.hpp"
#include "bondline/agents/flight/route_follower.hpp"
#include "bondline/agents/perception/blob_perception.hpp"
#include "bondline/core/scenario_parameters.hpp"
#include "bondline/core/vehicle_hardware.hpp"

namespace bondline {

class VehicleAgent {
 public:
  VehicleAgent(VehicleHardware& hardware, const VehicleSetup& setup, double gravity);

  void update(double time_s);

  const control::VehicleEstimate& estimate() const { return estimate_; }
  const flight::RouteCommand& lastCommand() const { return last_command_; }
  const char* phaseName() const { return contact_ ? contact_->phaseName() : flight::toString(route_->phase()); }
  bool finished() const { return contact_ ? contact_->finished() : route_->finished(); }
  // The contact task, when the vehicle has one.
  const contact::ContactMission* contactMission() const { return contact_ ? &*contact_ : nullptr; }
  const control::FlightControlStack& controlStack() const { return stack_; }
  const std::string& id() const { return hardware_.parameters().id; }
  const BatterySample& battery() const { return battery_; }
  // The blob perception, when the vehicle runs one, and what it made of the
  // frames of the latest update (oldest first; usually none or one).
  const perception::BlobPerception* perception() const { return perception_ ? &*perception_ : nullptr; }
  const std::vector<perception::PerceptionFrameReport>& perceptionReports() const { return perception_reports_; }

 private:
  void absorb(const SensorReadings& readings);

  VehicleHardware& hardware_;
  control::FlightControlStack stack_;
  std::optional<flight::RouteFollower> route_;       // a plain flight, or
  std::optional<contact::ContactMission> contact_;  // a contact task
  std::optional<perception::BlobPerception> perception_;
  std::vector<perception::PerceptionFrameReport> perception_reports_;
  control::VehicleEstimate estimate_;
  flight::RouteCommand last_command_;
  BatterySample battery_;
};

}  // namespace bondline
