// The whole sensor-mount mission in one process: world, both skill agents and
// the orchestrator over Cyclone DDS on a private loopback domain. The cure is
// shortened to 20 s for CI; `bondline run bridge_mission` runs the full 300 s.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "bondline/scenario/scenario_parameters.hpp"
#include "bondline/runner/scenario_run.hpp"

namespace bondline::runner {
namespace {

ScenarioParameters shortCure(const std::string& file) {
  ScenarioParameters scenario = loadScenarioFile(std::string(BONDLINE_SOURCE_DIR) + "/configs/scenarios/" + file);
  scenario.world.bond.cure_s = 20.0;
  for (ScheduledMission& scheduled : scenario.missions) scheduled.mission.cure_s = 20.0;
  scenario.max_duration_s = 300.0;
  return scenario;
}

// Issue 6's goals for a one-mission scenario with a shortened cure, each
// limit inside its goal and near what these runs measure (default seeds, 20 s
// cures, main at cef0f79; issue 18): placement 0.61 mm (pier wall) and 0.82 mm
// (girder) against the contact goal of 1 cm: 3 mm, 2.2 mm of margin (one seed
// each and deterministic; over seeds 1-10 the full missions scatter 2.6-11 mm
// and 1.0-47 mm, docs/BENCHMARKS.md, which is why no multi-seed placement goal
// is claimed for the missions); orientation 0.99998 and 0.99997 against
// >= 0.9995: 0.9998, seven times the worst measured deficit from 1; the cure force
// 5.032 and 5.016 N: within 0.1 N of 5 N (the 2 % goal; three times the
// worst); the touch's impact (the largest force on the tool from the approach
// to the end of the cure) below `max_impact_n`.
void expectSensorBondedOnTheBlob(const RunReport& report, double max_impact_n) {
  ASSERT_EQ(report.outcome, "completed") << report.reason;
  ASSERT_EQ(report.missions.size(), 1u);
  const MissionRunReport& mission = report.missions[0];
  EXPECT_EQ(mission.outcome, "completed") << mission.reason;
  EXPECT_EQ(mission.bond, "formed") << mission.bond_reason;
  EXPECT_LT(mission.placement_error_m, 3e-3);
  EXPECT_GE(mission.orientation_dot, 0.9998);
  // The force the sensor is pressed on with, not the sensor's reading with the tool's weight in it.
  EXPECT_NEAR(mission.cure.force_mean_n, 5.0, 0.1);
  EXPECT_EQ(mission.cure.contact_lost_count, 0);
  EXPECT_GE(mission.cure.cure_s, 20.0);
  EXPECT_GT(mission.max_impact_n, 5.0) << "the press itself is 5 N";
  EXPECT_LT(mission.max_impact_n, max_impact_n);
  // The detach counts: let go of, the sensor is a box on the face and the
  // rod, backing off, presses on its back as the force ramps down (the press
  // itself, 5 N measured on it) and does not strike it (before the sensor had
  // a collision shape the rod met the face through it at 86-154 N).
  EXPECT_GT(mission.max_impact_by_phase_n.detach, 4.0);
  EXPECT_LT(mission.max_impact_by_phase_n.detach, 10.0);
  EXPECT_LE(mission.max_impact_by_phase_n.detach, mission.max_impact_n);
  // The phases in the mission machine's order, each after the one before.
  const std::vector<std::string> expected{"preflight", "spray", "detect", "approach", "contact", "cure", "detach"};
  ASSERT_EQ(mission.phases.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(mission.phases[i].name, expected[i]);
    if (i > 0) {
      EXPECT_GE(mission.phases[i].start_s, mission.phases[i - 1].start_s);
    }
  }
  // The detection the mission acted on is where the resin really is: 2.10 and
  // 2.00 mm measured against the 1 cm goal; 4 mm, about twice that.
  ASSERT_TRUE(mission.paint_centroid_m && mission.blob_estimate_m);
  EXPECT_LT((*mission.paint_centroid_m - *mission.blob_estimate_m).norm(), 4e-3);
  for (const VehicleReport& vehicle : report.vehicles) {
    EXPECT_EQ(vehicle.collisions, 0) << vehicle.id;
    EXPECT_TRUE(vehicle.finished) << vehicle.id << " is still armed";
  }
}

TEST(MissionRun, GivenThePierWallMissionThenTheSensorIsBondedOnTheBlob) {
  // 11.1 N measured (the 1e5 N/m wall met at the slow approach speed; 8.4 N
  // before the servos' rotor inertia sat on the joints' own rates, seeds 1-6
  // now 9.2-13.3 N): 13 N.
  const RunReport report = runScenario(shortCure("bridge_mission.yaml"), RunOptions{});
  expectSensorBondedOnTheBlob(report, 13.0);
  EXPECT_EQ(report.missions.at(0).sensor, "accelerometer");
}

// The 68 degree girder underside: the tool's weight lies mostly along the
// normal, so a contact check that still saw it after the sensor was zeroed
// pressed into free air and met the girder 12 cm up the slope.
// The mission names the tilt meter: the ground crew mounts it from the
// take-off goal, so the sensor bonded under the girder is the 120 g one.
TEST(MissionRun, GivenTheGirderUndersideMissionThenTheSensorIsBondedOnTheBlob) {
  // 18.5 N measured: under the girder the vehicle's weight leans on the touch
  // (14.4 N before the servos' rotor inertia sat on the joints' own rates;
  // seeds 1-6 now 16.3-21.0 N): 21 N.
  const RunReport report = runScenario(shortCure("bridge_mission_incline.yaml"), RunOptions{});
  expectSensorBondedOnTheBlob(report, 21.0);
  EXPECT_EQ(report.missions.at(0).sensor, "tilt_meter");
}

// A mission runs the perception with the scenario's parameters: a colour
// window of blue sees no orange resin, the search finds nothing to lock on and
// the mission fails in detect (with the defaults it completes, above); a lock
// that wants three times the consecutive detections locks later.
TEST(MissionRun, GivenPerceptionParametersInTheScenarioThenTheMissionsPerceptionUsesThem) {
  const auto manipulatorOf = [](ScenarioParameters& scenario) -> VehicleSetup& {
    for (VehicleSetup& setup : scenario.vehicles) {
      if (setup.vehicle.type == VehicleType::manipulator) return setup;
    }
    throw std::runtime_error("no manipulator");
  };
  const auto detectPhase = [](const MissionRunReport& mission) {
    for (const PhaseSpan& phase : mission.phases) {
      if (phase.name == "detect") return phase;
    }
    return PhaseSpan{};
  };

  ScenarioParameters blind = shortCure("bridge_mission.yaml");
  PerceptionParameters blue;
  blue.detector.hsv_low = {100.0, 150.0, 50.0};
  blue.detector.hsv_high = {130.0, 255.0, 255.0};
  manipulatorOf(blind).perception = blue;
  const RunReport blind_report = runScenario(blind, RunOptions{});
  ASSERT_EQ(blind_report.missions.size(), 1u);
  const MissionRunReport& blind_mission = blind_report.missions[0];
  EXPECT_EQ(blind_mission.outcome, "failed");
  ASSERT_FALSE(blind_mission.phases.empty());
  EXPECT_EQ(blind_mission.phases.back().name, "detect") << blind_mission.reason;
  EXPECT_FALSE(blind_mission.blob_estimate_m.has_value());

  ScenarioParameters patient = shortCure("bridge_mission.yaml");
  ScenarioParameters standard = shortCure("bridge_mission.yaml");
  PerceptionParameters slow_lock;
  slow_lock.lock.min_consecutive_detections = 3 * PerceptionParameters{}.lock.min_consecutive_detections;
  manipulatorOf(patient).perception = slow_lock;
  const RunReport patient_report = runScenario(patient, RunOptions{});
  const RunReport standard_report = runScenario(standard, RunOptions{});
  ASSERT_EQ(patient_report.outcome, "completed") << patient_report.reason;
  ASSERT_EQ(standard_report.outcome, "completed") << standard_report.reason;
  const PhaseSpan patient_detect = detectPhase(patient_report.missions[0]);
  const PhaseSpan standard_detect = detectPhase(standard_report.missions[0]);
  // 20 more frames at 30 Hz: about 0.67 s more before the lock.
  EXPECT_GT(patient_detect.end_s - patient_detect.start_s, standard_detect.end_s - standard_detect.start_s + 0.5);
}

// Two missions queued at once, on the pier wall 1 m apart: each is measured
// against its own sensor and its own resin (before, both were measured against
// the last sensor released and all the resin on the wall, so the first
// mission's figures were the second's).
TEST(MissionRun, GivenTwoQueuedMissionsThenEachIsMeasuredOnItsOwnSensorAndResin) {
  ScenarioParameters scenario = shortCure("bridge_mission.yaml");
  ScheduledMission north = scenario.missions[0];
  north.mission.id = "pier_wall_north";
  north.mission.target = Vector3(6.0, 1.0, 3.0);
  scenario.missions.push_back(north);
  scenario.max_duration_s = 400.0;
  const RunReport report = runScenario(scenario, RunOptions{});
  ASSERT_EQ(report.outcome, "completed") << report.reason;
  ASSERT_EQ(report.missions.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const MissionRunReport& mission = report.missions[i];
    const double target_y = i == 0 ? 0.0 : 1.0;
    SCOPED_TRACE(mission.id);
    EXPECT_EQ(mission.outcome, "completed") << mission.reason;
    EXPECT_EQ(mission.bond, "formed") << mission.bond_reason;
    ASSERT_TRUE(mission.sensor_position_m && mission.paint_centroid_m);
    // Its own resin and its own sensor: both within 2 cm of its target (11 and
    // 6 mm measured), 1 m from the other mission's.
    EXPECT_NEAR(mission.paint_centroid_m->y(), target_y, 0.02);
    EXPECT_NEAR(mission.sensor_position_m->y(), target_y, 0.02);
    EXPECT_EQ(mission.face, report.missions[0].face);  // the same pier wall face
    EXPECT_LT(mission.placement_error_m, 0.01);  // 0.6 and 5.0 mm measured
    // On a 1e5 N/m wall the sensor sits on the surface: depth within 0.2 mm
    // (the contact solver's margin: -131 um and under 100 um measured; -65
    // and -28 um before the servos' rotor inertia sat on the joints' own
    // rates, docs/BENCHMARKS.md "The arm's rotor inertia"; a 5 N press on
    // this wall alone is 50 um).
    EXPECT_NEAR(mission.placement_depth_m, 0.0, 2e-4);
    // The given normal is the wall's: both orientation figures agree.
    EXPECT_NEAR(mission.orientation_dot, mission.orientation_dot_given_normal, 1e-9);
    EXPECT_GE(mission.orientation_dot, 0.9998);  // 0.99998, 0.99999 measured (goal 0.9995)
    // The force error keeps its sign: it is the mean minus the reference.
    EXPECT_EQ(mission.cure.force_reference_n, 5.0);
    EXPECT_DOUBLE_EQ(mission.cure.force_error_n, mission.cure.force_mean_n - 5.0);
    EXPECT_DOUBLE_EQ(mission.cure.force_error_pct, 100.0 * mission.cure.force_error_n / 5.0);
  }
}

// The scenario's mission_policy is the orchestrator's: with a blind camera
// (blue colour window) the search gives up after the policy's 5 s, not the
// default 60 s.
TEST(MissionRun, GivenAMissionPolicyInTheScenarioThenTheOrchestratorUsesIt) {
  ScenarioParameters blind = shortCure("bridge_mission.yaml");
  for (VehicleSetup& setup : blind.vehicles) {
    if (setup.vehicle.type != VehicleType::manipulator) continue;
    PerceptionParameters blue;
    blue.detector.hsv_low = {100.0, 150.0, 50.0};
    blue.detector.hsv_high = {130.0, 255.0, 255.0};
    setup.perception = blue;
  }
  blind.mission_policy.search_timeout_s = 5.0;
  const RunReport report = runScenario(blind, RunOptions{});
  ASSERT_EQ(report.missions.size(), 1u);
  const MissionRunReport& mission = report.missions[0];
  EXPECT_EQ(mission.outcome, "failed");
  ASSERT_FALSE(mission.phases.empty());
  const PhaseSpan& detect = mission.phases.back();
  EXPECT_EQ(detect.name, "detect") << mission.reason;
  EXPECT_NE(mission.reason.find("within 5 s of searching"), std::string::npos) << mission.reason;
  // The flight to the search standoff (about 9 s), then the 5 s search: 14.07 s
  // measured; with the default 60 s search it would pass a minute.
  EXPECT_NEAR(detect.end_s - detect.start_s, 14.07, 2.0) << mission.reason;
}

TEST(MissionRun, GivenAMissionWithAnOutOfRangeForceThenNothingStartsAndTheFieldIsNamed) {
  ScenarioParameters scenario = shortCure("bridge_mission.yaml");
  scenario.missions[0].mission.force_n = 80.0;
  const RunReport report = runScenario(scenario, RunOptions{});
  EXPECT_EQ(report.outcome, "failed");
  EXPECT_NE(report.reason.find("missions.pier_wall.force_n"), std::string::npos) << report.reason;
  EXPECT_EQ(report.sim_time_s, 0.0);
}

}  // namespace
}  // namespace bondline::runner
