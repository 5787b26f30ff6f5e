// The contact scenarios in the ODE world, end to end (shortened holds).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "bondline/runner/scenario_run.hpp"
#include "bondline/runner/scenario_sweep.hpp"
#include "support/scratch_directory.hpp"

namespace bondline::runner {
namespace {

ScenarioParameters shortened(const std::string& file, double hold_s) {
  ScenarioParameters scenario = loadScenarioFile(std::string(BONDLINE_SOURCE_DIR "/configs/scenarios/") + file);
  for (VehicleSetup& setup : scenario.vehicles) {
    if (setup.contact) setup.contact->hold_s = hold_s;
  }
  return scenario;
}

const ContactReport& contactOf(const RunReport& report) {
  for (const VehicleReport& vehicle : report.vehicles) {
    if (vehicle.contact) return *vehicle.contact;
  }
  throw std::runtime_error("no contact task in the report");
}

// The agent's 2-sigma interval of a settled hold holds the truth of what the
// simulated contact did (force over depth at the end of the hold).
bool intervalHoldsTheTruth(const ContactReport& contact) {
  return contact.stiffness_lower_bound_n_per_m <= contact.stiffness_effective_n_per_m &&
         contact.stiffness_effective_n_per_m <= contact.stiffness_upper_bound_n_per_m;  // infinite: a bound only
}

// The agent's own stiffness measurement: an estimate or a lower bound (all
// that 1 mm of odometry noise allows on stiff surfaces), with an interval; a
// hold that ends while the surface still creeps reads stiffer than the
// material. How often the interval holds the truth is a claim over many
// runs, tested over seeds below, not run by run.
void expectStiffnessMeasured(const ContactReport& contact) {
  ASSERT_TRUE(contact.stiffness_estimate_kind == "estimate" || contact.stiffness_estimate_kind == "lower_bound")
      << contact.stiffness_estimate_kind;
  ASSERT_TRUE(std::isfinite(contact.stiffness_estimate_n_per_m));
  ASSERT_TRUE(std::isfinite(contact.stiffness_effective_n_per_m));
  if (!contact.stiffness_settled) {
    EXPECT_GT(contact.stiffness_estimate_n_per_m, contact.stiffness_true_n_per_m) << "a creeping surface reads stiff";
    return;
  }
  EXPECT_LE(contact.stiffness_lower_bound_n_per_m, contact.stiffness_upper_bound_n_per_m);
  EXPECT_GT(contact.stiffness_lower_bound_n_per_m, 0.0);
}

// The contact goals docs/BENCHMARKS.md states as met (issue 3): settling < 3 s,
// mean force error < 2 %, overshoot < 50 %, no contact lost, orientation dot
// >= 0.9995, placement <= 1 cm. Each limit below is at or inside its goal,
// near what these runs measure (10 s holds; `runner_tests` on main at
// cef0f79), with the margin stated; the runs are deterministic per seed, and
// the margins cover the scatter over seeds 1-10 of the full scenarios
// (`bench/studies/scenario_seeds.py --seeds 10`, docs/BENCHMARKS.md, issue 18).
struct ContactLimits {
  double settling_s;
  double force_error_pct;
  double overshoot_pct;
  double orientation_dot;
  double placement_m;
};

// The pier-wall family: default seed, seeds 101/202/303, walls 1e2-1e5 N/m, beta 0 and 1.
// - settling: measured 0.94-1.04 s; over seeds 1-10 (120 s hold) 0.94-2.51 s:
//   the goal itself, 3 s, is the limit (0.5 s above the worst seed).
// - force error: measured 0.03-0.95 % (a 10 s hold keeps part of the approach's
//   transient; the 120 s hold gives 0.01-0.16 %): 1.5 %, 0.55 points above the worst.
// - overshoot: measured 1.8-3.9 %, seeds 1-10 3.2-6.0 %: 10 %, 1.7x the worst seed.
// - orientation: measured >= 0.99985 (the 1e2 N/m walls; >= 0.999996 on stiff
//   walls): 0.9997, twice the worst deficit from 1.
// - placement: measured 0.39-0.87 mm, seeds 1-10 0.33-1.55 mm: 3 mm, 2x the worst seed.
constexpr ContactLimits kPierWallLimits{3.0, 1.5, 10.0, 0.9997, 3e-3};
// The 68 degree girder underside, default seed, 10 s hold.
// - settling: measured 2.41 s; over seeds 1-10 2.29-3.24 s (seed 3 misses the
//   goal: docs/BENCHMARKS.md says so): the goal, 3 s, 0.59 s above this run.
// - force error: measured 0.27 %: 1 %. Overshoot: measured 28.9 %, seeds 27.4-30.1 %: 35 %.
// - orientation: measured 0.999994, seeds >= 0.99995: 0.9999, twice the worst seed's deficit.
// - placement: measured 1.38 mm (the 120 s hold creeps to 5.9-8.8 mm): 3 mm.
constexpr ContactLimits kGirderLimits{3.0, 1.0, 35.0, 0.9999, 3e-3};
static_assert(kPierWallLimits.settling_s <= 3.0 && kPierWallLimits.force_error_pct <= 2.0 &&
              kPierWallLimits.overshoot_pct <= 50.0 && kPierWallLimits.orientation_dot >= 0.9995 &&
              kPierWallLimits.placement_m <= 0.01);
static_assert(kGirderLimits.settling_s <= 3.0 && kGirderLimits.force_error_pct <= 2.0 &&
              kGirderLimits.overshoot_pct <= 50.0 && kGirderLimits.orientation_dot >= 0.9995 &&
              kGirderLimits.placement_m <= 0.01);

void expectSustainedContact(const RunReport& report, double stiffness, const ContactLimits& limits = kPierWallLimits) {
  ASSERT_EQ(report.outcome, "completed") << report.reason;
  const ContactReport& contact = contactOf(report);
  ASSERT_TRUE(contact.contact_made);
  EXPECT_LT(contact.settling_time_s, limits.settling_s) << "within 5 % of the reference after contact";
  EXPECT_LT(std::abs(contact.force_mean_error_pct), limits.force_error_pct);
  EXPECT_LT(contact.overshoot_pct, limits.overshoot_pct);
  EXPECT_EQ(contact.contact_lost_count, 0);
  EXPECT_GT(contact.hold_s, 9.9);
  EXPECT_GE(contact.orientation_dot, limits.orientation_dot);
  EXPECT_LE(contact.contact_point_error_m, limits.placement_m);
  EXPECT_DOUBLE_EQ(contact.stiffness_true_n_per_m, stiffness);
  for (const VehicleReport& vehicle : report.vehicles) EXPECT_EQ(vehicle.collisions, 0) << vehicle.id;
  expectStiffnessMeasured(contact);
}

TEST(ContactScenarioTest, GivenPierWallWhenPressingFiveNewtonsThenForceSettlesAndContactHolds) {
  expectSustainedContact(runScenario(shortened("contact_wall.yaml", 10.0), RunOptions{}), 1e5);
}

TEST(ContactScenarioTest, GivenGirderUndersideAt68DegreesWhenPressingThenForceSettlesAndContactHolds) {
  expectSustainedContact(runScenario(shortened("contact_incline68.yaml", 10.0), RunOptions{}), 2e5, kGirderLimits);
}

// The stiffness sweep scenario (hold shortened): one run per wall stiffness,
// 1e2..1e5 N/m, with the same controller, each meeting the contact goals; the
// sweep's summary has one line per run.
TEST(ContactScenarioTest, GivenTheStiffnessSweepThenTheSameControllerHoldsTheForceOnEveryWall) {
  const testing::ScratchDirectory folder;
  RunOptions options;
  options.output_directory = folder.string();
  const SweepReport sweep = runSweep(shortened("stiffness_sweep.yaml", 10.0), options);
  EXPECT_EQ(sweep.parameter, "stiffness");
  EXPECT_EQ(sweep.outcome, "completed");
  ASSERT_EQ(sweep.runs.size(), 4u);
  for (const SweepRun& run : sweep.runs) {
    SCOPED_TRACE(run.value);
    expectSustainedContact(run.report, run.value);
  }
  const auto json = nlohmann::json::parse(toJson(sweep));
  ASSERT_EQ(json["summary"].size(), 4u);
  EXPECT_EQ(json["sweep"], "stiffness");
  EXPECT_DOUBLE_EQ(json["summary"][0]["stiffness"].get<double>(), 1e2);
  EXPECT_DOUBLE_EQ(json["summary"][3]["stiffness_true_n_per_m"].get<double>(), 1e5);
  EXPECT_EQ(json["summary"][3]["stiffness_estimate_kind"], "lower_bound");
  // The measurement against the truth, as data (and as a plot where gnuplot is installed).
  std::ifstream table(folder / "sweep_stiffness.csv");
  std::string line;
  std::getline(table, line);
  EXPECT_EQ(line, "true_n_per_m,effective_n_per_m,estimate_n_per_m,lower_n_per_m,upper_n_per_m,resolved");
  int rows = 0;
  while (std::getline(table, line)) ++rows;
  EXPECT_EQ(rows, 4);
  EXPECT_TRUE(std::filesystem::exists(folder / "sweep_stiffness.gp"));
  EXPECT_TRUE(std::filesystem::exists(folder / "stiffness_1000" / "run.json"));
  EXPECT_TRUE(std::filesystem::exists(folder / "stiffness_1000" / "index.html"));
  EXPECT_EQ(sweep.runs[1].folder, "stiffness_1000");
}

class NoiseSeedTest : public ::testing::TestWithParam<int> {};

// Sensor noise and gusts differ with the seed; the contact must not depend on luck.
TEST_P(NoiseSeedTest, GivenAnyNoiseRealisationThenTheWallContactHolds) {
  ScenarioParameters scenario = shortened("contact_wall.yaml", 10.0);
  scenario.seed = static_cast<std::uint64_t>(GetParam());
  expectSustainedContact(runScenario(scenario, RunOptions{}), 1e5);
}

INSTANTIATE_TEST_SUITE_P(Seeds, NoiseSeedTest, ::testing::Values(101, 202, 303));

// Eqs. (3)-(4): beta = 0 gives the impedance correction to the arm, beta = 1 to
// the UAV. With beta = 1 the arm's joints 1-2 stay at q* (joint 3 only squares
// the tool to the vehicle's tilt) while with beta = 0 they carry the
// correction. The force is the thrust feed-forward's either way, so both hold it.
TEST(ContactScenarioTest, GivenBetaZeroOrOneWhenPressingThenTheArmOrTheUavTakesTheCorrection) {
  const auto run = [](double beta) {
    ScenarioParameters scenario = shortened("contact_wall.yaml", 10.0);
    for (BridgeElement& element : scenario.world.bridge) element.material.stiffness = 1e2;
    scenario.vehicles[0].skills.contact.beta = beta;
    return runScenario(scenario, RunOptions{});
  };
  const RunReport arm_report = run(0.0);
  const RunReport uav_report = run(1.0);
  expectSustainedContact(arm_report, 1e2);
  expectSustainedContact(uav_report, 1e2);
  const ContactReport& arm = contactOf(arm_report);
  const ContactReport& uav = contactOf(uav_report);
  // Measured from the pose the arm approached with (q* at the standoff):
  // 0.0004 rad with beta = 1 and 0.13 rad with beta = 0, which corrects the
  // tip with the arm from the approach on (the thrust carries the force).
  EXPECT_LT(uav.arm_joint_travel_rad, 0.005) << "beta = 1 leaves the arm at q*";
  EXPECT_GT(arm.arm_joint_travel_rad, 0.015) << "beta = 0 moves the arm";
  EXPECT_GT(arm.arm_joint_travel_rad, 10.0 * uav.arm_joint_travel_rad);
}

// 5 N into 1e3 N/m is 5 mm, far above the odometry's resolution: the estimate
// is resolved and close. Into the 1e5 N/m pier wall and the 2e5 N/m girder it
// is 50 and 25 um: only a lower bound, but one that tells concrete from a soft
// surface. The 1e2 N/m wall (damping 1e3 N s/m) still creeps when a 10 s hold
// ends, and the report says so.
TEST(ContactScenarioTest, GivenSurfacesOfEveryStiffnessThenTheAgentMeasuresWhatItCan) {
  ScenarioParameters firm = shortened("contact_wall.yaml", 10.0);
  for (BridgeElement& element : firm.world.bridge) element.material.stiffness = 1e3;
  const ContactReport firm_contact = contactOf(runScenario(firm, RunOptions{}));
  EXPECT_EQ(firm_contact.stiffness_estimate_kind, "estimate");
  EXPECT_TRUE(firm_contact.stiffness_settled);
  EXPECT_NEAR(firm_contact.stiffness_estimate_n_per_m / 1e3, 1.0, 0.15);
  EXPECT_NEAR(firm_contact.pressed_depth_m, 4.9e-3, 0.5e-3) << "(5 N - onset) / k";
  EXPECT_NEAR(firm_contact.stiffness_effective_n_per_m / 1e3, 1.0, 0.02) << "the simulated contact is the material's";

  for (const char* file : {"contact_wall.yaml", "contact_incline68.yaml"}) {
    const ContactReport stiff = contactOf(runScenario(shortened(file, 10.0), RunOptions{}));
    EXPECT_EQ(stiff.stiffness_estimate_kind, "lower_bound") << file;
    EXPECT_TRUE(std::isinf(stiff.stiffness_upper_bound_n_per_m)) << file;
    EXPECT_GT(stiff.stiffness_lower_bound_n_per_m, 5e3) << file;
    EXPECT_LT(stiff.stiffness_lower_bound_n_per_m, stiff.stiffness_true_n_per_m) << file;
    EXPECT_LT(std::abs(stiff.pressed_depth_m), 3.0 * stiff.pressed_depth_std_m) << file;
    // The face on an edge (tilted by milliradians) still presses the material's k.
    EXPECT_NEAR(stiff.stiffness_effective_n_per_m / stiff.stiffness_true_n_per_m, 1.0, 0.05) << file;
  }

  ScenarioParameters soft = shortened("contact_wall.yaml", 10.0);
  for (BridgeElement& element : soft.world.bridge) element.material.stiffness = 1e2;
  const ContactReport soft_contact = contactOf(runScenario(soft, RunOptions{}));
  EXPECT_FALSE(soft_contact.stiffness_settled);
  EXPECT_EQ(soft_contact.stiffness_estimate_kind, "estimate");
  EXPECT_GT(soft_contact.stiffness_estimate_n_per_m, 1e2);
  EXPECT_LT(soft_contact.stiffness_estimate_n_per_m, 5e2) << "the secant of a creep still well under way";
  EXPECT_NEAR(soft_contact.stiffness_estimate_n_per_m / soft_contact.stiffness_effective_n_per_m, 1.0, 0.1)
      << "what the agent measured is what the contact did";
}

TEST(ContactScenarioTest, GivenHoldThenKappaIsReportedFromTheHoldNotFromTheRetract) {
  const RunReport report = runScenario(shortened("contact_wall.yaml", 10.0), RunOptions{});
  ASSERT_EQ(report.outcome, "completed") << report.reason;
  const ContactReport& contact = contactOf(report);
  ASSERT_TRUE(std::isfinite(contact.kappa_m_per_n));
  // kappa ~ 1/k_e adapts from 0 (control.contact.initial_kappa) during the
  // hold: 2.49e-5 m/N measured here, 2.8-3.3e-5 on seeds 101-303, 6.3-6.8e-5
  // on the 1e2 N/m wall. The retract ramps the reference (which sigma divides
  // by) to zero and walks x_e off the surface, which says nothing about the
  // surface. Held within -40 %/+80 % of the measured 2.49e-5 (the seeds' 3.3e-5
  // is +31 %).
  EXPECT_GT(contact.kappa_m_per_n, 1.5e-5) << "kappa adapted during the hold";
  EXPECT_LT(contact.kappa_m_per_n, 4.5e-5) << "the hold's kappa, not the retract's";
}

// A 2-sigma interval is a claim about frequency: over twenty seeds of the
// pier-wall press at 1e3 N/m (resolved: 5 mm of travel) and 1e4 N/m (0.5 mm,
// at the edge of what odometry resolves), it holds the true stiffness in at
// least 18 of 20 runs each (measured: 18 and 19; a calibrated interval gives
// 19 on average). Both walls have settled 10 s into the hold (damping over
// stiffness is 1 s and 0.1 s), whatever the estimator's noisy creep check says.
TEST(ContactScenarioTest, GivenTwentySeedsThenTheTwoSigmaStiffnessIntervalHoldsTheTruthInEighteenOrMore) {
  for (const double stiffness : {1e3, 1e4}) {
    int held = 0;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      ScenarioParameters scenario = shortened("contact_wall.yaml", 10.0);
      scenario.seed = seed;
      for (BridgeElement& element : scenario.world.bridge) element.material.stiffness = stiffness;
      const RunReport report = runScenario(scenario, RunOptions{});
      ASSERT_EQ(report.outcome, "completed") << "seed " << seed << ": " << report.reason;
      const ContactReport& contact = contactOf(report);
      held += intervalHoldsTheTruth(contact) ? 1 : 0;
    }
    EXPECT_GE(held, 18) << stiffness << " N/m";
  }
}

TEST(ContactScenarioTest, GivenHalfNewtonAsInThePaperThenForceIsHeld) {
  ScenarioParameters scenario = shortened("contact_wall.yaml", 10.0);
  scenario.vehicles[0].contact->force_n = 0.5;
  scenario.vehicles[0].skills.contact.contact_threshold_n = 0.2;
  const RunReport report = runScenario(scenario, RunOptions{});
  ASSERT_EQ(report.outcome, "completed") << report.reason;
  const ContactReport& contact = contactOf(report);
  EXPECT_EQ(contact.contact_lost_count, 0);
  // Measured 1.23 %: 2.5 %, about twice that. (No settling or overshoot goal
  // at 0.5 N: the 5 % band, 25 mN, is a third of the force noise's 0.077 N
  // std, and the 0.5 N touch overshoots by 64 %.)
  EXPECT_LT(std::abs(contact.force_mean_error_pct), 2.5);
  EXPECT_LE(contact.contact_point_error_m, 5e-3) << "2.4 mm measured";
}

}  // namespace
}  // namespace bondline::runner
