#include "bondline/runner/scenario_run.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/scratch_directory.hpp"

namespace bondline::runner {
namespace {

constexpr const char* kShortFlight = R"(
world: {wind: {steady: [0.5, 0, 0], gust_standard_deviation: 0.5}}
vehicles:
  manipulator:
    type: manipulator
    route: {takeoff_altitude: 1.5, waypoints: [{position: [1.0, 0.0, 2.0], yaw_deg: 30}]}
  sprayer:
    type: sprayer
    start: {position: [0, 3, 0]}
    route: {takeoff_altitude: 1.5, waypoints: [{position: [-1.0, 3.0, 2.0]}]}
)";

ScenarioParameters shortFlight(int seed) {
  // The header goes first so the seed can be spliced in without string surgery.
  const std::string text =
      "scenario: {name: short, seed: " + std::to_string(seed) + ", max_duration_s: 60}" + kShortFlight;
  return loadScenarioText(text, "short.yaml");
}

std::string readFile(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::stringstream buffer;
  buffer << file.rdbuf();
  return buffer.str();
}

// This process's scratch directory (removed at exit): one run folder per name.
std::filesystem::path scratch(const std::string& name) {
  static const testing::ScratchDirectory directory;
  const auto path = directory / name;
  std::filesystem::remove_all(path);
  return path;
}

TEST(ScenarioRunTest, GivenShortFlightWhenRunThenBothVehiclesLandWithoutCollisions) {
  RunOptions options;
  options.output_directory = scratch("short").string();
  options.write_plots = false;
  const RunReport report = runScenario(shortFlight(3), options);
  EXPECT_EQ(report.outcome, "completed") << report.reason;
  ASSERT_EQ(report.vehicles.size(), 2u);
  for (const VehicleReport& vehicle : report.vehicles) {
    EXPECT_EQ(vehicle.collisions, 0) << vehicle.id;
    EXPECT_TRUE(vehicle.finished) << vehicle.id;
    EXPECT_LT(vehicle.tracking_rms_m, 0.1) << vehicle.id;
    EXPECT_GT(vehicle.energy_j, 0.0) << vehicle.id;
    EXPECT_LT(vehicle.max_tilt_rad, 0.6) << vehicle.id;
  }
  const auto json = nlohmann::json::parse(toJson(report));
  for (const char* key : {"scenario", "outcome", "sim_time_s", "wall_time_s", "real_time_factor", "vehicles"}) {
    EXPECT_TRUE(json.contains(key)) << key;
  }
  for (const char* key : {"id", "tracking_rms_m", "max_tilt_rad", "energy_j", "collisions"}) {
    EXPECT_TRUE(json["vehicles"][0].contains(key)) << key;
  }
  EXPECT_TRUE(std::filesystem::exists(options.output_directory + "/telemetry_manipulator.csv"));
}

TEST(ScenarioRunTest, GivenIdenticalSeedsThenTelemetryIsIdentical) {
  RunOptions first;
  first.output_directory = scratch("seed_a").string();
  first.write_plots = false;
  RunOptions second = first;
  second.output_directory = scratch("seed_b").string();
  RunOptions third = first;
  third.output_directory = scratch("seed_c").string();
  runScenario(shortFlight(11), first);
  runScenario(shortFlight(11), second);
  runScenario(shortFlight(12), third);
  for (const char* file : {"/telemetry_manipulator.csv", "/telemetry_sprayer.csv"}) {
    const std::string a = readFile(first.output_directory + file);
    EXPECT_GT(a.size(), 1000u);
    EXPECT_EQ(a, readFile(second.output_directory + file)) << file;
    EXPECT_NE(a, readFile(third.output_directory + file)) << file;
  }
}

TEST(ScenarioRunTest, GivenTooShortTimeLimitThenRunFailsAndSaysWhy) {
  ScenarioParameters scenario = shortFlight(3);
  scenario.max_duration_s = 3.0;
  const RunReport report = runScenario(scenario, RunOptions{});
  EXPECT_EQ(report.outcome, "failed");
  EXPECT_NE(report.reason.find("did not finish its task"), std::string::npos) << report.reason;
}

TEST(ScenarioRunTest, GivenRouteIntoTheWallThenCollisionIsCountedAndRunFails) {
  ScenarioParameters scenario = shortFlight(3);
  scenario.vehicles.resize(1);
  scenario.world.bridge = {BridgeElement{"wall", Vector3(3.0, 0.0, 3.0), Vector3(1.0, 6.0, 6.0),
                                         Quaternion::Identity(), SurfaceMaterial{}}};
  scenario.vehicles[0].route.waypoints = {RouteWaypoint{Vector3(4.0, 0.0, 2.0), 0.0, 0.0}};
  scenario.max_duration_s = 20.0;
  const RunReport report = runScenario(scenario, RunOptions{});
  EXPECT_EQ(report.outcome, "failed");
  EXPECT_GT(report.vehicles[0].collisions, 0);
}

}  // namespace
}  // namespace bondline::runner
