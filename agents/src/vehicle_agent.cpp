#include "bondline/agents/vehicle_agent.hpp"

namespace bondline {

VehicleAgent::VehicleAgent(VehicleHardware& hardware, const VehicleSetup& setup, double gravity)
    : hardware_(hardware),
      stack_(setup.vehicle, setup.controller, gravity) {
  if (setup.contact && setup.vehicle.arm) {
    contact_.emplace(setup);
  } else {
    route_.emplace(setup.route,
                   setup.start_position + Vector3(0.0, 0.0, setup.vehicle.airframe.landing_gear_height),
                   setup.start_yaw, setup.start_delay_s);
  }
  if (setup.perception && setup.vehicle.camera) {
    perception_.emplace(*setup.perception, *setup.vehicle.camera, setup.vehicle.id);
  }
}

void VehicleAgent::absorb(const SensorReadings& readings) {
  control::absorbReadings(estimate_, readings);
  if (readings.battery) battery_ = *readings.battery;
  if (readings.force_torque && contact_) contact_->absorbForce(*readings.force_torque, estimate_);
  perception_reports_.clear();
  if (perception_) perception_reports_ = perception_->absorb(readings, estimate_);
}

void VehicleAgent::update(double time_s) {
  absorb(hardware_.read());
  last_command_ = contact_ ? contact_->update(time_s, estimate_) : route_->update(time_s, estimate_);
  if (last_command_.joints) stack_.setJointSetpoint(*last_command_.joints);
  stack_.freezeVelocityIntegralAlong(last_command_.contact_normal);
  if (last_command_.armed && !stack_.armed()) {
    stack_.resetIntegrators();
    stack_.arm();
  } else if (!last_command_.armed && stack_.armed()) {
    stack_.disarm();
  }
  stack_.setFlightSetpoint(last_command_.setpoint);
  ActuatorCommand actuators = stack_.update(time_s, estimate_);
  actuators.spray_on = last_command_.spray_on;
  actuators.camera_enabled = last_command_.camera_on;
  hardware_.write(actuators);
}

}  // namespace bondline
