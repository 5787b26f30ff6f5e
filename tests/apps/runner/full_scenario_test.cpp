// The shipped scenarios as they ship: the full 300 s cures of both missions
// and the contact scenarios' 120 s holds, asserting the goals docs/BENCHMARKS.md
// states as met (issue 18). Each limit is at or inside its goal, near what the
// run measures, with the margin stated. Measured on main at cef0f79 with
// `bondline run NAME --quiet --no-plots --report r.json` (the same code path as
// runScenario here) and, over seeds 1-10, `python3 bench/studies/scenario_seeds.py
// --binary new=build/bondline --seeds 10 --scenarios
// bridge_mission,bridge_mission_incline,contact_wall,contact_incline68`.
//
// ctest label `full_scenario` (about 3 s of CPU per mission, 2.5 s per
// contact scenario on one core); `ctest -L full_scenario` runs only these.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "bondline/runner/scenario_run.hpp"
#include "bondline/scenario/scenario_parameters.hpp"

namespace bondline::runner {
namespace {

ScenarioParameters shipped(const std::string& name) {
  return loadScenarioFile(std::string(BONDLINE_SOURCE_DIR) + "/configs/scenarios/" + name + ".yaml");
}

const ContactReport& contactOf(const RunReport& report) {
  for (const VehicleReport& vehicle : report.vehicles) {
    if (vehicle.contact) return *vehicle.contact;
  }
  throw std::runtime_error("no contact task in the report");
}

struct MissionLimits {
  double placement_m;
  double orientation_dot;
  double force_error_pct;
  double max_impact_n;
};

void expectTheFullMission(const RunReport& report, const MissionLimits& limits) {
  ASSERT_EQ(report.outcome, "completed") << report.reason;
  ASSERT_EQ(report.missions.size(), 1u);
  const MissionRunReport& mission = report.missions[0];
  EXPECT_EQ(mission.outcome, "completed") << mission.reason;
  EXPECT_EQ(mission.bond, "formed") << mission.bond_reason;
  EXPECT_GE(mission.cure.cure_s, 300.0) << "the resin's whole cure";
  EXPECT_EQ(mission.cure.contact_lost_count, 0);
  EXPECT_LT(mission.placement_error_m, limits.placement_m);
  EXPECT_GE(mission.orientation_dot, limits.orientation_dot);
  EXPECT_LT(std::abs(mission.cure.force_error_pct), limits.force_error_pct);
  EXPECT_GT(mission.max_impact_n, 5.0) << "the press itself is 5 N";
  EXPECT_LT(mission.max_impact_n, limits.max_impact_n);
  EXPECT_LT(mission.max_impact_by_phase_n.detach, 10.0);
  for (const VehicleReport& vehicle : report.vehicles) {
    EXPECT_EQ(vehicle.collisions, 0) << vehicle.id;
    EXPECT_TRUE(vehicle.finished) << vehicle.id << " is still armed";
  }
}

// Pier wall, 300 s cure (364.3 s simulated). Measured: placement 3.73 mm,
// orientation 0.99998, cure force error +0.034 %, largest tool force 11.14 N
// (the touch), detach 5.53 N. Limits: placement 5 mm (goal 1 cm; 1.3 mm of
// margin, one deterministic seed: over seeds 1-6 it scatters 1.0-6.2 mm, so
// the missions claim no placement goal over seeds), orientation 0.9999 (goal
// 0.9995; 5x the measured deficit), force error 0.5 % (goal 2 %), impact 13 N
// (1.9 N above; seeds 1-6 9.2-13.3 N). Before the servos' rotor inertia sat
// on the joints' own rates (docs/BENCHMARKS.md, "The arm's rotor inertia"):
// 0.74 mm and 8.39 N on this seed, 2.6-7.9 mm and 7.4-12.2 N over seeds.
TEST(FullScenario, GivenThePierWallMissionWithItsWholeCureThenTheSensorIsBondedWithinTheGoals) {
  expectTheFullMission(runScenario(shipped("bridge_mission"), RunOptions{}), {5e-3, 0.9999, 0.5, 13.0});
}

// The 68 degree girder underside with the tilt meter, 300 s cure (363.1 s
// simulated). Measured: placement 1.65 mm, orientation 0.99996, cure force
// error -0.22 %, largest tool force 18.53 N (the touch), detach 7.71 N.
// Limits: placement 3 mm (seeds 1-6 scatter 1.4-43 mm: issue 14's creep
// along steep faces), orientation 0.9998 (5x the deficit), force error 0.5 %,
// impact 21 N (2.5 N above; seeds 1-6 16.3-21.0 N; 13.4-15.9 N before the
// rotor inertia's fix).
TEST(FullScenario, GivenTheGirderUndersideMissionWithItsWholeCureThenTheSensorIsBondedWithinTheGoals) {
  expectTheFullMission(runScenario(shipped("bridge_mission_incline"), RunOptions{}), {3e-3, 0.9998, 0.5, 21.0});
}

struct ContactLimits {
  double force_error_pct;  // goal < 2 %
  double force_std_n;
  double settling_s;       // goal < 3 s
  double overshoot_pct;    // goal < 50 %
  double orientation_dot;  // goal >= 0.9995
  double placement_m;      // goal <= 1 cm
};

void expectTheContactGoals(const RunReport& report, const ContactLimits& limits) {
  ASSERT_EQ(report.outcome, "completed") << report.reason;
  const ContactReport& contact = contactOf(report);
  ASSERT_TRUE(contact.contact_made) << contact.failure;
  EXPECT_GT(contact.hold_s, 119.0) << "the shipped 120 s hold";
  EXPECT_EQ(contact.contact_lost_count, 0);
  EXPECT_LT(std::abs(contact.force_mean_error_pct), limits.force_error_pct);
  EXPECT_LT(contact.force_std_n, limits.force_std_n);
  EXPECT_LT(contact.settling_time_s, limits.settling_s);
  EXPECT_LT(contact.overshoot_pct, limits.overshoot_pct);
  EXPECT_GE(contact.orientation_dot, limits.orientation_dot);
  EXPECT_LE(contact.contact_point_error_m, limits.placement_m);
  for (const VehicleReport& vehicle : report.vehicles) EXPECT_EQ(vehicle.collisions, 0) << vehicle.id;
}

// Pier wall (1e5 N/m), 120 s hold, seeds 1-10: error 0.009-0.16 %, std
// 0.0772-0.0795 N, settling 0.94-2.51 s, overshoot 3.2-6.0 %, orientation
// 0.999999, placement 0.33-1.55 mm. Limits: error 0.3 % (goal 2 %), std 0.085 N
// (7 % above the worst), settling the goal's 3 s (0.5 s above seed 1's 2.51 s),
// overshoot 10 % (1.7x the worst), orientation 0.9999, placement 3 mm (2x).
constexpr ContactLimits kWall{0.3, 0.085, 3.0, 10.0, 0.9999, 3e-3};
// The 68 degree girder (2e5 N/m), 120 s hold, seeds 1-10: error 0.007-0.11 %,
// std 0.067-0.070 N, settling 2.29-2.95 s, overshoot 27.1-30.3 %, orientation
// 0.99994-0.99997, placement 5.3-9.9 mm. Limits: error 0.3 %, std 0.085 N,
// settling the goal's 3 s (seed 10 is 0.05 s under it), overshoot 35 % (goal
// 50 %), orientation 0.9998, placement the goal's 1 cm (0.15 mm above the
// worst seed). Before the servos' rotor inertia sat on the joints' own rates
// (docs/BENCHMARKS.md, "The arm's rotor inertia"), seed 3 took 3.24 s.
constexpr ContactLimits kGirder{0.3, 0.085, 3.0, 35.0, 0.9998, 1e-2};

TEST(FullScenario, GivenThePierWallContactOverTenSeedsThenEveryRunMeetsTheGoals) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    ScenarioParameters scenario = shipped("contact_wall");
    scenario.seed = seed;
    expectTheContactGoals(runScenario(scenario, RunOptions{}), kWall);
  }
}

TEST(FullScenario, GivenTheGirderContactOverTenSeedsThenEveryRunMeetsTheGoals) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    ScenarioParameters scenario = shipped("contact_incline68");
    scenario.seed = seed;
    const RunReport report = runScenario(scenario, RunOptions{});
    expectTheContactGoals(report, kGirder);
  }
}

// The default seeds, as `bondline run contact_wall` / `contact_incline68` run
// them: the figures docs/BENCHMARKS.md's "Tests at the goals" table records.
// Wall: error 0.063 %, std 0.0779 N, settling 0.96 s, overshoot 3.76 %,
// orientation 0.999999, placement 0.47 mm. Girder: 0.073 %, 0.0722 N, 2.41 s,
// 28.9 %, 0.99994, 7.45 mm.
TEST(FullScenario, GivenTheShippedContactScenariosThenTheyMeetTheGoals) {
  expectTheContactGoals(runScenario(shipped("contact_wall"), RunOptions{}), kWall);
  expectTheContactGoals(runScenario(shipped("contact_incline68"), RunOptions{}), kGirder);
}

}  // namespace
}  // namespace bondline::runner
