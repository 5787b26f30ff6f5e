#include "bondline/agents/vehicle_agent.hpp"

namespace bondline {

VehicleAgent::VehicleAgent(VehicleHardware& hardware, const VehicleSetup& setup, double gravity)
    : hardware_(hardware),
      stack_(setup.vehicle, setup.controller, gravity),
      route_(setup.route,
             setup.start_position + Vector3(0.0, 0.0, setup.vehicle.airframe.landing_gear_height),
             setup.start_yaw, setup.start_delay_s) {}

void VehicleAgent::absorb(const SensorReadings& readings) {
  if (readings.odometry) {
    estimate_.pose = readings.odometry->pose;
    estimate_.linear_velocity = readings.odometry->linear_velocity;
    estimate_.angular_velocity = readings.odometry->angular_velocity;
    estimate_.valid = true;
  }
  // The gyro is faster than odometry; the rate loop wants the freshest rate.
  if (readings.imu) estimate_.angular_velocity = readings.imu->angular_velocity;
  if (readings.joints) {
    estimate_.joint_positions = readings.joints->position;
    estimate_.joint_velocities = readings.joints->velocity;
  }
  if (readings.battery) battery_ = *readings.battery;
}

void VehicleAgent::update(double time_s) {
  absorb(hardware_.read());
  last_command_ = route_.update(time_s, estimate_);
  if (last_command_.armed && !stack_.armed()) {
    stack_.resetIntegrators();
    stack_.arm();
  } else if (!last_command_.armed && stack_.armed()) {
    stack_.disarm();
  }
  stack_.setFlightSetpoint(last_command_.setpoint);
  hardware_.write(stack_.update(time_s, estimate_));
}

}  // namespace bondline
