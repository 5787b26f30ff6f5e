#include "bondline/sim/contact_model.hpp"

#include <gtest/gtest.h>

#include "bondline/sim/world.hpp"

namespace bondline::sim {
namespace {

TEST(ContactModelTest, ErpCfmMatchTheSpringDamperMapping) {
  const ErpCfm soft = contactErpCfm(1e4, 100.0, 0.001);
  EXPECT_NEAR(soft.erp, 10.0 / 110.0, 1e-12);
  EXPECT_NEAR(soft.cfm, 1.0 / 110.0, 1e-12);
}

WorldParameters wallWorld(double stiffness) {
  WorldParameters world;
  world.bridge = {BridgeElement{"wall", Vector3(1.0, 0.0, 2.0), Vector3(1.0, 4.0, 4.0), Quaternion::Identity(),
                                SurfaceMaterial{stiffness, 0.2 * stiffness * 0.01 + 20.0, 0.0, Vector3::Ones()}}};
  return world;
}

class StaticPushTest : public ::testing::TestWithParam<double> {};

TEST_P(StaticPushTest, GivenSteadyPushOnWallOfKnownStiffnessThenPenetrationIsForceOverStiffness) {
  const double stiffness = GetParam();
  World world(wallWorld(stiffness), 1);
  // Wall face at x = 0.5; the probe's front face starts just touching it.
  const double half = 0.05;
  ProbeBody& probe = world.addProbe(Vector3(0.5 - half, 0.0, 2.0), Vector3(2 * half, 0.1, 0.1), 1.0, false);
  const double push = 5.0;  // N
  for (int step = 0; step < 5000; ++step) {
    probe.applyForce(Vector3(push, 0.0, 0.0));
    world.step();
  }
  const double penetration = probe.position().x() + half - 0.5;
  EXPECT_NEAR(penetration, push / stiffness, 0.01 * push / stiffness) << "stiffness " << stiffness;
  EXPECT_NEAR(probe.velocity().norm(), 0.0, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Stiffnesses, StaticPushTest, ::testing::Values(1e2, 1e3, 1e4, 1e5));

TEST(ContactModelTest, GivenBoxRestingOnGroundThenItSinksByWeightOverStiffness) {
  WorldParameters parameters;
  parameters.bridge.clear();
  parameters.ground.stiffness = 5e4;
  parameters.ground.damping = 500.0;
  World world(parameters, 1);
  ProbeBody& probe = world.addProbe(Vector3(0.0, 0.0, 0.05), Vector3(0.1, 0.1, 0.1), 2.0, true);
  for (int step = 0; step < 5000; ++step) world.step();
  const double sink = 0.05 - probe.position().z();
  EXPECT_NEAR(sink, 2.0 * parameters.gravity / 5e4, 0.01 * 2.0 * parameters.gravity / 5e4);
}

}  // namespace
}  // namespace bondline::sim
