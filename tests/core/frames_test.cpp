#include "bondline/core/frames.hpp"

#include <gtest/gtest.h>

#include "bondline/core/random.hpp"
#include "bondline/core/units.hpp"

namespace bondline {
namespace {

TEST(FramesTest, GivenRandomEulerAnglesWhenConvertedToQuaternionAndBackThenAnglesMatch) {
  RandomStream random(11, "frames");
  for (int trial = 0; trial < 500; ++trial) {
    const double roll = random.uniform(-3.0, 3.0);
    const double pitch = random.uniform(-1.5, 1.5);
    const double yaw = random.uniform(-3.0, 3.0);
    const EulerAngles angles = eulerFromQuaternion(quaternionFromEuler(roll, pitch, yaw));
    EXPECT_NEAR(angles.roll, roll, 1e-9);
    EXPECT_NEAR(angles.pitch, pitch, 1e-9);
    EXPECT_NEAR(angles.yaw, yaw, 1e-9);
  }
}

TEST(FramesTest, GivenPositiveYawWhenRotatingBodyForwardThenItPointsNorthOfEast) {
  // REP-103: world ENU, body FLU, yaw counter-clockwise from east.
  const Vector3 forward = quaternionFromEuler(0, 0, kPi / 2) * Vector3::UnitX();
  EXPECT_NEAR(forward.y(), 1.0, 1e-12);
  EXPECT_NEAR(forward.x(), 0.0, 1e-12);
  // Positive pitch noses down: body x gets a negative z component.
  EXPECT_LT((quaternionFromEuler(0, 0.3, 0) * Vector3::UnitX()).z(), 0.0);
}

TEST(FramesTest, GivenPoseWhenComposedWithItsInverseThenIdentity) {
  const Pose pose{Vector3(1, -2, 3), quaternionFromEuler(0.1, -0.2, 0.7)};
  const Pose identity = pose.compose(pose.inverse());
  EXPECT_NEAR(identity.position.norm(), 0.0, 1e-12);
  EXPECT_NEAR(identity.orientation.angularDistance(Quaternion::Identity()), 0.0, 1e-12);
  const Vector3 point(0.5, 0.1, -0.3);
  EXPECT_TRUE(pose.inverse().transformPoint(pose.transformPoint(point)).isApprox(point, 1e-12));
}

TEST(FramesTest, TiltAndWrap) {
  EXPECT_NEAR(tiltAngle(quaternionFromEuler(0.2, 0, 1.0)), 0.2, 1e-12);
  EXPECT_NEAR(tiltAngle(Quaternion::Identity()), 0.0, 1e-12);
  EXPECT_NEAR(wrapAngle(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(wrapAngle(-3 * kPi / 2), kPi / 2, 1e-12);
  EXPECT_NEAR(wrapAngle(kPi), kPi, 1e-12);
  EXPECT_NEAR(degreesToRadians(180.0), kPi, 1e-15);
}

}  // namespace
}  // namespace bondline
