#pragma once
// A VehicleHardware without a world, in the spirit of ros2_control's mock
// components: no physics, nothing moves on its own.
//
// - What `read()` returns is what the test put there: `next()` holds the
//   readings of the next read only (each sensor produced one sample), as the
//   interface promises ("set when that sensor produced a new sample since the
//   last read").
// - Every `write()` is recorded with the mock's time, for assertions.
// - Mirror mode: the mock reports a kinematic state the test commands
//   (`setState`) as odometry, IMU and joint encoders, stamped with the mock's
//   clock, at the given periods. The test decides how the state moves (copy
//   the flight setpoint each tick, script a trajectory, hold it somewhere), so
//   skills that wait for the vehicle to arrive or settle run deterministically.
//   Samples set in `next()` win over the mirrored ones of the same sensor.
//
// The clock is the test's: call `setTime(t)` before the agent's update at t,
// as a simulation steps its world. The only randomness is the optional
// odometry noise, from a seeded RandomStream.
#include <cstdint>
#include <optional>
#include <vector>

#include "bondline/core/random.hpp"
#include "bondline/core/vehicle_hardware.hpp"

namespace bondline::testing {

// What the vehicle is doing, as a test commands it.
struct KinematicState {
  Pose pose;                                   // body in world
  Vector3 linear_velocity = Vector3::Zero();   // m/s, world
  Vector3 angular_velocity = Vector3::Zero();  // rad/s, body
  Vector3 joint_positions = Vector3::Zero();   // rad
  Vector3 joint_velocities = Vector3::Zero();  // rad/s
};

struct MirrorOptions {
  // Seconds between samples of each mirrored sensor; 0: one at every read.
  double odometry_period_s = 0.0;
  double imu_period_s = 0.0;
  double joints_period_s = 0.0;
  double gravity = 9.81;            // m/s^2, for the IMU's specific force
  double position_noise_m = 0.0;    // white noise on the reported odometry position (per axis)
  std::uint64_t seed = 1;           // of that noise
};

struct RecordedWrite {
  double time_s = 0.0;  // the mock's clock at the write
  ActuatorCommand command;
};

class MockVehicleHardware final : public VehicleHardware {
 public:
  explicit MockVehicleHardware(VehicleParameters parameters);

  const VehicleParameters& parameters() const override { return parameters_; }
  SensorReadings read() override;
  void write(const ActuatorCommand& command) override;

  void setTime(double time_s) { time_s_ = time_s; }
  double time() const { return time_s_; }

  // The readings the next read() returns (then cleared). Set any field.
  SensorReadings& next() { return next_; }

  void startMirror(const KinematicState& state, const MirrorOptions& options = {});
  void stopMirror() { mirror_.reset(); }
  bool mirroring() const { return mirror_.has_value(); }
  // The state mirrored from the next read on (mirror mode only).
  void setState(const KinematicState& state);
  const KinematicState& state() const;

  std::size_t readCount() const { return reads_; }
  const std::vector<RecordedWrite>& writes() const { return writes_; }
  // The latest write; a default command before the first.
  const ActuatorCommand& lastCommand() const;
  void clearWrites() { writes_.clear(); }

 private:
  struct Mirror {
    KinematicState state;
    MirrorOptions options;
    RandomStream noise;
    std::optional<double> last_odometry_s;
    std::optional<double> last_imu_s;
    std::optional<double> last_joints_s;
  };
  bool due(std::optional<double>& last_s, double period_s) const;

  VehicleParameters parameters_;
  double time_s_ = 0.0;
  SensorReadings next_;
  std::optional<Mirror> mirror_;
  std::size_t reads_ = 0;
  std::vector<RecordedWrite> writes_;
  ActuatorCommand none_;
};

}  // namespace bondline::testing
