// The contact scenarios in the ODE world, end to end (shortened holds).
#include <gtest/gtest.h>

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
