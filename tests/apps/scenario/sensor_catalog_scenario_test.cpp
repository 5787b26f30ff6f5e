// The scenario's `sensors:` section, a manipulator's `arm.sensor` and a
// mission's `sensor`: read, validated once at load, and refused with the
// field and the reason.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>

#include "bondline/scenario/scenario_parameters.hpp"
#include "scenario_errors.hpp"

namespace bondline {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::string errorsOf(const std::string& text) { return testing::scenarioErrorsOf(text); }

// The pier wall of the reference bridge, a team, and a mission whose sensor is `sensor`.
std::string missionScenario(const std::string& sensor, const std::string& sensors_section = "") {
  return R"(
scenario: {name: sensors}
vehicles:
  manipulator: {type: manipulator, start: {position: [0, -2, 0]}}
  sprayer: {type: sprayer, start: {position: [0, 2, 0]}}
)" + sensors_section +
         R"(
missions:
  wall: {target: [6.0, 0.0, 3.0], normal: [-1, 0, 0], force_n: 5, cure_s: 300, worklife_s: 600, sensor: )" +
         sensor + R"(, sprayer: sprayer, manipulator: manipulator}
)";
}

TEST(SensorCatalogScenario, GivenASensorsSectionThenItsEntriesJoinTheEmbeddedOnesAsDeclared) {
  const ScenarioParameters scenario = loadScenarioText(missionScenario("logger", R"(
sensors:
  logger: {mass_kg: 0.25, size_m: [0.06, 0.05, 0.04], centre_of_mass_m: [0.0, 0.01, -0.005], contact_face: -x,
           description: data logger}
  tilt_meter: {mass_kg: 0.1, size_m: [0.07, 0.05, 0.035]}
)"),
                                                       "test.yaml");
  EXPECT_EQ(scenario.sensors.names(), "accelerometer, strain_gauge, tilt_meter, logger");
  const SensorPayload& logger = *scenario.sensors.find("logger");
  EXPECT_DOUBLE_EQ(logger.mass_kg, 0.25);
  EXPECT_TRUE(logger.size_m.isApprox(Vector3(0.06, 0.05, 0.04)));
  EXPECT_TRUE(logger.centre_of_mass_m.isApprox(Vector3(0.0, 0.01, -0.005)));
  EXPECT_EQ(logger.contact_face, SensorFace::minus_x);
  EXPECT_EQ(logger.description, "data logger");
  EXPECT_DOUBLE_EQ(logger.thickness(), 0.06);  // glued on -x: its depth is along x
  EXPECT_DOUBLE_EQ(scenario.sensors.find("tilt_meter")->mass_kg, 0.1) << "the file's entry replaces the embedded one";
  EXPECT_EQ(scenario.missions.at(0).mission.sensor_type, "logger");
  // The vehicle starts with the embedded accelerometer unless arm.sensor says otherwise.
  EXPECT_EQ(scenario.vehicles.at(0).vehicle.arm->sensor.name, "accelerometer");
}

TEST(SensorCatalogScenario, GivenBadEntriesThenEachIsRefusedWithItsKeyAndReason) {
  const std::string errors = errorsOf(missionScenario("accelerometer", R"(
sensors:
  anvil: {mass_kg: 0.3, size_m: [0.04, 0.04, 0.02]}
  lopsided: {mass_kg: 0.05, size_m: [0.04, 0.04, 0.02], centre_of_mass_m: [0.0, 0.0, 0.015]}
  flat: {mass_kg: 0.01, size_m: [0.04, 0.04, 0.001]}
  sideways: {mass_kg: 0.05, size_m: [0.04, 0.04, 0.02], contact_face: bottom}
  shapeless: {mass_kg: 0.05}
)"));
  EXPECT_THAT(errors, HasSubstr("sensors.anvil.mass_kg"));
  EXPECT_THAT(errors, HasSubstr("0.25"));
  EXPECT_THAT(errors, HasSubstr("sensors.lopsided.centre_of_mass_m: must lie inside the housing: |z| <= 0.01 m, got 0.015"));
  EXPECT_THAT(errors, HasSubstr("sensors.flat.size_m"));
  EXPECT_THAT(errors, HasSubstr("sensors.sideways.contact_face: must be one of +x | -x | +y | -y | +z | -z, got 'bottom'"));
  EXPECT_THAT(errors, HasSubstr("sensors.shapeless.size_m"));
}

TEST(SensorCatalogScenario, GivenAMissionWithAnUnknownSensorThenItIsRefusedNamingTheKnownOnes) {
  EXPECT_THAT(errorsOf(missionScenario("thermometer")),
              HasSubstr("missions.wall.sensor: unknown sensor 'thermometer' (known: accelerometer, strain_gauge, "
                        "tilt_meter)"));
  EXPECT_THAT(errorsOf(missionScenario("logger", "sensors: {logger: {mass_kg: 0.2, size_m: [0.05, 0.05, 0.03]}}\n")),
              Not(HasSubstr("logger")));
  EXPECT_EQ(errorsOf(missionScenario("tilt_meter")), "");
}

TEST(SensorCatalogScenario, GivenArmSensorThenTheVehicleStartsWithItAndTheOldPayloadKeysSayWhereTheyWent) {
  const ScenarioParameters scenario = loadScenarioText(R"(
scenario: {name: arm}
vehicles:
  manipulator: {type: manipulator, arm: {sensor: tilt_meter}}
)",
                                                       "test.yaml");
  const ArmParameters& arm = *scenario.vehicles.at(0).vehicle.arm;
  EXPECT_EQ(arm.sensor.name, "tilt_meter");
  EXPECT_DOUBLE_EQ(arm.endEffectorReach(), arm.link3_length + arm.tool_length + 0.035);
  VehicleParameters with_accelerometer = scenario.vehicles.at(0).vehicle;
  with_accelerometer.arm->sensor = SensorPayload{};
  EXPECT_NEAR(scenario.vehicles.at(0).vehicle.totalMass() - with_accelerometer.totalMass(), 0.07, 1e-12);
  const std::string errors = errorsOf(R"(
scenario: {name: arm}
vehicles:
  manipulator: {type: manipulator, arm: {sensor: thermometer, payload_mass: 0.12}}
)");
  EXPECT_THAT(errors, HasSubstr("vehicles.manipulator.arm.sensor: unknown sensor 'thermometer' (known: accelerometer"));
  EXPECT_THAT(errors, HasSubstr("vehicles.manipulator.arm.payload_mass: moved to sensors.<name>"));
}

TEST(SensorCatalogScenario, GivenTheSchemaThenItListsTheSensorKeysWithUnitsAndRanges) {
  std::map<std::string, SchemaEntry> by_path;
  for (const SchemaEntry& entry : scenarioSchema()) by_path[entry.path] = entry;
  ASSERT_TRUE(by_path.count("sensors.<name>.mass_kg"));
  EXPECT_EQ(by_path["sensors.<name>.mass_kg"].unit, "kg");
  EXPECT_EQ(by_path["sensors.<name>.mass_kg"].default_text, "required");
  EXPECT_EQ(by_path["sensors.<name>.mass_kg"].range_text, ">= 0 and <= 0.25");
  for (const char* key : {"sensors", "sensors.<name>.size_m", "sensors.<name>.centre_of_mass_m",
                          "sensors.<name>.contact_face", "sensors.<name>.description", "vehicles.<id>.arm.sensor"}) {
    EXPECT_TRUE(by_path.count(key)) << key;
  }
  EXPECT_EQ(by_path["sensors.<name>.contact_face"].default_text, "-z");
}

TEST(SensorCatalogScenario, GivenKeptReachKinematicsThenTheReachCheckAnswersAsAFreshOneWithOneArmPerManipulatorAndSensor) {
  const ScenarioParameters scenario = loadScenarioText(missionScenario("tilt_meter"), "sensors");
  MissionSpec mission = scenario.missions.front().mission;
  ReachKinematics kept;
  // Over the force range and for two sensors: the kept kinematics answer
  // exactly as a fresh one per call (what `bondline serve` checked before).
  for (const char* sensor : {"tilt_meter", "accelerometer"}) {
    mission.sensor_type = sensor;
    for (const double force_n : {5.0, 15.0, 25.0, 40.0}) {
      mission.force_n = force_n;
      const auto fresh = missionWorldIssues(mission, scenario.world, scenario.vehicles, &scenario.sensors);
      const auto reused = missionWorldIssues(mission, scenario.world, scenario.vehicles, &scenario.sensors, &kept);
      EXPECT_EQ(joinFieldIssues(reused), joinFieldIssues(fresh)) << sensor << " at " << force_n << " N";
    }
  }
  // One arm per manipulator and sensor, the same instance each time.
  ArmParameters arm = *scenario.vehicles.front().vehicle.arm;
  arm.sensor = *scenario.sensors.find("tilt_meter");
  const ArmKinematics& first = kept.forArm("manipulator", arm);
  EXPECT_EQ(&kept.forArm("manipulator", arm), &first);
  arm.sensor = *scenario.sensors.find("accelerometer");
  EXPECT_NE(&kept.forArm("manipulator", arm), &first);
}

}  // namespace
}  // namespace bondline
