#include "bondline/agents/control/beta_split.hpp"

#include <gtest/gtest.h>

#include "bondline/core/random.hpp"

namespace bondline::control {
namespace {

class BetaSplitTest : public ::testing::Test {
 protected:
  ArmParameters arm_;
  BetaSplit split_{arm_, 0.1};
  ArmKinematics kinematics_{arm_};
  Vector3 planned_joints_ = kinematics_.optimalPose(0.0).joints;
  Vector3 planned_uav_{1.0, 2.0, 3.0};

  Vector3 endEffector(const Vector3& uav, double yaw, const Vector3& joints) const {
    return kinematics_.endEffectorInWorld(Pose{uav, quaternionFromEuler(0, 0, yaw)}, joints).position;
  }
};

TEST_F(BetaSplitTest, GivenBetaOneThenOnlyTheUavMoves) {
  const Vector3 displacement(0.03, -0.02, 0.01);
  const auto result = split_.update(planned_uav_, 0.4, planned_joints_, displacement, 1.0);
  ASSERT_TRUE(result.ok());
  EXPECT_TRUE(result.value().uav_position.isApprox(planned_uav_ + displacement, 1e-12));
  EXPECT_NEAR((result.value().joints - planned_joints_).norm(), 0.0, 1e-9);
}

TEST_F(BetaSplitTest, GivenBetaZeroThenTheArmTakesThePlanarPartAndTheUavOnlySideways) {
  const double yaw = 0.0;
  const Vector3 displacement(0.01, 0.02, -0.005);  // forward, left, down: within the small arm's reach
  const auto result = split_.update(planned_uav_, yaw, planned_joints_, displacement, 0.0);
  ASSERT_TRUE(result.ok());
  EXPECT_FALSE(result.value().arm_limited);
  EXPECT_TRUE(result.value().uav_position.isApprox(planned_uav_ + Vector3(0.0, 0.02, 0.0), 1e-9));
  EXPECT_NEAR(ArmKinematics::approachAngle(result.value().joints), 0.0, 1e-9);
}

TEST_F(BetaSplitTest, GivenAnyBetaThenTheEndEffectorMovesByTheWholeDisplacement) {
  RandomStream random(9, "beta-split");
  for (int trial = 0; trial < 300; ++trial) {
    const double yaw = random.uniform(-3.0, 3.0);
    const double beta = random.uniform(0.0, 1.0);
    const Vector3 displacement = random.gaussianVector(0.05);
    const auto result = split_.update(planned_uav_, yaw, planned_joints_, displacement, beta);
    ASSERT_TRUE(result.ok());
    const Vector3 before = endEffector(planned_uav_, yaw, planned_joints_);
    const Vector3 after = endEffector(result.value().uav_position, yaw, result.value().joints);
    EXPECT_NEAR((after - before - displacement).norm(), 0.0, 1e-9) << "trial " << trial;
  }
}

TEST_F(BetaSplitTest, GivenDisplacementBeyondTheArmThenTheUavTakesTheRestAndJointsKeepTheirMargin) {
  const Vector3 displacement(0.5, 0.0, 0.0);  // far more than the arm can extend
  const auto result = split_.update(planned_uav_, 0.0, planned_joints_, displacement, 0.0);
  ASSERT_TRUE(result.ok());
  EXPECT_TRUE(result.value().arm_limited);
  for (int i = 0; i < 3; ++i) {
    EXPECT_GE(result.value().joints[i], arm_.joint_lower_limits[i] + 0.1 - 1e-9);
    EXPECT_LE(result.value().joints[i], arm_.joint_upper_limits[i] - 0.1 + 1e-9);
  }
  EXPECT_GT(result.value().uav_position.x() - planned_uav_.x(), 0.3);
  const Vector3 after = endEffector(result.value().uav_position, 0.0, result.value().joints);
  EXPECT_NEAR((after - endEffector(planned_uav_, 0.0, planned_joints_) - displacement).norm(), 0.0, 1e-9);
}

TEST_F(BetaSplitTest, GivenTiltedVehicleThenTipStaysOnPlanAndToolKeepsItsApproachAngle) {
  const Vector3 planned_tip = endEffector(planned_uav_, 0.3, planned_joints_);
  for (const double pitch : {-0.3, -0.1, 0.1, 0.25, 0.35}) {
    const Quaternion attitude = quaternionFromEuler(0.0, pitch, 0.3);
    const auto result = split_.update(planned_uav_, attitude, planned_joints_, 0.0, Vector3::Zero(), 0.5);
    ASSERT_TRUE(result.ok());
    const Pose tip = kinematics_.endEffectorInWorld(Pose{result.value().uav_position, attitude}, result.value().joints);
    EXPECT_NEAR((tip.position - planned_tip).norm(), 0.0, 1e-9) << "pitch " << pitch;
    const Vector3 tool_axis = tip.orientation * Vector3::UnitX();
    EXPECT_NEAR(tool_axis.z(), 0.0, 1e-9) << "the tool stays level at approach angle 0, pitch " << pitch;
    // Nose down lowers the arm: the UAV climbs to keep the tip.
    if (pitch > 0.0) {
      EXPECT_GT(result.value().uav_position.z(), planned_uav_.z());
    }
  }
}

TEST_F(BetaSplitTest, NonFiniteInputIsRejected) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(split_.update(planned_uav_, 0.0, planned_joints_, Vector3(nan, 0, 0), 0.5).code(),
            ControlCode::non_finite_input);
  EXPECT_EQ(split_.update(planned_uav_, nan, planned_joints_, Vector3::Zero(), 0.5).code(),
            ControlCode::non_finite_input);
}

}  // namespace
}  // namespace bondline::control
