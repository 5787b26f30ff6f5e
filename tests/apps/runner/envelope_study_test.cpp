// The envelope study's pieces: the draw, the generated scenarios, reading
// a trial back and adding the trials up; and one small study run as a user
// runs it (`bondline sweep`), which is the version CI runs.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "bondline/agents/contact/reachable_force.hpp"
#include "bondline/core/config_error.hpp"
#include "bondline/runner/envelope_study.hpp"
#include "bondline/runner/scenario_run.hpp"
#include "bondline/scenario/scenario_parameters.hpp"
#include "support/child_process.hpp"
#include "support/scratch_directory.hpp"

namespace bondline::runner {
namespace {

EnvelopeStudyParameters smallStudy(int trials, std::uint64_t seed) {
  EnvelopeStudyParameters parameters;
  parameters.trials = trials;
  parameters.seed = seed;
  return parameters;
}

// Which of `count` equal strata of `range` the value falls in.
int stratum(double value, StudyRange range, int count) {
  return static_cast<int>(std::floor((value - range.low) / (range.high - range.low) * count));
}

TEST(EnvelopeSample, GivenTheSameSeedWhenDrawnTwiceThenTheTrialsAreTheSameAndAnotherSeedDrawsOthers) {
  const auto first = sampleEnvelopeTrials(smallStudy(50, 7));
  const auto again = sampleEnvelopeTrials(smallStudy(50, 7));
  const auto other = sampleEnvelopeTrials(smallStudy(50, 8));
  ASSERT_EQ(first.size(), 50u);
  int differing = 0;
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i].seed, again[i].seed);
    EXPECT_EQ(first[i].face_angle_deg, again[i].face_angle_deg);
    EXPECT_EQ(first[i].force_n, again[i].force_n);
    EXPECT_EQ(first[i].stiffness_n_per_m, again[i].stiffness_n_per_m);
    if (first[i].face_angle_deg != other[i].face_angle_deg) ++differing;
  }
  EXPECT_EQ(differing, 50);
}

// Seeded randomized invariant: over several seeds and sizes, every dimension
// fills each of its strata exactly once (log-uniform ones in log space).
TEST(EnvelopeSample, GivenAnySeedWhenDrawnThenEachDimensionTakesEveryStratumExactlyOnce) {
  for (const std::uint64_t seed : {1ull, 2ull, 99ull, 123456789ull}) {
    for (const int count : {1, 7, 60}) {
      const EnvelopeStudyParameters parameters = smallStudy(count, seed);
      const auto trials = sampleEnvelopeTrials(parameters);
      std::set<int> angle, payload, force, wind, gust, stiffness, damping;
      const StudyRange log_stiffness{std::log(parameters.stiffness_n_per_m.low), std::log(parameters.stiffness_n_per_m.high)};
      const StudyRange log_damping{std::log(parameters.damping_n_s_per_m.low), std::log(parameters.damping_n_s_per_m.high)};
      for (const EnvelopeTrial& trial : trials) {
        angle.insert(stratum(trial.face_angle_deg, parameters.face_angle_deg, count));
        payload.insert(stratum(trial.payload_kg, parameters.payload_kg, count));
        force.insert(stratum(trial.force_n, parameters.force_n, count));
        wind.insert(stratum(trial.wind_speed_m_per_s, parameters.wind_speed_m_per_s, count));
        gust.insert(stratum(trial.gust_standard_deviation_m_per_s, parameters.gust_standard_deviation_m_per_s, count));
        stiffness.insert(stratum(std::log(trial.stiffness_n_per_m), log_stiffness, count));
        damping.insert(stratum(std::log(trial.damping_n_s_per_m), log_damping, count));
        EXPECT_LE(std::abs(trial.target_offset_along_m), parameters.target_offset_m);
        EXPECT_LE(std::abs(trial.target_offset_across_m), parameters.target_offset_m);
        EXPECT_GE(trial.wind_direction_rad, 0.0);
        EXPECT_LT(trial.wind_direction_rad, 2.0 * M_PI);
      }
      for (const auto* strata : {&angle, &payload, &force, &wind, &gust, &stiffness, &damping}) {
        EXPECT_EQ(static_cast<int>(strata->size()), count) << "seed " << seed;
        EXPECT_EQ(*strata->begin(), 0);
        EXPECT_EQ(*strata->rbegin(), count - 1);
      }
    }
  }
}

TEST(EnvelopeFace, GivenTheEndsOfTheAngleRangeThenTheFaceIsAWallFacingTheVehiclesOrTheDeckUnderside) {
  EnvelopeTrial wall;
  wall.face_angle_deg = 0.0;
  const StudyFace vertical = studyFace(wall);
  EXPECT_NEAR(vertical.outward_normal[0], -1.0, 1e-12);
  EXPECT_NEAR(vertical.outward_normal[2], 0.0, 1e-12);
  EXPECT_NEAR(vertical.along_slope[2], 1.0, 1e-12);  // up the wall
  EnvelopeTrial underside;
  underside.face_angle_deg = 90.0;
  const StudyFace overhead = studyFace(underside);
  EXPECT_NEAR(overhead.outward_normal[2], -1.0, 1e-12);
  EXPECT_NEAR(overhead.outward_normal[0], 0.0, 1e-12);
}

// Every generated scenario loads, and its mission passes the same check
// `config check` and POST /v1/missions apply: the target lies on the face
// (within 2 cm) and the normal is the face's (within 5 degrees).
TEST(EnvelopeScenario, GivenRandomTrialsWhenTheirScenariosLoadThenTheMissionTargetsTheGeneratedFace) {
  EnvelopeStudyParameters parameters = smallStudy(40, 2024);
  parameters.cure_s = 30.0;
  std::vector<EnvelopeTrial> trials = sampleEnvelopeTrials(parameters);
  EnvelopeTrial edge = trials.front();
  edge.face_angle_deg = 0.0;
  trials.push_back(edge);
  edge.face_angle_deg = 90.0;
  trials.push_back(edge);
  int refused = 0;
  for (const EnvelopeTrial& trial : trials) {
    const std::string yaml = trialScenarioYaml(trial, parameters);
    // What the manipulator can hold there: the loader refuses more, naming force_n.
    EnvelopeTrial gentle = trial;
    gentle.force_n = 1.0;
    const ScenarioParameters world = loadScenarioText(trialScenarioYaml(gentle, parameters), "gentle");
    const VehicleSetup& manipulator = world.vehicles.front().vehicle.arm ? world.vehicles.front() : world.vehicles.back();
    const contact::ReachableForce reach = contact::reachablePressingForce(
        manipulator.vehicle, manipulator.controller, world.world.gravity, trial.face_angle_deg * M_PI / 180.0,
        world.world.wind);
    if (trial.force_n > reach.max_force_n) {
      ++refused;
      try {
        (void)loadScenarioText(yaml, "trial");
        ADD_FAILURE() << "a force of " << trial.force_n << " N above the reachable " << reach.max_force_n
                      << " N was accepted";
      } catch (const ConfigError& error) {
        EXPECT_NE(std::string(error.what()).find("force_n"), std::string::npos) << error.what();
        EXPECT_NE(std::string(error.what()).find("can hold"), std::string::npos) << error.what();
      }
      continue;
    }
    const ScenarioParameters scenario = loadScenarioText(yaml, "trial " + std::to_string(trial.index));
    ASSERT_EQ(scenario.missions.size(), 1u);
    const MissionSpec& mission = scenario.missions.front().mission;
    EXPECT_TRUE(missionWorldIssues(mission, scenario.world).empty()) << yaml;
    EXPECT_DOUBLE_EQ(mission.force_n, trial.force_n);
    EXPECT_DOUBLE_EQ(mission.cure_s, 30.0);
    ASSERT_EQ(scenario.world.bridge.size(), 1u);
    EXPECT_NEAR(scenario.world.bridge.front().material.stiffness, trial.stiffness_n_per_m,
                1e-6 * trial.stiffness_n_per_m);
    const StudyFace face = studyFace(trial);
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_NEAR(mission.target[axis], face.target_m[axis], 1e-6);
      EXPECT_NEAR(mission.normal[axis], face.outward_normal[axis], 1e-6);
    }
  }
  // Forces of 1-20 N over the whole envelope: some are out of reach, most are not.
  EXPECT_GT(refused, 0);
  EXPECT_LT(refused, static_cast<int>(trials.size()) / 2);
}

TEST(EnvelopeReport, GivenAChildsRunReportThenTheMissionsVerdictAndTheTruthAreReadBack) {
  const std::string json = R"({"sim_time_s": 420.5, "wall_time_s": 3.0, "real_time_factor": 140.2,
    "missions": [{"outcome": "completed", "reason": "", "bond": "formed", "placement_error_m": 0.0031,
      "orientation_dot": 0.99991, "max_impact_n": 12.5,
      "cure": {"force_error_pct": -0.4, "force_mean_n": 9.96, "contact_lost_count": 1}}]})";
  const EnvelopeTrialResult result = parseTrialReport(json);
  EXPECT_EQ(result.outcome, "completed");
  EXPECT_EQ(result.bond, "formed");
  EXPECT_TRUE(result.mounted());
  EXPECT_FALSE(result.falseSuccess());
  EXPECT_DOUBLE_EQ(result.placement_error_m, 0.0031);
  EXPECT_DOUBLE_EQ(result.force_error_pct, -0.4);
  EXPECT_EQ(result.contact_lost_count, 1);
  EXPECT_DOUBLE_EQ(result.real_time_factor, 140.2);
  EXPECT_EQ(parseTrialReport("not json").outcome, "crashed");
  EXPECT_EQ(parseTrialReport(R"({"missions": []})").outcome, "crashed");
}

EnvelopeTrialResult result(const char* outcome, const char* bond, double placement_m, double force_error_pct) {
  EnvelopeTrialResult r;
  r.outcome = outcome;
  r.bond = bond;
  r.placement_error_m = placement_m;
  r.orientation_dot = 0.9999;
  r.force_error_pct = force_error_pct;
  r.max_impact_n = 10.0 * placement_m * 1e3;
  return r;
}

TEST(EnvelopeSummary, GivenMixedTrialsThenOnlyMountedOnesAreScoredAndContradictionsAreCounted) {
  const std::vector<EnvelopeTrialResult> results = {
      result("completed", "formed", 0.002, 1.0), result("completed", "formed", 0.004, -3.0),
      result("completed", "formed", 0.010, 0.5), result("completed", "failed", 0.300, 0.0),  // false success
      result("failed", "formed", 0.001, 0.0),                                                 // missed
      result("failed", "none", 0.0, 0.0), result("refused", "", 0.0, 0.0)};
  const EnvelopeSummary summary = summarizeEnvelope(results);
  EXPECT_EQ(summary.trials, 7);
  EXPECT_EQ(summary.refused, 1);
  EXPECT_EQ(summary.accepted, 6);
  EXPECT_EQ(summary.mounted, 3);
  EXPECT_EQ(summary.false_successes, 1);
  EXPECT_EQ(summary.missed_successes, 1);
  EXPECT_DOUBLE_EQ(summary.success_rate, 0.5);  // of the accepted
  EXPECT_DOUBLE_EQ(summary.placement_median_m, 0.004);
  EXPECT_DOUBLE_EQ(summary.placement_max_m, 0.010);
  EXPECT_DOUBLE_EQ(summary.force_error_mean_abs_pct, 1.5);
  EXPECT_DOUBLE_EQ(summary.force_error_max_abs_pct, 3.0);
  EXPECT_DOUBLE_EQ(summary.max_impact_n, 3000.0);  // over every trial, the false success's included
}

TEST(EnvelopeHeatMap, GivenTrialsThenEachLandsInTheCellOfItsTwoValues) {
  std::vector<EnvelopeTrial> trials(4);
  trials[0].face_angle_deg = 5.0, trials[0].payload_kg = 0.02;
  trials[1].face_angle_deg = 85.0, trials[1].payload_kg = 0.24;
  trials[2].face_angle_deg = 90.0, trials[2].payload_kg = 0.25;  // the top edge belongs to the last cell
  trials[3].face_angle_deg = 10.0, trials[3].payload_kg = 0.03;
  const std::vector<EnvelopeTrialResult> results = {result("completed", "formed", 0.001, 0.0),
                                                     result("completed", "formed", 0.001, 0.0),
                                                     result("failed", "none", 0.0, 0.0),
                                                     result("failed", "none", 0.0, 0.0)};
  const auto cells = successHeatMap(
      trials, results, [](const EnvelopeTrial& t) { return t.face_angle_deg; }, {0.0, 90.0}, 2,
      [](const EnvelopeTrial& t) { return t.payload_kg; }, {0.0, 0.25}, 2);
  ASSERT_EQ(cells.size(), 4u);
  EXPECT_EQ(cells[0].trials, 2);  // low angle, low payload
  EXPECT_EQ(cells[0].mounted, 1);
  EXPECT_EQ(cells[1].trials, 0);
  EXPECT_EQ(cells[2].trials, 0);
  EXPECT_EQ(cells[3].trials, 2);
  EXPECT_EQ(cells[3].mounted, 1);
}

TEST(EnvelopeParameters, GivenBadRangesThenEachIsNamed) {
  EnvelopeStudyParameters parameters;
  parameters.face_angle_deg = {10.0, 100.0};
  parameters.force_n = {20.0, 1.0};
  parameters.trials = 0;
  const std::vector<std::string> issues = envelopeStudyIssues(parameters);
  std::string all;
  for (const std::string& issue : issues) all += issue + "\n";
  EXPECT_NE(all.find("face-angle-deg"), std::string::npos) << all;
  EXPECT_NE(all.find("force-n"), std::string::npos) << all;
  EXPECT_NE(all.find("trials"), std::string::npos) << all;
  EXPECT_TRUE(envelopeStudyIssues(EnvelopeStudyParameters{}).empty());
}

// A soft face (150 N/m) under 10 N takes the sensor 7 cm deep; the truth must
// still see the sensor on its resin. (Found by the study: its probe ray began
// inside the wall and the cure counted as out of contact, 7 of 200 trials.)
TEST(EnvelopeScenario, GivenASoftWallPressedDeepThenTheTruthSeesTheSensorInContactAndTheBondForms) {
  EnvelopeStudyParameters parameters;
  parameters.cure_s = 20.0;
  EnvelopeTrial trial;
  trial.seed = 17;
  trial.face_angle_deg = 0.0;
  trial.stiffness_n_per_m = 150.0;
  trial.damping_n_s_per_m = 500.0;
  trial.payload_kg = 0.05;
  trial.force_n = 10.0;
  const ScenarioParameters scenario = loadScenarioText(trialScenarioYaml(trial, parameters), "soft wall");
  const RunReport report = runScenario(scenario, RunOptions{});
  ASSERT_EQ(report.missions.size(), 1u);
  const MissionRunReport& mission = report.missions.front();
  EXPECT_EQ(mission.outcome, "completed") << mission.reason;
  EXPECT_EQ(mission.bond, "formed") << mission.bond_reason;
  // Into the wall (positive): 43 mm measured, with 10 mm of margin.
  EXPECT_NEAR(mission.placement_depth_m, 0.043, 0.010);
}

TEST(SweepCommand, GivenABadRangeFlagThenItIsNamedAndNothingRuns) {
  testing::ScratchDirectory scratch;
  const testing::CommandResult bad =
      testing::runBondline("sweep --trials 2 --force-n 5,abc --out " + scratch.path("study"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("--force-n"), std::string::npos) << bad.output;
  const testing::CommandResult outside =
      testing::runBondline("sweep --trials 2 --face-angle-deg 0,120 --out " + scratch.path("study"));
  EXPECT_EQ(outside.exit_code, 2);
  EXPECT_NE(outside.output.find("face-angle-deg"), std::string::npos) << outside.output;
  EXPECT_FALSE(std::filesystem::exists(scratch.path("study")));
}

// The small version of the study that CI runs: two whole missions in two
// child processes, and every file the study promises.
TEST(SweepCommand, GivenTwoTrialsWhenTheStudyRunsThenEveryTrialIsScoredAndTheVerdictsAgreeWithTheTruth) {
  testing::ScratchDirectory scratch;
  const std::string folder = scratch.path("study");
  const testing::CommandResult run =
      testing::runBondline("sweep --trials 2 --seed 5 --jobs 2 --cure-s 20 --quiet --out " + folder);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("envelope study: 2 trials"), std::string::npos) << run.output;
  std::ifstream summary_file(folder + "/summary.json");
  const nlohmann::json summary = nlohmann::json::parse(summary_file);
  EXPECT_EQ(summary.at("trials").get<int>(), 2);
  EXPECT_EQ(summary.at("false_successes").get<int>(), 0);
  std::ifstream table(folder + "/trials.csv");
  std::string line;
  int rows = -1;  // the header
  while (std::getline(table, line)) ++rows;
  EXPECT_EQ(rows, 2);
  for (const char* file : {"success_by_factor.csv", "heat_angle_payload.csv", "heat_angle_force.csv", "index.html",
                           "trials/trial_0000/scenario.yaml", "trials/trial_0001/report.json"}) {
    EXPECT_TRUE(std::filesystem::exists(folder + "/" + file)) << file;
  }
}

}  // namespace
}  // namespace bondline::runner
