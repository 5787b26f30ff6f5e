#include "bondline/agents/control/flight_control_stack.hpp"

#include <cmath>

namespace bondline::control {

namespace {

// A sample with a non-finite field, or an attitude that is no rotation, is
// dropped: one such sample would otherwise become the estimate, and a skill
// started from it plans from NaN (every setpoint rejected, the stack flying
// to its initial setpoint, the origin).
bool usable(const OdometrySample& odometry) {
  const Quaternion& attitude = odometry.pose.orientation;
  return std::isfinite(odometry.time_s) && odometry.pose.position.allFinite() && allFinite(attitude) &&
         std::abs(attitude.norm() - 1.0) < 1e-3 && odometry.linear_velocity.allFinite() &&
         odometry.angular_velocity.allFinite();
}

// Everything ArmLoadModel reads of a sensor.
bool sameLoad(const SensorPayload& a, const SensorPayload& b) {
  return a.mass_kg == b.mass_kg && a.size_m == b.size_m && a.centre_of_mass_m == b.centre_of_mass_m &&
         a.contact_face == b.contact_face;
}

}  // namespace

void absorbReadings(VehicleEstimate& estimate, const SensorReadings& readings) {
  if (readings.odometry && usable(*readings.odometry)) {
    estimate.pose = readings.odometry->pose;
    estimate.pose_time_s = readings.odometry->time_s;
    estimate.linear_velocity = readings.odometry->linear_velocity;
    estimate.angular_velocity = readings.odometry->angular_velocity;
    estimate.valid = true;
  }
  if (readings.imu && readings.imu->angular_velocity.allFinite()) estimate.angular_velocity = readings.imu->angular_velocity;
  if (readings.joints && readings.joints->position.allFinite() && readings.joints->velocity.allFinite()) {
    estimate.joint_positions = readings.joints->position;
    estimate.joint_velocities = readings.joints->velocity;
  }
}

bool LoopSchedule::due(double time_s, double& dt) {
  // Half a microsecond of slack absorbs rounding when the physics step divides the period.
  if (last_run_ && time_s - *last_run_ < period_ - 5e-7) return false;
  dt = last_run_ ? time_s - *last_run_ : period_;
  last_run_ = time_s;
  return true;
}

FlightControlStack::FlightControlStack(const VehicleParameters& vehicle, const ControllerParameters& parameters,
                                       double gravity)
    : mass_(vehicle.totalMass()),
      has_arm_(vehicle.arm.has_value()),
      position_controller_(parameters.position),
      velocity_controller_(parameters.position),
      thrust_attitude_mapping_(parameters.position, vehicle.totalMass(),
                               ControlAllocator(vehicle.airframe).maxThrust(), gravity),
      attitude_controller_(parameters.attitude),
      rate_controller_(parameters.attitude, vehicle.modelInertia()),
      allocator_(vehicle.airframe),
      joint_servo_(parameters.joint_servo, vehicle.arm ? vehicle.arm->joint_max_torque : Vector3::Zero()),
      gravity_feed_forward_(parameters.joint_servo.gravity_feed_forward),
      position_schedule_(parameters.rates.position_loop_hz),
      attitude_schedule_(parameters.rates.attitude_loop_hz),
      rate_schedule_(parameters.rates.rate_loop_hz),
      joint_schedule_(parameters.rates.joint_servo_hz) {
  command_.rotor_speeds.assign(vehicle.airframe.rotors.size(), 0.0);
  if (vehicle.arm) {
    joint_setpoint_ = vehicle.arm->home_pose;
    arm_load_.emplace(*vehicle.arm, gravity);
    ArmParameters reference = *vehicle.arm;
    reference.sensor = SensorPayload{};
    reference_arm_load_.emplace(reference, gravity);
    carries_reference_load_ = sameLoad(vehicle.arm->sensor, reference.sensor);
  }
}

void FlightControlStack::setVehicleModel(const VehicleParameters& vehicle) {
  mass_ = vehicle.totalMass();
  thrust_attitude_mapping_.setMass(mass_);
  rate_controller_.setInertia(vehicle.modelInertia());
  if (arm_load_ && vehicle.arm) {
    arm_load_->setSensor(vehicle.arm->sensor);
    carries_reference_load_ = sameLoad(vehicle.arm->sensor, reference_arm_load_->sensor());
  }
}

Vector3 FlightControlStack::armGravityTorques(const VehicleEstimate& estimate) const {
  if (!arm_load_ || !estimate.valid) return Vector3::Zero();
  return arm_load_->gravityTorques(estimate.pose.orientation, estimate.joint_positions);
}

Vector3 FlightControlStack::jointDampingScale(const Vector3& joint_positions) const {
  if (!arm_load_ || carries_reference_load_) return Vector3::Ones();
  const Vector3 ratio =
      arm_load_->jointInertia(joint_positions).cwiseQuotient(reference_arm_load_->jointInertia(joint_positions));
  return ratio.cwiseMax(Vector3::Ones());
}

void FlightControlStack::arm() { armed_ = true; }

void FlightControlStack::disarm() {
  armed_ = false;
  resetIntegrators();
}

void FlightControlStack::resetIntegrators() {
  velocity_controller_.reset();
  rate_controller_.reset();
  position_schedule_.reset();
  attitude_schedule_.reset();
  rate_schedule_.reset();
}

const ActuatorCommand& FlightControlStack::update(double time_s, const VehicleEstimate& estimate) {
  double dt = 0.0;
  if (has_arm_ && joint_schedule_.due(time_s, dt) && estimate.valid) {
    joint_servo_.setDerivativeScale(jointDampingScale(estimate.joint_positions));
    const auto servo = joint_servo_.update(estimate.joint_positions, estimate.joint_velocities, joint_setpoint_, dt,
                                             joint_velocity_setpoint_,
                                             gravity_feed_forward_ ? armGravityTorques(estimate) : Vector3::Zero());
    if (servo.ok()) command_.joint_torques = servo.value();
  }
  command_.armed = armed_;
  if (!armed_ || !estimate.valid) {
    std::fill(command_.rotor_speeds.begin(), command_.rotor_speeds.end(), 0.0);
    return command_;
  }
  if (position_schedule_.due(time_s, dt)) {
    const TranslationalState state{estimate.pose.position, estimate.linear_velocity};
    const auto velocity_setpoint = position_controller_.update(state, setpoint_.translation);
    if (velocity_setpoint.ok()) {
      const auto acceleration = velocity_controller_.update(estimate.linear_velocity, velocity_setpoint.value(),
                                                            setpoint_.translation.acceleration, dt);
      if (acceleration.ok()) {
        const auto mapped = thrust_attitude_mapping_.update(estimate.pose.orientation, acceleration.value(),
                                                            setpoint_.yaw);
        if (mapped.ok()) thrust_attitude_ = mapped.value();
      }
    }
  }
  if (attitude_schedule_.due(time_s, dt)) {
    const auto rates = attitude_controller_.update(estimate.pose.orientation, thrust_attitude_.attitude);
    if (rates.ok()) rate_setpoint_ = rates.value();
  }
  if (rate_schedule_.due(time_s, dt)) {
    const auto torque = rate_controller_.update(estimate.angular_velocity, rate_setpoint_, dt);
    if (torque.ok()) torque_setpoint_ = torque.value();
    allocator_.allocate(torque_setpoint_, thrust_attitude_.thrust, allocation_);
    command_.rotor_speeds = allocation_.rotor_speeds;  // same size: a copy, no allocation
  }
  return command_;
}

}  // namespace bondline::control
