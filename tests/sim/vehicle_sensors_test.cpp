// The simulated vehicle's sensors (sim/simulated_vehicle.cpp): each stream at
// its configured rate, its noise zero-mean with the configured standard
// deviation (the reading less the truth of the same step), seeded per stream.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "bondline/scenario/scenario_parameters.hpp"
#include "bondline/sim/world.hpp"
#include "sim_test_vehicles.hpp"

namespace bondline::sim {
namespace {

VehicleParameters manipulatorParameters() { return testing::plainManipulator(); }

WorldParameters emptyWorld() {
  WorldParameters world;
  world.bridge.clear();
  return world;
}

// Mean and standard deviation of scalar residuals.
struct Spread {
  double mean = 0.0;
  double standard_deviation = 0.0;
  std::size_t count = 0;
};

Spread spreadOf(const std::vector<double>& values) {
  Spread spread;
  spread.count = values.size();
  for (const double value : values) spread.mean += value;
  spread.mean /= static_cast<double>(values.size());
  double variance = 0.0;
  for (const double value : values) variance += (value - spread.mean) * (value - spread.mean);
  spread.standard_deviation = std::sqrt(variance / static_cast<double>(values.size()));
  return spread;
}

void appendResidual(std::vector<double>& into, const Vector3& reading, const Vector3& truth) {
  for (int axis = 0; axis < 3; ++axis) into.push_back(reading[axis] - truth[axis]);
}

// A noise stream of n samples: its mean within four standard errors of zero,
// its standard deviation within 5 % of the configured one (the estimate's
// own standard error is 1/sqrt(2n), 0.6-0.9 % for the n used here). Measured
// with seed 5: every mean within 0.02 sigma of zero, every sigma within 1.6 %.
void expectNoise(const std::vector<double>& residuals, double configured, const char* what) {
  ASSERT_GT(residuals.size(), 2000u) << what;
  const Spread spread = spreadOf(residuals);
  EXPECT_NEAR(spread.mean, 0.0, 4.0 * configured / std::sqrt(static_cast<double>(spread.count))) << what;
  EXPECT_NEAR(spread.standard_deviation, configured, 0.05 * configured) << what;
}

// Everything a run of a standing manipulator read, with the truth of the step
// each reading was taken in.
struct Recording {
  std::vector<double> imu_times, odometry_times, encoder_times, force_torque_times, battery_times;
  std::vector<double> gyro, accelerometer, odometry_position, odometry_velocity, odometry_angular_velocity;
  std::vector<double> odometry_attitude_angle_squared;
  std::vector<double> encoder_position, encoder_velocity, force, torque;
  std::vector<Vector3> first_gyro_readings;
};

// The vehicle stands disarmed with its arm held; after `settle_s` (> 0: it is put
// to sleep: still, so the accelerometer's truth is gravity alone) every
// reading of the next `record_s` is compared with the truth of its step.
Recording record(std::uint64_t seed, double settle_s, double record_s) {
  World world(emptyWorld(), seed);
  SimulatedVehicle& vehicle = world.addVehicle(manipulatorParameters(), Vector3::Zero(), 0.0);
  const Vector3 home = vehicle.parameters().arm->home_pose;
  const double gravity = world.parameters().gravity;
  const auto step = [&] {
    ActuatorCommand command;
    command.rotor_speeds.assign(4, 0.0);
    command.joint_torques =
        testing::jointHoldTorques(home, vehicle.truth().joint_positions, vehicle.truth().joint_velocities);
    vehicle.write(command);
    world.step();
    return vehicle.read();
  };
  const int settle_steps = static_cast<int>(std::lround(settle_s / world.stepSeconds()));
  const int record_steps = static_cast<int>(std::lround(record_s / world.stepSeconds()));
  for (int i = 0; i < settle_steps; ++i) std::ignore = step();
  // Asleep, ODE leaves the body's velocity as it was: constant, so the
  // finite-difference acceleration the IMU adds to gravity is exactly zero.
  const Vector3 settled_velocity = vehicle.truth().linear_velocity;
  Recording recording;
  for (int i = 0; i < record_steps; ++i) {
    const SensorReadings readings = step();
    const VehicleTruth& truth = vehicle.truth();
    if (readings.imu) {
      recording.imu_times.push_back(readings.imu->time_s);
      appendResidual(recording.gyro, readings.imu->angular_velocity, truth.angular_velocity);
      const Vector3 still_specific_force = truth.pose.orientation.conjugate() * Vector3(0.0, 0.0, gravity);
      appendResidual(recording.accelerometer, readings.imu->specific_force, still_specific_force);
      if (recording.first_gyro_readings.size() < 50) recording.first_gyro_readings.push_back(readings.imu->angular_velocity);
    }
    if (readings.odometry) {
      recording.odometry_times.push_back(readings.odometry->time_s);
      appendResidual(recording.odometry_position, readings.odometry->pose.position, truth.pose.position);
      appendResidual(recording.odometry_velocity, readings.odometry->linear_velocity, truth.linear_velocity);
      appendResidual(recording.odometry_angular_velocity, readings.odometry->angular_velocity, truth.angular_velocity);
      const double angle = readings.odometry->pose.orientation.angularDistance(truth.pose.orientation);
      recording.odometry_attitude_angle_squared.push_back(angle * angle);
    }
    if (readings.joints) {
      recording.encoder_times.push_back(readings.joints->time_s);
      appendResidual(recording.encoder_position, readings.joints->position, truth.joint_positions);
      appendResidual(recording.encoder_velocity, readings.joints->velocity, truth.joint_velocities);
    }
    if (readings.force_torque) {
      recording.force_torque_times.push_back(readings.force_torque->time_s);
      appendResidual(recording.force, readings.force_torque->force_tool, truth.force_torque.force_tool);
      appendResidual(recording.torque, readings.force_torque->torque_tool, truth.force_torque.torque_tool);
    }
    if (readings.battery) recording.battery_times.push_back(readings.battery->time_s);
  }
  if (settle_s > 0.0) {
    EXPECT_TRUE(vehicle.truth().feet_on_ground);
    EXPECT_EQ(vehicle.truth().linear_velocity, settled_velocity) << "not asleep: the accelerometer's truth is not gravity alone";
    EXPECT_LT(settled_velocity.norm(), 0.005);
  }
  return recording;
}

// Samples in the window and the spacing of their stamps.
void expectRate(const std::vector<double>& times, double rate_hz, double window_s, const char* what) {
  const double expected_count = rate_hz * window_s;
  EXPECT_NEAR(static_cast<double>(times.size()), expected_count, 1.0) << what;
  for (std::size_t i = 1; i < times.size(); ++i) {
    ASSERT_NEAR(times[i] - times[i - 1], 1.0 / rate_hz, 1e-9) << what << " sample " << i;
  }
}

class VehicleSensorsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { recording_ = new Recording(record(5, 3.0, 8.0)); }
  static void TearDownTestSuite() {
    delete recording_;
    recording_ = nullptr;
  }
  static const Recording& recording() { return *recording_; }
  const SensorParameters sensors_ = manipulatorParameters().sensors;

 private:
  static Recording* recording_;
};

Recording* VehicleSensorsTest::recording_ = nullptr;

TEST_F(VehicleSensorsTest, GivenEightSecondsThenEachStreamDeliversItsConfiguredRateWithEvenlySpacedStamps) {
  expectRate(recording().imu_times, sensors_.imu_rate_hz, 8.0, "imu");                     // 500 Hz: 4000
  expectRate(recording().odometry_times, sensors_.odometry_rate_hz, 8.0, "odometry");      // 250 Hz: 2000
  expectRate(recording().encoder_times, sensors_.encoder_rate_hz, 8.0, "encoders");        // 500 Hz
  expectRate(recording().force_torque_times, sensors_.force_torque_rate_hz, 8.0, "F/T");   // 500 Hz
  expectRate(recording().battery_times, 10.0, 8.0, "battery");                              // 10 Hz: 80
}

TEST_F(VehicleSensorsTest, GivenTheImuThenGyroAndAccelerometerNoiseHaveTheConfiguredSigma) {
  expectNoise(recording().gyro, sensors_.gyro_noise, "gyro");                             // 0.003 rad/s
  expectNoise(recording().accelerometer, sensors_.accelerometer_noise, "accelerometer");  // 0.05 m/s^2
}

TEST_F(VehicleSensorsTest, GivenTheOdometryThenPositionVelocityAndRateNoiseHaveTheConfiguredSigma) {
  expectNoise(recording().odometry_position, sensors_.odometry_position_noise, "odometry position");
  expectNoise(recording().odometry_velocity, sensors_.odometry_velocity_noise, "odometry velocity");
  expectNoise(recording().odometry_angular_velocity, sensors_.gyro_noise, "odometry angular velocity");
}

TEST_F(VehicleSensorsTest, GivenTheOdometryAttitudeThenItsErrorAngleHasTheRmsOfThreeAxesOfTheConfiguredSigma) {
  // The error is a rotation by a 3-vector of per-axis sigma: its angle's mean
  // square is 3 sigma^2 (chi-square with three degrees of freedom).
  const Spread squared = spreadOf(recording().odometry_attitude_angle_squared);
  const double sigma = sensors_.odometry_attitude_noise;
  ASSERT_EQ(squared.count, 2000u);
  // The mean of a chi-square(3) sample of 2000 has a 1.8 % standard error
  // (sqrt(2/3/2000) of 3 sigma^2); measured 0.995 of 3 sigma^2.
  EXPECT_NEAR(squared.mean, 3.0 * sigma * sigma, 0.06 * 3.0 * sigma * sigma);
}

TEST_F(VehicleSensorsTest, GivenTheArmThenEncoderAndForceTorqueNoiseHaveTheConfiguredSigma) {
  expectNoise(recording().encoder_position, sensors_.encoder_noise, "encoder position");
  // The joint rates are ten times noisier than the angles (a differentiated encoder).
  expectNoise(recording().encoder_velocity, 10.0 * sensors_.encoder_noise, "encoder velocity");
  expectNoise(recording().force, sensors_.force_noise, "force");
  expectNoise(recording().torque, sensors_.torque_noise, "torque");
}

TEST(VehicleSensorsSeedTest, GivenTheSameSeedThenTheSameReadingsAndAnotherSeedOthers) {
  const Recording first = record(9, 0.0, 0.1);
  const Recording again = record(9, 0.0, 0.1);
  const Recording other = record(10, 0.0, 0.1);
  ASSERT_EQ(first.first_gyro_readings.size(), 50u);
  ASSERT_EQ(other.first_gyro_readings.size(), 50u);
  int differing = 0;
  for (std::size_t i = 0; i < first.first_gyro_readings.size(); ++i) {
    EXPECT_EQ(first.first_gyro_readings[i], again.first_gyro_readings[i]) << "sample " << i;
    if (first.first_gyro_readings[i] != other.first_gyro_readings[i]) ++differing;
  }
  EXPECT_EQ(differing, 50);
}

}  // namespace
}  // namespace bondline::sim
