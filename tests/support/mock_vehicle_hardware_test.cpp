// The mock hardware itself: what read() returns, when, and what write() keeps.
#include "support/mock_vehicle_hardware.hpp"

#include <gtest/gtest.h>

namespace bondline::testing {
namespace {

VehicleParameters withArm() {
  VehicleParameters vehicle;
  vehicle.id = "mock";
  vehicle.arm = ArmParameters{};
  return vehicle;
}

KinematicState at(const Vector3& position) {
  KinematicState state;
  state.pose.position = position;
  state.linear_velocity = Vector3(0.1, 0.2, 0.3);
  state.joint_positions = Vector3(0.4, 0.5, 0.6);
  return state;
}

TEST(MockVehicleHardware, GivenNextReadingsThenTheNextReadReturnsThemOnceAndNothingAfter) {
  MockVehicleHardware hardware(withArm());
  ForceTorqueSample force;
  force.time_s = 1.5;
  force.force_tool = Vector3(1.0, 2.0, 3.0);
  hardware.next().force_torque = force;
  BatterySample battery;
  battery.state_of_charge = 0.3;
  hardware.next().battery = battery;
  const SensorReadings first = hardware.read();
  ASSERT_TRUE(first.force_torque);
  EXPECT_EQ(first.force_torque->force_tool, Vector3(1.0, 2.0, 3.0));
  ASSERT_TRUE(first.battery);
  EXPECT_EQ(first.battery->state_of_charge, 0.3);
  EXPECT_FALSE(first.odometry || first.imu || first.joints || first.sprayer || first.color_image || first.depth_image);
  const SensorReadings second = hardware.read();
  EXPECT_FALSE(second.force_torque || second.battery || second.odometry);
  EXPECT_EQ(hardware.readCount(), 2u);
  EXPECT_EQ(hardware.parameters().id, "mock");
}

TEST(MockVehicleHardware, GivenMirrorModeThenTheStateIsReportedStampedWithTheMocksClockAtItsPeriods) {
  MockVehicleHardware hardware(withArm());
  MirrorOptions options;
  options.odometry_period_s = 0.004;
  options.joints_period_s = 0.002;
  hardware.startMirror(at(Vector3(1.0, 2.0, 3.0)), options);
  int odometry = 0;
  int joints = 0;
  int imu = 0;
  for (int tick = 0; tick < 20; ++tick) {
    hardware.setTime(tick * 0.001);
    const SensorReadings readings = hardware.read();
    if (readings.odometry) {
      ++odometry;
      EXPECT_EQ(readings.odometry->time_s, tick * 0.001);
      EXPECT_EQ(readings.odometry->pose.position, Vector3(1.0, 2.0, 3.0));
      EXPECT_EQ(readings.odometry->linear_velocity, Vector3(0.1, 0.2, 0.3));
    }
    if (readings.joints) {
      ++joints;
      EXPECT_EQ(readings.joints->position, Vector3(0.4, 0.5, 0.6));
    }
    if (readings.imu) {
      ++imu;
      EXPECT_TRUE(readings.imu->specific_force.isApprox(Vector3(0.0, 0.0, 9.81), 1e-12)) << "level: +g up";
    }
  }
  EXPECT_EQ(odometry, 5);
  EXPECT_EQ(joints, 10);
  EXPECT_EQ(imu, 20);  // period 0: every read
  // A sample set in next() wins over the mirrored one.
  OdometrySample scripted;
  scripted.time_s = 7.0;
  hardware.next().odometry = scripted;
  hardware.setTime(1.0);
  EXPECT_EQ(hardware.read().odometry->time_s, 7.0);
  hardware.setState(at(Vector3(4.0, 5.0, 6.0)));
  hardware.setTime(1.1);
  EXPECT_EQ(hardware.read().odometry->pose.position, Vector3(4.0, 5.0, 6.0));
}

TEST(MockVehicleHardware, GivenNoiseThenTheSameSeedGivesTheSameSamplesAndTheSpreadIsAsAsked) {
  const auto positions = [](std::uint64_t seed) {
    MockVehicleHardware hardware(withArm());
    MirrorOptions options;
    options.position_noise_m = 0.01;
    options.seed = seed;
    hardware.startMirror(at(Vector3::Zero()), options);
    std::vector<Vector3> samples;
    for (int tick = 0; tick < 4000; ++tick) {
      hardware.setTime(tick * 0.001);
      samples.push_back(hardware.read().odometry->pose.position);
    }
    return samples;
  };
  const std::vector<Vector3> a = positions(3);
  EXPECT_EQ(a, positions(3));
  EXPECT_NE(a, positions(4));
  double sum_squares = 0.0;
  for (const Vector3& sample : a) sum_squares += sample.squaredNorm();
  EXPECT_NEAR(std::sqrt(sum_squares / (3.0 * a.size())), 0.01, 0.0005);
}

TEST(MockVehicleHardware, GivenWritesThenEachIsRecordedWithTheMocksTime) {
  MockVehicleHardware hardware(withArm());
  EXPECT_FALSE(hardware.lastCommand().armed) << "a default command before the first write";
  ActuatorCommand command;
  command.armed = true;
  command.rotor_speeds = {1.0, 2.0, 3.0, 4.0};
  command.spray_on = true;
  hardware.setTime(0.25);
  hardware.write(command);
  command.release_payload = true;
  hardware.setTime(0.5);
  hardware.write(command);
  ASSERT_EQ(hardware.writes().size(), 2u);
  EXPECT_EQ(hardware.writes()[0].time_s, 0.25);
  EXPECT_FALSE(hardware.writes()[0].command.release_payload);
  EXPECT_EQ(hardware.writes()[1].time_s, 0.5);
  EXPECT_TRUE(hardware.lastCommand().release_payload);
  EXPECT_EQ(hardware.lastCommand().rotor_speeds, command.rotor_speeds);
  hardware.clearWrites();
  EXPECT_TRUE(hardware.writes().empty());
}

TEST(MockVehicleHardware, GivenNoMirrorThenStateAccessIsAnError) {
  MockVehicleHardware hardware(withArm());
  EXPECT_FALSE(hardware.mirroring());
  EXPECT_THROW(hardware.state(), std::logic_error);
  EXPECT_THROW(hardware.setState(KinematicState{}), std::logic_error);
  EXPECT_FALSE(hardware.read().odometry);
}

}  // namespace
}  // namespace bondline::testing
