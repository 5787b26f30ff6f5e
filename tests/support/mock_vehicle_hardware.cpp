#include "support/mock_vehicle_hardware.hpp"

#include <stdexcept>
#include <utility>

namespace bondline::testing {

MockVehicleHardware::MockVehicleHardware(VehicleParameters parameters) : parameters_(std::move(parameters)) {}

bool MockVehicleHardware::due(std::optional<double>& last_s, double period_s) const {
  // Half a microsecond of slack absorbs rounding when the tick divides the period.
  if (last_s && time_s_ - *last_s < period_s - 5e-7) return false;
  last_s = time_s_;
  return true;
}

SensorReadings MockVehicleHardware::read() {
  ++reads_;
  SensorReadings readings = std::exchange(next_, SensorReadings{});
  if (!mirror_) return readings;
  const KinematicState& state = mirror_->state;
  const MirrorOptions& options = mirror_->options;
  if (!readings.odometry && due(mirror_->last_odometry_s, options.odometry_period_s)) {
    OdometrySample odometry;
    odometry.time_s = time_s_;
    odometry.pose = state.pose;
    if (options.position_noise_m > 0.0) odometry.pose.position += mirror_->noise.gaussianVector(options.position_noise_m);
    odometry.linear_velocity = state.linear_velocity;
    odometry.angular_velocity = state.angular_velocity;
    readings.odometry = odometry;
  }
  if (!readings.imu && due(mirror_->last_imu_s, options.imu_period_s)) {
    ImuSample imu;
    imu.time_s = time_s_;
    imu.angular_velocity = state.angular_velocity;
    imu.specific_force = state.pose.orientation.conjugate() * Vector3(0.0, 0.0, options.gravity);
    readings.imu = imu;
  }
  if (parameters_.arm && !readings.joints && due(mirror_->last_joints_s, options.joints_period_s)) {
    readings.joints = JointStateSample{time_s_, state.joint_positions, state.joint_velocities};
  }
  return readings;
}

void MockVehicleHardware::write(const ActuatorCommand& command) { writes_.push_back(RecordedWrite{time_s_, command}); }

const ActuatorCommand& MockVehicleHardware::lastCommand() const {
  return writes_.empty() ? none_ : writes_.back().command;
}

void MockVehicleHardware::startMirror(const KinematicState& state, const MirrorOptions& options) {
  mirror_.emplace(Mirror{state, options, RandomStream(options.seed, "mock_vehicle_hardware/odometry"), {}, {}, {}});
}

void MockVehicleHardware::setState(const KinematicState& state) {
  if (!mirror_) throw std::logic_error("MockVehicleHardware::setState: not mirroring");
  mirror_->state = state;
}

const KinematicState& MockVehicleHardware::state() const {
  if (!mirror_) throw std::logic_error("MockVehicleHardware::state: not mirroring");
  return mirror_->state;
}

}  // namespace bondline::testing
