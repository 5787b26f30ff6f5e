// The sprayer's nozzle and the RGB-D camera as a scenario file gives them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "bondline/scenario/scenario_parameters.hpp"
#include "scenario_errors.hpp"

namespace bondline {
namespace {

using ::testing::HasSubstr;

std::string errorsOf(const std::string& text) { return testing::scenarioErrorsOf(text); }

const VehicleParameters& vehicleNamed(const ScenarioParameters& scenario, const std::string& id) {
  for (const VehicleSetup& setup : scenario.vehicles) {
    if (setup.vehicle.id == id) return setup.vehicle;
  }
  throw std::runtime_error("no vehicle " + id);
}

TEST(SensingParametersTest, GivenDefaultsThenManipulatorCarriesTheReferenceCameraAndSprayerNone) {
  const ScenarioParameters scenario = loadScenarioText(R"(
scenario: {name: defaults}
vehicles:
  manipulator: {type: manipulator}
  sprayer: {type: sprayer, start: {position: [5, 0, 0]}}
)", "test.yaml");
  const VehicleParameters& manipulator = vehicleNamed(scenario, "manipulator");
  ASSERT_TRUE(manipulator.camera.has_value());
  const CameraParameters& camera = *manipulator.camera;
  EXPECT_EQ(camera.intrinsics.width, 640);
  EXPECT_EQ(camera.intrinsics.height, 480);
  EXPECT_DOUBLE_EQ(camera.intrinsics.fx, 615.0);
  EXPECT_DOUBLE_EQ(camera.intrinsics.cy, 240.0);
  EXPECT_DOUBLE_EQ(camera.rate_hz, 30.0);
  // 2 % at 2 m.
  EXPECT_NEAR(camera.depth_noise_coefficient * 2.0 * 2.0 / 2.0, 0.02, 1e-12);
  EXPECT_DOUBLE_EQ(camera.min_range, 0.3);
  EXPECT_DOUBLE_EQ(camera.max_range, 10.0);
  EXPECT_NEAR(camera.lighting.direction_to_light.norm(), 1.0, 1e-12);
  // Optical z along body x, optical x along body -y, optical y along body -z.
  const Pose optical = camera.opticalInBody();
  EXPECT_NEAR((optical.orientation * Vector3::UnitZ() - Vector3::UnitX()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((optical.orientation * Vector3::UnitX() + Vector3::UnitY()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((optical.orientation * Vector3::UnitY() + Vector3::UnitZ()).norm(), 0.0, 1e-12);

  const VehicleParameters& sprayer = vehicleNamed(scenario, "sprayer");
  EXPECT_FALSE(sprayer.camera.has_value());
  ASSERT_TRUE(sprayer.sprayer.has_value());
  EXPECT_EQ(sprayer.sprayer->paint_color_srgb, Vector3(255.0, 103.0, 0.0));
  EXPECT_DOUBLE_EQ(sprayer.sprayer->paint_cell_size, 0.002);
  EXPECT_EQ(sprayer.sprayer->nozzle_direction, Vector3::UnitX());
}

TEST(SensingParametersTest, GivenCameraAndNozzleSectionsThenTheirValuesAreRead) {
  const ScenarioParameters scenario = loadScenarioText(R"(
scenario: {name: configured}
vehicles:
  manipulator:
    type: manipulator
    camera: {position: [0.1, 0.0, -0.05], rpy: [0, 0.3, 0], fx: 600, cx: 321.5, rate_hz: 15,
             depth_time_offset_s: -0.004, lighting: {level: 0.4, direction_to_light: [0, 0, 2]}}
  sprayer:
    type: sprayer
    start: {position: [5, 0, 0]}
    sprayer: {nozzle_direction: [2, 0, -2], cone_half_angle: 0.1, flow_rate: 0.01, paint_color: [0, 200, 40]}
    camera: {}
)", "test.yaml");
  const CameraParameters& camera = *vehicleNamed(scenario, "manipulator").camera;
  EXPECT_DOUBLE_EQ(camera.intrinsics.fx, 600.0);
  EXPECT_DOUBLE_EQ(camera.intrinsics.cx, 321.5);
  EXPECT_DOUBLE_EQ(camera.rate_hz, 15.0);
  EXPECT_DOUBLE_EQ(camera.depth_time_offset_s, -0.004);
  EXPECT_DOUBLE_EQ(camera.lighting.level, 0.4);
  EXPECT_EQ(camera.lighting.direction_to_light, Vector3::UnitZ());
  // Pitched 0.3 rad down: the optical axis points below body x.
  EXPECT_NEAR((camera.opticalInBody().orientation * Vector3::UnitZ()).z(), -std::sin(0.3), 1e-12);
  const VehicleParameters& sprayer = vehicleNamed(scenario, "sprayer");
  EXPECT_TRUE(sprayer.camera.has_value());  // a sprayer may carry one when asked
  EXPECT_NEAR((sprayer.sprayer->nozzle_direction - Vector3(1.0, 0.0, -1.0).normalized()).norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(sprayer.sprayer->flow_rate, 0.01);
  EXPECT_EQ(sprayer.sprayer->paint_color_srgb, Vector3(0.0, 200.0, 40.0));
}

TEST(SensingParametersTest, GivenBadCameraValuesThenEachErrorNamesItsKey) {
  const std::string errors = errorsOf(R"(
scenario: {name: bad}
vehicles:
  manipulator:
    type: manipulator
    camera: {fx: 0, cx: 700, min_range: 12, grazing_hole_angle: 2, depth_time_offset_s: 0.02, color_noise: -1,
             lighting: {direction_to_light: [0, 0, 0]}}
)");
  EXPECT_THAT(errors, HasSubstr("vehicles.manipulator.camera.fx: must be > 0"));
  EXPECT_THAT(errors, HasSubstr("vehicles.manipulator.camera.cx: must lie within the image width"));
  EXPECT_THAT(errors, HasSubstr("vehicles.manipulator.camera.min_range: must be < max_range"));
  EXPECT_THAT(errors, HasSubstr("vehicles.manipulator.camera.grazing_hole_angle: must be <= 1.5707963"));
  EXPECT_THAT(errors, HasSubstr("vehicles.manipulator.camera.depth_time_offset_s: must be less than half a frame period"));
  EXPECT_THAT(errors, HasSubstr("vehicles.manipulator.camera.color_noise: must be >= 0"));
  EXPECT_THAT(errors, HasSubstr("vehicles.manipulator.camera.lighting.direction_to_light: must not be the zero vector"));
}

TEST(SensingParametersTest, GivenBadNozzleValuesThenEachErrorNamesItsKey) {
  const std::string errors = errorsOf(R"(
scenario: {name: bad}
vehicles:
  sprayer:
    type: sprayer
    sprayer: {nozzle_direction: [0, 0, 0], cone_half_angle: 0, flow_rate: -0.1, paint_color: [255, 300, 0],
              paint_cell_size: 0.1, droplet_rate: 10}
)");
  EXPECT_THAT(errors, HasSubstr("vehicles.sprayer.sprayer.nozzle_direction: must not be the zero vector"));
  EXPECT_THAT(errors, HasSubstr("vehicles.sprayer.sprayer.cone_half_angle: must be > 0"));
  EXPECT_THAT(errors, HasSubstr("vehicles.sprayer.sprayer.flow_rate: must be > 0"));
  EXPECT_THAT(errors, HasSubstr("vehicles.sprayer.sprayer.paint_color"));
  EXPECT_THAT(errors, HasSubstr("vehicles.sprayer.sprayer.paint_cell_size: must be <= 0.05"));
  EXPECT_THAT(errors, HasSubstr("vehicles.sprayer.sprayer.droplet_rate: must be >= 100"));
}

}  // namespace
}  // namespace bondline
