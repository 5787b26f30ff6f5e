#include "bondline/scenario/scenario_parameters.hpp"
#include "scenario_errors.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

namespace bondline {
namespace {

using ::testing::HasSubstr;

constexpr const char* kMinimal = R"(
scenario: {name: minimal}
vehicles:
  manipulator: {type: manipulator}
)";

// Loads `text` and returns the error message, or "" when it is valid.
std::string errorsOf(const std::string& text) { return testing::scenarioErrorsOf(text); }

TEST(ScenarioParametersTest, GivenMinimalScenarioThenReferenceDefaultsApply) {
  const ScenarioParameters scenario = loadScenarioText(kMinimal, "test.yaml");
  ASSERT_EQ(scenario.vehicles.size(), 1u);
  const VehicleParameters& vehicle = scenario.vehicles[0].vehicle;
  EXPECT_EQ(vehicle.id, "manipulator");
  EXPECT_DOUBLE_EQ(vehicle.airframe.mass, 2.083);
  EXPECT_DOUBLE_EQ(vehicle.airframe.thrust_constant, 8.54858e-6);
  EXPECT_EQ(vehicle.airframe.rotors.size(), 4u);
  EXPECT_NEAR(vehicle.airframe.rotors[0].position.x(), 0.314, 1e-12);
  ASSERT_TRUE(vehicle.arm.has_value());
  EXPECT_DOUBLE_EQ(vehicle.arm->home_pose.y(), 0.907);
  EXPECT_EQ(scenario.world.bridge.size(), 3u);  // the reference bridge
  EXPECT_DOUBLE_EQ(scenario.world.step_s, 0.001);
}

TEST(ScenarioParametersTest, GivenNegativeMassThenErrorNamesKeyPathAndValue) {
  const std::string errors = errorsOf(R"(
scenario: {name: bad}
vehicles:
  manipulator: {type: manipulator, airframe: {mass: -2}}
)");
  EXPECT_THAT(errors, HasSubstr("vehicles.manipulator.airframe.mass: must be > 0, got -2"));
}

TEST(ScenarioParametersTest, GivenStiffnessSweepThenItIsReadAndCheckedLikeAnyNumber) {
  const ScenarioParameters scenario = loadScenarioText(R"(
scenario: {name: sweep, stiffness_sweep: [1.0e2, 1.0e5]}
vehicles:
  manipulator: {type: manipulator}
)",
                                                       "test.yaml");
  EXPECT_EQ(scenario.stiffness_sweep, (std::vector<double>{1e2, 1e5}));
  EXPECT_THAT(errorsOf(R"(
scenario: {name: bad, stiffness_sweep: [1.0e2, -3]}
vehicles:
  manipulator: {type: manipulator}
)"),
              HasSubstr("scenario.stiffness_sweep[1]: must be > 0, got -3"));
  EXPECT_THAT(errorsOf(R"(
scenario: {name: bad, stiffness_sweep: [1.0e2], beta_sweep: [0.5]}
vehicles:
  manipulator: {type: manipulator}
)"),
              HasSubstr("scenario.stiffness_sweep: cannot be combined with beta_sweep"));
}

TEST(ScenarioParametersTest, GivenUnknownKeyThenErrorSuggestsTheKnownOne) {
  const std::string errors = errorsOf(R"(
scenario: {name: bad}
vehicles:
  manipulator: {type: manipulator, airframe: {mas: 2}}
)");
  EXPECT_THAT(errors, HasSubstr("vehicles.manipulator.airframe.mas: unknown key (did you mean 'mass'?)"));
}

TEST(ScenarioParametersTest, GivenWrongTypesThenEachIsReported) {
  const std::string errors = errorsOf(R"(
scenario: {name: bad, seed: abc}
world: {step_s: [1, 2], wind: {steady: [1, 2]}}
vehicles:
  sprayer: {type: sprayer, route: {land: perhaps}}
)");
  EXPECT_THAT(errors, HasSubstr("scenario.seed: expected a number, got 'abc'"));
  EXPECT_THAT(errors, HasSubstr("world.step_s: expected a number, got a list"));
  EXPECT_THAT(errors, HasSubstr("world.wind.steady: expected at least 3 numbers, got 2"));
  EXPECT_THAT(errors, HasSubstr("vehicles.sprayer.route.land: expected true or false, got 'perhaps'"));
}

TEST(ScenarioParametersTest, GivenMissingRequiredValuesThenEachIsReported) {
  EXPECT_THAT(errorsOf("vehicles: {a: {type: sprayer}}\n"), HasSubstr("scenario: missing required section"));
  EXPECT_THAT(errorsOf("scenario: {seed: 1}\nvehicles: {a: {type: sprayer}}\n"),
              HasSubstr("scenario.name: missing required text value"));
  EXPECT_THAT(errorsOf("scenario: {name: x}\n"), HasSubstr("vehicles: missing required section"));
  EXPECT_THAT(errorsOf("scenario: {name: x}\nvehicles: {a: {}}\n"), HasSubstr("vehicles.a.type: missing required"));
}

TEST(ScenarioParametersTest, GivenOutOfRangeValuesThenRangeIsNamed) {
  const std::string errors = errorsOf(R"(
scenario: {name: bad}
world: {step_s: 0.5}
vehicles:
  manipulator:
    type: manipulator
    arm: {home_pose: [0, 2.0, 0]}
    sensors: {imu_rate_hz: 0}
    control: {position: {max_tilt: 2}}
    route: {waypoints: [{position: [0, 0, 0.1]}]}
)");
  EXPECT_THAT(errors, HasSubstr("world.step_s: must be <= 0.01, got 0.5"));
  EXPECT_THAT(errors, HasSubstr("vehicles.manipulator.arm.home_pose: joint 2 is outside its limits"));
  EXPECT_THAT(errors, HasSubstr("vehicles.manipulator.sensors.imu_rate_hz: must be >= 1, got 0"));
  EXPECT_THAT(errors, HasSubstr("vehicles.manipulator.control.position.max_tilt: must be <= 1.2, got 2"));
  EXPECT_THAT(errors, HasSubstr("vehicles.manipulator.route.waypoints[0].position: must be at least 0.3 m"));
}

TEST(ScenarioParametersTest, GivenInconsistentVehicleThenErrorsNameTheParts) {
  const std::string errors = errorsOf(R"(
scenario: {name: bad}
vehicles:
  sprayer: {type: sprayer, arm: {}}
  other: {type: helicopter}
  third: {type: manipulator, airframe: {rotor_count: 5}}
)");
  EXPECT_THAT(errors, HasSubstr("vehicles.sprayer.arm: only a manipulator carries an arm"));
  EXPECT_THAT(errors, HasSubstr("vehicles.other.type: must be one of manipulator | sprayer, got 'helicopter'"));
  EXPECT_THAT(errors, HasSubstr("vehicles.third.airframe.rotor_count: must be even"));
  EXPECT_THAT(errors, HasSubstr("less than 1 m from vehicle"));
}

TEST(ScenarioParametersTest, GivenBrokenYamlThenLineIsNamed) {
  EXPECT_THAT(errorsOf("scenario: {name: x\nvehicles: [\n"), HasSubstr("test.yaml: YAML syntax error at line"));
  EXPECT_THAT(errorsOf("- just\n- a list\n"), HasSubstr("expected a YAML mapping at the top level"));
  EXPECT_THAT(errorsOf("scenario: {name: x, seed: .nan}\nvehicles: {a: {type: sprayer}}\n"),
              HasSubstr("scenario.seed: must be a finite number"));
}

TEST(ScenarioParametersTest, GivenBridgeListThenElementsAreRead) {
  const ScenarioParameters scenario = loadScenarioText(R"(
scenario: {name: bridge}
world:
  bridge:
    - {name: wall, center: [5, 0, 2], size: [1, 4, 4], stiffness: 2000, damping: 30}
    - {name: slab, center: [0, 0, 6], size: [8, 8, 0.5], rpy_deg: [0, 22, 0]}
vehicles: {a: {type: sprayer}}
)", "test.yaml");
  ASSERT_EQ(scenario.world.bridge.size(), 2u);
  EXPECT_EQ(scenario.world.bridge[0].name, "wall");
  EXPECT_DOUBLE_EQ(scenario.world.bridge[0].material.stiffness, 2000.0);
  EXPECT_NEAR(scenario.world.bridge[1].orientation.angularDistance(Quaternion::Identity()), 22.0 * M_PI / 180, 1e-9);
  EXPECT_THAT(errorsOf(R"(
scenario: {name: bridge}
world: {bridge: [{name: a, center: [0, 0, 0], size: [1, 1, 1]}, {name: a, center: [0, 0, 0], size: [1, 1, -1]}]}
vehicles: {a: {type: sprayer}}
)"), HasSubstr("duplicate element name 'a'"));
}

TEST(ScenarioParametersTest, EveryShippedScenarioIsValid) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(BONDLINE_SOURCE_DIR "/configs/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(loadScenarioFile(entry.path().string())) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 1);
}

TEST(ScenarioParametersTest, SchemaListsDeclaredKeysWithUnits) {
  const std::vector<SchemaEntry> schema = scenarioSchema();
  bool found_mass = false;
  for (const SchemaEntry& entry : schema) {
    if (entry.path == "vehicles.<id>.airframe.mass") {
      found_mass = true;
      EXPECT_EQ(entry.unit, "kg");
      EXPECT_EQ(entry.range_text, "> 0");
      EXPECT_EQ(entry.default_text, "2.083");
    }
  }
  EXPECT_TRUE(found_mass);
  EXPECT_GT(schema.size(), 100u);
}

}  // namespace
}  // namespace bondline

namespace bondline {
namespace {

TEST(ScenarioParametersTest, GivenSkillParametersThenTheyLoadAndBadOnesAreNamed) {
  const ScenarioParameters scenario = loadScenarioText(R"(
scenario: {name: skills}
vehicles:
  manipulator: {type: manipulator, skills: {contact: {approach_speed: 0.05, beta: 0.3}, approach: {model_correction: false}}}
)",
                                                       "test.yaml");
  const SkillParameters& skills = scenario.vehicles[0].skills;
  EXPECT_DOUBLE_EQ(skills.contact.approach_speed, 0.05);
  EXPECT_DOUBLE_EQ(skills.contact.beta, 0.3);
  EXPECT_FALSE(skills.approach.model_correction);
  EXPECT_DOUBLE_EQ(skills.flight.cruise_speed, 1.5);  // the default

  const std::string errors = errorsOf(R"(
scenario: {name: bad}
vehicles:
  manipulator: {type: manipulator, skills: {contact: {beta: 2, standoff_m: 0.2, slow_distance_m: 0.3}, flight: {speed: 1}}}
)");
  EXPECT_THAT(errors, HasSubstr("vehicles.manipulator.skills.contact.beta: must be"));
  EXPECT_THAT(errors, HasSubstr("vehicles.manipulator.skills.contact.slow_distance_m: must be below contact.standoff_m"));
  EXPECT_THAT(errors, HasSubstr("vehicles.manipulator.skills.flight.speed: unknown key"));
}

TEST(ScenarioParametersTest, GivenSprayAndCameraWaypointsAndPerceptionThenTheyAreRead) {
  const ScenarioParameters scenario = loadScenarioText(R"(
scenario: {name: spray}
vehicles:
  sprayer:
    type: sprayer
    route: {waypoints: [{position: [4, 0, 3], hold_s: 2, spray_on: true}, {position: [3, 0, 3], speed: 0.4}]}
  manipulator:
    type: manipulator
    start: {position: [0, -3, 0]}
    route: {waypoints: [{position: [4, -1, 3]}, {position: [4, 1, 3], camera_on: true, speed: 0.25}]}
    perception: {lock: {min_consecutive_detections: 4}}
)", "test.yaml");
  const VehicleSetup& sprayer = scenario.vehicles[0];
  ASSERT_EQ(sprayer.route.waypoints.size(), 2u);
  EXPECT_TRUE(sprayer.route.waypoints[0].spray_on);
  EXPECT_FALSE(sprayer.route.waypoints[0].camera_on);
  EXPECT_DOUBLE_EQ(sprayer.route.waypoints[0].speed, 0.0) << "0: the route's cruise speed";
  EXPECT_DOUBLE_EQ(sprayer.route.waypoints[1].speed, 0.4);
  EXPECT_FALSE(sprayer.perception.has_value());
  const VehicleSetup& manipulator = scenario.vehicles[1];
  EXPECT_TRUE(manipulator.route.waypoints[1].camera_on);
  ASSERT_TRUE(manipulator.perception.has_value());
  EXPECT_EQ(manipulator.perception->lock.min_consecutive_detections, 4);
  EXPECT_DOUBLE_EQ(manipulator.perception->kalman.rate_hz, 50.0) << "the rest keeps its defaults";
}

TEST(ScenarioParametersTest, GivenSprayOrCameraWhereTheVehicleCannotThenEachIsAnError) {
  const std::string errors = errorsOf(R"(
scenario: {name: bad}
vehicles:
  manipulator:
    type: manipulator
    route: {waypoints: [{position: [4, 0, 3], hold_s: 2, spray_on: true}, {position: [4, 1, 3], speed: 0.01}]}
    perception: {}
  sprayer:
    type: sprayer
    start: {position: [3, 3, 0]}
    route: {waypoints: [{position: [4, 3, 3], spray_on: true}, {position: [4, 2, 3], camera_on: true}]}
    perception: {}
)");
  EXPECT_THAT(errors, HasSubstr("vehicles.manipulator.route.waypoints[0].spray_on: only a sprayer can spray"));
  EXPECT_THAT(errors, HasSubstr("vehicles.manipulator.route.waypoints[1].speed: must be 0 or at least 0.05 m/s"));
  EXPECT_THAT(errors, HasSubstr("vehicles.manipulator.perception: no route waypoint has camera_on"));
  EXPECT_THAT(errors, HasSubstr("vehicles.sprayer.route.waypoints[0].spray_on: sprays for hold_s"));
  EXPECT_THAT(errors, HasSubstr("vehicles.sprayer.route.waypoints[1].camera_on: the vehicle has no camera"));
  EXPECT_THAT(errors, HasSubstr("vehicles.sprayer.perception: the vehicle has no camera"));
}

TEST(ScenarioParametersTest, GivenSitesOnTheStructureThenTheyLoadWithUnitNormals) {
  const ScenarioParameters scenario = loadScenarioText(R"(
scenario: {name: sites}
vehicles:
  manipulator: {type: manipulator}
sites:
  - {name: pier-wall, point: [6.0, 0.0, 3.0], normal: [-1, 0, 0], description: the pier's face}
  - {name: girder-68, point: [0.8876, 2.5, 7.3218], normal: [-0.374607, 0.0, -0.927184]}
)", "test.yaml");
  ASSERT_EQ(scenario.sites.size(), 2u);
  EXPECT_EQ(scenario.sites[0].name, "pier-wall");
  EXPECT_EQ(scenario.sites[0].description, "the pier's face");
  EXPECT_TRUE(scenario.sites[0].point.isApprox(Vector3(6.0, 0.0, 3.0)));
  EXPECT_EQ(scenario.sites[1].description, "");
  EXPECT_NEAR(scenario.sites[1].normal.norm(), 1.0, 1e-12) << "normalised at load";
}

TEST(ScenarioParametersTest, GivenBadSitesThenEachProblemNamesItsKeyPath) {
  const std::string errors = errorsOf(R"(
scenario: {name: bad}
vehicles:
  manipulator: {type: manipulator}
sites:
  - {name: wall, point: [6.0, 0.0, 3.0], normal: [-1, 0, 0]}
  - {name: wall, point: [6.0, 1.0, 3.0], normal: [-1, 0, 0]}
  - {name: air, point: [3.0, 0.0, 3.0], normal: [-1, 0, 0]}
  - {name: inward, point: [6.0, 0.0, 2.0], normal: [1, 0, 0]}
  - {name: long, point: [6.0, 0.0, 1.0], normal: [-0.5, 0, 0]}
  - {point: [6.0, 0.0, 1.5], normal: [-1, 0, 0], colour: red}
)");
  EXPECT_THAT(errors, HasSubstr("sites[1].name: duplicate site name 'wall'"));
  EXPECT_THAT(errors, HasSubstr("sites[2].point: not on a bridge element's surface: 3.000 m from the nearest, 'pier_wall'"));
  EXPECT_THAT(errors, HasSubstr("sites[3].normal: points into bridge element 'pier_wall'"));
  EXPECT_THAT(errors, HasSubstr("sites[4].normal: must be a unit vector, its length is 0.5"));
  EXPECT_THAT(errors, HasSubstr("sites[5].name:"));
  EXPECT_THAT(errors, HasSubstr("sites[5].colour: unknown key"));
  EXPECT_THAT(errors, ::testing::Not(HasSubstr("sites[0]")));
}

TEST(ScenarioParametersTest, GivenTheBridgeMissionScenariosThenTheirSitesAreTheMissionTargets) {
  for (const char* name : {"bridge_mission", "bridge_mission_incline"}) {
    const ScenarioParameters scenario =
        loadScenarioFile(std::string(BONDLINE_SOURCE_DIR "/configs/scenarios/") + name + ".yaml");
    ASSERT_FALSE(scenario.sites.empty()) << name;
    ASSERT_EQ(scenario.missions.size(), 1u) << name;
    EXPECT_TRUE(scenario.sites[0].point.isApprox(scenario.missions[0].mission.target, 1e-9)) << name;
    EXPECT_TRUE(scenario.sites[0].normal.isApprox(scenario.missions[0].mission.normal.normalized(), 1e-6)) << name;
  }
}

}  // namespace
}  // namespace bondline
