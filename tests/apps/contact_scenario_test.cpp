// The contact scenarios in the ODE world, end to end (shortened holds).
#include <gtest/gtest.h>

#include <cmath>

#include "bondline/runner/scenario_run.hpp"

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

void expectSustainedContact(const RunReport& report, double stiffness) {
  ASSERT_EQ(report.outcome, "completed") << report.reason;
  const ContactReport& contact = contactOf(report);
  ASSERT_TRUE(contact.contact_made);
  EXPECT_LT(contact.settling_time_s, 5.0) << "within 5 % of the reference within 5 s of contact";
  EXPECT_LT(contact.force_mean_error_pct, 5.0);
  EXPECT_EQ(contact.contact_lost_count, 0);
  EXPECT_GT(contact.hold_s, 9.9);
  EXPECT_GT(contact.orientation_dot, 0.999);
  EXPECT_LT(contact.contact_point_error_m, 0.02);
  EXPECT_DOUBLE_EQ(contact.stiffness_true_n_per_m, stiffness);
  for (const VehicleReport& vehicle : report.vehicles) EXPECT_EQ(vehicle.collisions, 0) << vehicle.id;
}

TEST(ContactScenarioTest, GivenPierWallWhenPressingFiveNewtonsThenForceSettlesAndContactHolds) {
  expectSustainedContact(runScenario(shortened("contact_wall.yaml", 10.0), RunOptions{}), 1e5);
}

TEST(ContactScenarioTest, GivenGirderUndersideAt68DegreesWhenPressingThenForceSettlesAndContactHolds) {
  expectSustainedContact(runScenario(shortened("contact_incline68.yaml", 10.0), RunOptions{}), 2e5);
}

class WallStiffnessTest : public ::testing::TestWithParam<double> {};

TEST_P(WallStiffnessTest, GivenWallOfUnknownStiffnessThenTheSameControllerHoldsTheForce) {
  ScenarioParameters scenario = shortened("contact_wall.yaml", 10.0);
  for (BridgeElement& element : scenario.world.bridge) element.material.stiffness = GetParam();
  expectSustainedContact(runScenario(scenario, RunOptions{}), GetParam());
}

INSTANTIATE_TEST_SUITE_P(Stiffnesses, WallStiffnessTest, ::testing::Values(1e2, 1e3, 1e4, 1e5));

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
    scenario.vehicles[0].contact->beta = beta;
    return runScenario(scenario, RunOptions{});
  };
  const RunReport arm_report = run(0.0);
  const RunReport uav_report = run(1.0);
  expectSustainedContact(arm_report, 1e2);
  expectSustainedContact(uav_report, 1e2);
  const ContactReport& arm = contactOf(arm_report);
  const ContactReport& uav = contactOf(uav_report);
  // Measured: 0.0007 rad with beta = 1 and 0.025 rad with beta = 0 (a few mm of
  // tip: the correction x_c - x_e is small, the thrust carries the force).
  EXPECT_LT(uav.arm_joint_travel_rad, 0.005) << "beta = 1 leaves the arm at q*";
  EXPECT_GT(arm.arm_joint_travel_rad, 0.015) << "beta = 0 moves the arm";
  EXPECT_GT(arm.arm_joint_travel_rad, 10.0 * uav.arm_joint_travel_rad);
  // On this soft wall the tool travels f / k_e = 5 cm, far more than the errors
  // of the estimate (touch point ~1 mm, the vehicle's force-balance residual
  // ~1.6e-3 m/N, measured on rigid walls), so 1/compliance is within a factor
  // of two of k_e. On stiff walls it is not (see ARCHITECTURE.md).
  for (const ContactReport* contact : {&arm, &uav}) {
    ASSERT_TRUE(std::isfinite(contact->stiffness_estimate_n_per_m));
    EXPECT_GT(contact->stiffness_estimate_n_per_m, 0.5e2);
    EXPECT_LT(contact->stiffness_estimate_n_per_m, 2e2);
  }
}

TEST(ContactScenarioTest, GivenHoldThenKappaIsReportedFromTheHoldNotFromTheRetract) {
  const RunReport report = runScenario(shortened("contact_wall.yaml", 10.0), RunOptions{});
  ASSERT_EQ(report.outcome, "completed") << report.reason;
  const ContactReport& contact = contactOf(report);
  ASSERT_TRUE(std::isfinite(contact.kappa_m_per_n));
  EXPECT_NE(contact.kappa_m_per_n, 0.0) << "kappa adapted during the hold";
  ASSERT_TRUE(std::isfinite(contact.compliance_m_per_n));
  if (contact.compliance_m_per_n > 0.0) {
    EXPECT_DOUBLE_EQ(contact.stiffness_estimate_n_per_m, 1.0 / contact.compliance_m_per_n);
  } else {
    EXPECT_TRUE(std::isinf(contact.stiffness_estimate_n_per_m));
  }
}

TEST(ContactScenarioTest, GivenHalfNewtonAsInThePaperThenForceIsHeld) {
  ScenarioParameters scenario = shortened("contact_wall.yaml", 10.0);
  scenario.vehicles[0].contact->force_n = 0.5;
  scenario.vehicles[0].contact->contact_threshold_n = 0.2;
  const RunReport report = runScenario(scenario, RunOptions{});
  ASSERT_EQ(report.outcome, "completed") << report.reason;
  const ContactReport& contact = contactOf(report);
  EXPECT_EQ(contact.contact_lost_count, 0);
  EXPECT_LT(contact.force_mean_error_pct, 5.0);
}

}  // namespace
}  // namespace bondline::runner
