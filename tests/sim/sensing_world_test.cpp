// The spray and the camera inside the ODE world: what reaches the paint map
// and what comes out of read().
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "bondline/sim/world.hpp"
#include "sensing_test_support.hpp"
#include "sim_test_vehicles.hpp"

namespace bondline::sim {
namespace {

VehicleParameters manipulatorWithCamera() {
  VehicleParameters vehicle = testing::plainManipulator();
  vehicle.camera = CameraParameters{};
  return vehicle;
}

VehicleParameters sprayerVehicle() { return testing::plainSprayer(); }

// Steps the world with the vehicle idle on the ground, collecting its images.
struct Collected {
  std::vector<double> color_stamps;
  std::vector<double> depth_stamps;
  std::vector<ColorImage> last_color;
};

Collected run(World& world, SimulatedVehicle& vehicle, int steps, bool camera_enabled) {
  Collected collected;
  ActuatorCommand command;
  command.rotor_speeds.assign(4, 0.0);
  command.camera_enabled = camera_enabled;
  for (int k = 0; k < steps; ++k) {
    // A manipulator holds its arm at home, as its servos would: an unpowered
    // arm falls in front of the camera.
    if (vehicle.parameters().arm) {
      command.joint_torques = testing::jointHoldTorques(vehicle.parameters().arm->home_pose,
                                                        vehicle.truth().joint_positions, vehicle.truth().joint_velocities);
    }
    vehicle.write(command);
    world.step();
    SensorReadings readings = vehicle.read();
    if (readings.color_image) {
      collected.color_stamps.push_back(readings.color_image->stamp_s);
      collected.last_color = {std::move(*readings.color_image)};
    }
    if (readings.depth_image) collected.depth_stamps.push_back(readings.depth_image->stamp_s);
  }
  return collected;
}

TEST(SensingWorldTest, GivenCameraEnabledThenFramesComeAtThirtyHertzWithTheDepthOffset) {
  World world(testing::wallWorld(), 1);
  SimulatedVehicle& vehicle = world.addVehicle(manipulatorWithCamera(), Vector3(3.0, 0.0, 0.0), 0.0);
  // Disabled: nothing is rendered.
  const Collected off = run(world, vehicle, 1000, false);
  EXPECT_TRUE(off.color_stamps.empty());
  EXPECT_TRUE(off.depth_stamps.empty());
  // Enabled for two seconds.
  const Collected on = run(world, vehicle, 2000, true);
  ASSERT_GE(on.color_stamps.size(), 59u);
  EXPECT_LE(on.color_stamps.size(), 61u);
  EXPECT_NEAR(on.depth_stamps.size(), on.color_stamps.size(), 1.0);
  const double period = (on.color_stamps.back() - on.color_stamps.front()) / (on.color_stamps.size() - 1);
  EXPECT_NEAR(period, 1.0 / 30.0, 1e-3);
  const double offset = vehicle.parameters().camera->depth_time_offset_s;
  const double step = world.stepSeconds();
  for (std::size_t i = 0; i + 1 < on.color_stamps.size() && i < on.depth_stamps.size(); ++i) {
    // Each depth frame follows its colour frame by the offset, to within a step.
    const double gap = on.depth_stamps[i] - on.color_stamps[i];
    EXPECT_GE(gap, offset - step - 1e-9);
    EXPECT_LE(gap, offset + step + 1e-9);
    EXPECT_GE(on.color_stamps[i], 1.0);  // nothing from before it was enabled
  }
  // The camera's true pose is the body's with the mount.
  const VehicleTruth& truth = vehicle.truth();
  const Pose expected = truth.pose.compose(vehicle.parameters().camera->opticalInBody());
  EXPECT_NEAR((truth.camera_in_world.position - expected.position).norm(), 0.0, 1e-12);
  // Optical z looks along body x.
  EXPECT_NEAR((truth.camera_in_world.orientation * Vector3::UnitZ() - truth.pose.orientation * Vector3::UnitX()).norm(),
              0.0, 1e-9);
}

TEST(SensingWorldTest, GivenSprayerSprayingAtWallThenPaintLandsResinDropsAndTheCameraSeesIt) {
  World world(testing::wallWorld(), 1);
  SimulatedVehicle& sprayer = world.addVehicle(sprayerVehicle(), Vector3(5.2, 0.0, 0.0), 0.0);
  SimulatedVehicle& manipulator = world.addVehicle(manipulatorWithCamera(), Vector3(3.5, 0.0, 0.0), 0.0);
  const double initial_resin = sprayer.truth().resin_mass_kg;
  EXPECT_DOUBLE_EQ(initial_resin, sprayer.parameters().sprayer->resin_mass);
  ActuatorCommand command;
  command.rotor_speeds.assign(4, 0.0);
  command.spray_on = true;
  bool sample_seen_spraying = false;
  ActuatorCommand manipulator_command;
  manipulator_command.rotor_speeds.assign(4, 0.0);
  for (int k = 0; k < 500; ++k) {
    sprayer.write(command);
    manipulator_command.joint_torques =
        testing::jointHoldTorques(manipulator.parameters().arm->home_pose, manipulator.truth().joint_positions,
                                  manipulator.truth().joint_velocities);
    manipulator.write(manipulator_command);
    world.step();
    const SensorReadings readings = sprayer.read();
    if (readings.sprayer && readings.sprayer->spraying) sample_seen_spraying = true;
  }
  const double flow = sprayer.parameters().sprayer->flow_rate;
  EXPECT_TRUE(sample_seen_spraying);
  EXPECT_TRUE(sprayer.truth().spraying);
  EXPECT_NEAR(world.paint().totalMass(), 0.5 * flow, 0.01 * 0.5 * flow);
  EXPECT_NEAR(sprayer.truth().resin_mass_kg, initial_resin - 0.5 * flow, 1e-6);
  // The blob is on the wall in front of the nozzle (0.55 m ahead, 0.21 m up, less the fall).
  ASSERT_TRUE(world.paint().centroid().has_value());
  const Vector3 centroid = *world.paint().centroid();
  EXPECT_NEAR(centroid.x(), 6.0, 1e-9);
  EXPECT_NEAR(centroid.y(), 0.0, 3e-3);
  EXPECT_NEAR(centroid.z(), sprayer.truth().pose.position.z() + 0.05 - 0.01, 5e-3);
  // Spray off: nothing more.
  command.spray_on = false;
  sprayer.write(command);
  world.step();
  EXPECT_FALSE(sprayer.truth().spraying);
  const double mass = world.paint().totalMass();
  world.step();
  EXPECT_EQ(world.paint().totalMass(), mass);

  // The manipulator's camera, 2.35 m from the wall, sees orange where the blob is.
  const Collected frames = run(world, manipulator, 40, true);
  ASSERT_FALSE(frames.last_color.empty());
  const ColorImage& image = frames.last_color.front();
  int orange = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      if (p[0] > 150 && p[1] < 110 && p[2] < 40) ++orange;
    }
  }
  // A 5.5 cm disc at 2.35 m: about 200 pixels.
  EXPECT_GT(orange, 100);
  EXPECT_LT(orange, 400);
}

TEST(SensingWorldTest, GivenTwoSprayersWithDifferentResinThenTheWorldRefusesTheSecond) {
  World world(testing::wallWorld(), 1);
  world.addVehicle(sprayerVehicle(), Vector3(0.0, 0.0, 0.0), 0.0);
  VehicleParameters other = sprayerVehicle();
  other.id = "other";
  other.sprayer->paint_color_srgb = Vector3(0.0, 255.0, 0.0);
  EXPECT_THROW(world.addVehicle(other, Vector3(3.0, 0.0, 0.0), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace bondline::sim
