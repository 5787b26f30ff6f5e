#include "bondline/agents/planning/dof_roles.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace bondline::planning {
namespace {

TEST(DofRolesTest, GivenTheMissionDofsThenRollAndPitchAreCarriedAndTheStepsAreSteps) {
  const std::vector<std::string> names{"x", "roll", "pitch", "yaw", "fx", "beta", "roll_rate"};
  const std::vector<DofRole> roles = dofRoles(names, {"fx", "beta"});
  const std::vector<DofRole> expected{DofRole::planned, DofRole::carried, DofRole::carried, DofRole::planned,
                                      DofRole::step,    DofRole::step,    DofRole::planned};
  EXPECT_EQ(roles, expected);
  EXPECT_EQ(dofsWithRole(roles, DofRole::step), (std::vector<int>{4, 5}));
  EXPECT_EQ(dofRoles({"roll"}, {"roll"}), std::vector<DofRole>{DofRole::step}) << "asked for explicitly, a step";
}

TEST(DofRolesTest, GivenRolesThenOnlyPlannedDofsKeepTheirLimits) {
  const ToppraLimits given{Eigen::Vector3d(0.5, 0.6, 0.7), Eigen::Vector3d(1.0, 2.0, 3.0)};
  const ToppraLimits limits = plannedLimits(given, {DofRole::planned, DofRole::carried, DofRole::step});
  EXPECT_EQ(limits.velocity[0], 0.5);
  EXPECT_EQ(limits.acceleration[0], 1.0);
  for (int j = 1; j < 3; ++j) {
    EXPECT_TRUE(std::isinf(limits.velocity[j]));
    EXPECT_TRUE(std::isinf(limits.acceleration[j]));
  }
}

}  // namespace
}  // namespace bondline::planning
