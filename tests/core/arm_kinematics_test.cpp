#include "bondline/core/arm_kinematics.hpp"

#include <gtest/gtest.h>

#include "bondline/core/random.hpp"
#include "bondline/core/units.hpp"

namespace bondline {
namespace {

class ArmKinematicsTest : public ::testing::Test {
 protected:
  ArmParameters arm_;
  ArmKinematics kinematics_{arm_};
  Vector3 randomJoints(RandomStream& random) const {
    Vector3 q;
    for (int i = 0; i < 3; ++i) q[i] = random.uniform(arm_.joint_lower_limits[i], arm_.joint_upper_limits[i]);
    return q;
  }
};

TEST_F(ArmKinematicsTest, GivenZeroJointsThenArmIsStretchedForward) {
  const Vector2 p = kinematics_.endEffectorPosition(Vector3::Zero());
  EXPECT_NEAR(p.x(), arm_.link1_length + arm_.link2_length + arm_.endEffectorReach(), 1e-12);
  EXPECT_NEAR(p.y(), 0.0, 1e-12);
  // In the body frame the arm sits on top, pointing forward; the tool axis is body x.
  const Pose tip = kinematics_.endEffectorInBody(Vector3::Zero());
  EXPECT_NEAR(tip.position.z(), arm_.mount_position.z(), 1e-12);
  EXPECT_NEAR(tip.position.x(), arm_.base_offset + arm_.link1_length + arm_.link2_length + arm_.endEffectorReach(), 1e-12);
  EXPECT_TRUE((tip.orientation * Vector3::UnitX()).isApprox(Vector3::UnitX(), 1e-12));
  // A positive approach angle tilts the tool up.
  EXPECT_GT((kinematics_.endEffectorInBody(Vector3(0, 0, 0.5)).orientation * Vector3::UnitX()).z(), 0.0);
}

TEST_F(ArmKinematicsTest, GivenRandomConfigurationsWhenInvertedThenForwardKinematicsRoundTrips) {
  RandomStream random(2026, "arm-ik");
  int exact = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Vector3 q = randomJoints(random);
    const Vector2 target = kinematics_.endEffectorPosition(q);
    const ArmInverseKinematics solution = kinematics_.inverse(target, ArmKinematics::approachAngle(q), q);
    ASSERT_TRUE(solution.exact) << "trial " << trial;
    exact += solution.exact;
    EXPECT_NEAR((kinematics_.endEffectorPosition(solution.joints) - target).norm(), 0.0, 1e-9);
    EXPECT_NEAR(wrapAngle(ArmKinematics::approachAngle(solution.joints) - ArmKinematics::approachAngle(q)), 0.0, 1e-9);
    // Preferring the original configuration returns it (same elbow branch).
    EXPECT_NEAR((solution.joints - q).norm(), 0.0, 1e-6) << "trial " << trial;
  }
  EXPECT_EQ(exact, 2000);
}

TEST_F(ArmKinematicsTest, ReducedJacobianMatchesFiniteDifferencesUnderTheApproachConstraint) {
  RandomStream random(5, "arm-jacobian");
  const double h = 1e-6;
  for (int trial = 0; trial < 200; ++trial) {
    const Vector3 q = randomJoints(random);
    const double delta = ArmKinematics::approachAngle(q);
    const auto position = [&](double q1, double q2) {
      return kinematics_.endEffectorPosition(Vector3(q1, q2, delta - q1 - q2));
    };
    Matrix2 numeric;
    numeric.col(0) = (position(q[0] + h, q[1]) - position(q[0] - h, q[1])) / (2 * h);
    numeric.col(1) = (position(q[0], q[1] + h) - position(q[0], q[1] - h)) / (2 * h);
    EXPECT_TRUE(kinematics_.reducedJacobian(q[0], q[1]).isApprox(numeric, 1e-6)) << trial;
  }
}

TEST_F(ArmKinematicsTest, GivenZeroApproachAngleThenOptimalPoseIsInteriorNeitherFoldedNorStretched) {
  const OptimalArmPose pose = kinematics_.optimalPose(0.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(pose.joints[i], arm_.joint_lower_limits[i] + 0.1) << i;
    EXPECT_LT(pose.joints[i], arm_.joint_upper_limits[i] - 0.1) << i;
  }
  EXPECT_GT(std::abs(pose.joints[1]), 0.3) << "stretched";      // elbow bent
  EXPECT_LT(std::abs(pose.joints[1]), kPi / 2 - 0.1) << "folded";
  EXPECT_NEAR(ArmKinematics::approachAngle(pose.joints), 0.0, 1e-12);
  EXPECT_GT(pose.measures.manifold, 0.0);
  // It is a maximum: small moves along the constraint do not improve it.
  for (const double d : {-0.01, 0.01}) {
    const Vector3 moved1(pose.joints[0] + d, pose.joints[1], pose.joints[2] - d);
    const Vector3 moved2(pose.joints[0], pose.joints[1] + d, pose.joints[2] - d);
    EXPECT_LE(kinematics_.measures(moved1).manifold, pose.measures.manifold + 1e-12);
    EXPECT_LE(kinematics_.measures(moved2).manifold, pose.measures.manifold + 1e-12);
  }
  // Cached: the same answer the second time.
  EXPECT_EQ(kinematics_.optimalPose(0.0).joints, pose.joints);
}

// The tie-break of optimalPose, on purpose. With the reference arm's symmetric
// limits the measure is even under q -> -q (det J, |p| and eq. 6 all are), so
// at delta = 0 the pose and its mirror image about L0's x axis are both optima
// of the same value. The rule (arm_kinematics.hpp): the larger q2 wins, i.e.
// the elbow bent towards L0 +y and the contact face above the base axis.
TEST_F(ArmKinematicsTest, GivenZeroApproachAngleThenTheMirrorImageTieGoesToThePositiveElbowAsStated) {
  const OptimalArmPose pose = kinematics_.optimalPose(0.0);
  const Vector3 mirror = -pose.joints;
  // A real tie: the mirror has the same value.
  EXPECT_NEAR(kinematics_.measures(mirror).manifold, pose.measures.manifold, 1e-12);
  EXPECT_NEAR(ArmKinematics::approachAngle(mirror), 0.0, 1e-12);
  // The rule's pick.
  EXPECT_GT(pose.joints[1], 0.3);
  EXPECT_GT(kinematics_.endEffectorPosition(pose.joints).y(), 0.0);
  EXPECT_LT(kinematics_.endEffectorPosition(mirror).y(), 0.0);
  // Away from zero there is no tie: delta and -delta give each other's mirror images.
  const OptimalArmPose up = kinematics_.optimalPose(0.3);
  const OptimalArmPose down = kinematics_.optimalPose(-0.3);
  EXPECT_TRUE(down.joints.isApprox(-up.joints, 1e-6)) << up.joints.transpose() << " / " << down.joints.transpose();
}

// q* keeps the grid's normalisation and terms for its own measures and search
// (no second normalisation pass): the measures it reports are exactly those a
// fresh measures() call gives, whether or not q3's rounding moved the angle.
TEST_F(ArmKinematicsTest, GivenAnyApproachAngleWhenOptimisedThenItsMeasuresAreExactlyAFreshEvaluations) {
  for (const double delta : {0.0, 0.3, -0.3, 0.1, 1.0, -0.7, 1.187}) {
    const ArmKinematics fresh(arm_);  // no cache
    const OptimalArmPose pose = fresh.optimalPose(delta);
    const ManipulabilityMeasures again = fresh.measures(pose.joints);
    EXPECT_EQ(pose.measures.manifold, again.manifold) << delta;
    EXPECT_EQ(pose.measures.dexterity, again.dexterity) << delta;
    EXPECT_EQ(pose.measures.reach, again.reach) << delta;
    EXPECT_EQ(pose.measures.limits, again.limits) << delta;
    EXPECT_GT(pose.measures.manifold, 0.0) << delta;
  }
}

TEST_F(ArmKinematicsTest, LimitMeasureMatchesEquationSixForSymmetricLimits) {
  const double q1 = 0.3, q2 = -0.7, limit = 1.57;
  const double paper = (q1 * q1 - limit * limit) * (q2 * q2 - limit * limit) / (limit * limit * limit * limit);
  EXPECT_NEAR(kinematics_.limitMeasure(q1, q2), paper, 1e-12);
  EXPECT_NEAR(kinematics_.limitMeasure(0.0, 0.0), 1.0, 1e-12);
  EXPECT_NEAR(kinematics_.limitMeasure(1.57, 0.0), 0.0, 1e-12);
}

TEST_F(ArmKinematicsTest, GivenTargetOutOfReachThenClosestSolutionStretchesTowardsIt) {
  // Straight ahead, 1 m beyond the arm's reach, approach angle 0.
  const Vector2 target(2.0, 0.0);
  const ArmInverseKinematics solution = kinematics_.inverse(target, 0.0, Vector3::Zero());
  EXPECT_FALSE(solution.exact);
  EXPECT_NEAR(ArmKinematics::approachAngle(solution.joints), 0.0, 1e-12) << "approach angle is kept";
  const double full_reach = arm_.link1_length + arm_.link2_length + arm_.endEffectorReach();
  EXPECT_NEAR(solution.position_error_m, 2.0 - full_reach, 1e-6);
  EXPECT_NEAR((kinematics_.endEffectorPosition(solution.joints) - target).norm(), solution.position_error_m, 1e-12);
}

TEST_F(ArmKinematicsTest, GivenUnreachableTargetsThenNoConfigurationWithinLimitsIsCloser) {
  RandomStream random(77, "arm-closest");
  for (int trial = 0; trial < 30; ++trial) {
    const Vector2 target(random.uniform(-0.6, 0.8), random.uniform(-0.8, 0.8));
    const double delta = random.uniform(-1.0, 1.0);
    const ArmInverseKinematics solution = kinematics_.inverse(target, delta, Vector3::Zero());
    ASSERT_LE(solution.joints.x(), arm_.joint_upper_limits.x() + 1e-9);
    if (solution.exact) continue;
    EXPECT_NEAR(solution.approach_error_rad, 0.0, 1e-9);
    // Brute force over (q1, q2) with q3 = delta - q1 - q2 inside the limits.
    double brute = 1e9;
    for (int i = 0; i <= 400; ++i) {
      for (int j = 0; j <= 400; ++j) {
        const double q1 = -1.57 + 3.14 * i / 400, q2 = -1.57 + 3.14 * j / 400;
        const Vector3 q(q1, q2, delta - q1 - q2);
        if (q.z() < -2.3 || q.z() > 2.3) continue;
        brute = std::min(brute, (kinematics_.endEffectorPosition(q) - target).norm());
      }
    }
    EXPECT_LE(solution.position_error_m, brute + 1e-9) << "trial " << trial;
  }
}

TEST_F(ArmKinematicsTest, FullChainComposesBodyPose) {
  const Pose body{Vector3(1, 2, 3), quaternionFromEuler(0.0, 0.0, kPi / 2)};
  const Vector3 q(-0.2, 0.9, -0.7);
  const Pose tip = kinematics_.endEffectorInWorld(body, q);
  const Vector2 planar = kinematics_.endEffectorPosition(q);
  // Yawed 90 degrees: body forward is world +y.
  EXPECT_NEAR(tip.position.y(), 2.0 + arm_.base_offset + planar.x(), 1e-12);
  EXPECT_NEAR(tip.position.z(), 3.0 + arm_.mount_position.z() + planar.y(), 1e-12);
  EXPECT_NEAR(tip.position.x(), 1.0, 1e-12);
}

}  // namespace
}  // namespace bondline
