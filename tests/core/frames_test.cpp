#include "bondline/core/frames.hpp"

#include <gtest/gtest.h>

#include <cmath>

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

// Known answer for a composed rotation, derived by hand (not with Eigen):
// roll a = 90 deg, pitch b = 30 deg, yaw c = 90 deg. REP-103's Z-Y-X
// intrinsic order is R = Rz(c) Ry(b) Rx(a): a body vector is rolled first,
// then pitched, then yawed. Column by column, with s30 = 1/2, c30 = sqrt(3)/2:
//   body x: Rx(90) x = x;   Ry(30) x = (c30, 0, -s30);  Rz(90) (u, v, w) = (-v, u, w) -> (0, c30, -s30)
//   body y: Rx(90) y = z;   Ry(30) z = (s30, 0, c30);   Rz(90)                      -> (0, s30, c30)
//   body z: Rx(90) z = -y;  Ry(30) (-y) = -y;           Rz(90) (-y)                 -> (1, 0, 0)
// The swapped order Rx(a) Ry(b) Rz(c) sends body x to Rx(90) Ry(30) y = z:
// (0, 0, 1), so an X-Y-Z convention applied consistently both ways (which the
// round trip above cannot see) fails the first column.
TEST(FramesTest, GivenRollPitchAndYawTogetherThenTheRotationIsZYXIntrinsicAsDerivedByHand) {
  const double half_root3 = std::sqrt(3.0) / 2.0;
  Matrix3 expected;
  expected.col(0) = Vector3(0.0, half_root3, -0.5);
  expected.col(1) = Vector3(0.0, 0.5, half_root3);
  expected.col(2) = Vector3(1.0, 0.0, 0.0);
  const Quaternion rotation = quaternionFromEuler(kPi / 2, kPi / 6, kPi / 2);
  EXPECT_TRUE(rotation.toRotationMatrix().isApprox(expected, 1e-12)) << rotation.toRotationMatrix();
  // And back: the same matrix reads as roll 90, pitch 30, yaw 90 deg.
  const EulerAngles angles = eulerFromQuaternion(Quaternion(expected));
  EXPECT_NEAR(angles.roll, kPi / 2, 1e-12);
  EXPECT_NEAR(angles.pitch, kPi / 6, 1e-12);
  EXPECT_NEAR(angles.yaw, kPi / 2, 1e-12);
}

// A second composed case, no right angles: roll 0, pitch b = 60 deg, yaw c =
// 45 deg. R = Rz(45) Ry(60): body x -> Rz(45) (c60, 0, -s60) = (c60 c45, c60 s45, -s60)
// = (sqrt2/4, sqrt2/4, -sqrt3/2); body y -> Rz(45) y = (-s45, c45, 0). With the
// swapped order Ry(60) Rz(45), body x -> Ry(60) (c45, s45, 0) = (c60 c45, s45, -s60 c45).
TEST(FramesTest, GivenPitchThenYawThenBodyAxesLandWhereTheHandDerivationPutsThem) {
  const Quaternion rotation = quaternionFromEuler(0.0, kPi / 3, kPi / 4);
  const double root2 = std::sqrt(2.0), root3 = std::sqrt(3.0);
  EXPECT_TRUE((rotation * Vector3::UnitX()).isApprox(Vector3(root2 / 4, root2 / 4, -root3 / 2), 1e-12));
  EXPECT_TRUE((rotation * Vector3::UnitY()).isApprox(Vector3(-root2 / 2, root2 / 2, 0.0), 1e-12));
  const EulerAngles angles = eulerFromQuaternion(rotation);
  EXPECT_NEAR(angles.roll, 0.0, 1e-12);
  EXPECT_NEAR(angles.pitch, kPi / 3, 1e-12);
  EXPECT_NEAR(angles.yaw, kPi / 4, 1e-12);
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
