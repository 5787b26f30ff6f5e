#include "bondline/agents/perception/world_transform.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "bondline/core/random.hpp"
#include "bondline/core/units.hpp"

namespace bondline::perception {
namespace {

// A forward-looking camera: optical z along body x, optical x along body -y,
// optical y along body -z; 0.2 m ahead of and 0.05 m above the body origin.
Pose forwardCamera() {
  Matrix3 optical_in_body;
  optical_in_body.col(0) = -Vector3::UnitY();
  optical_in_body.col(1) = -Vector3::UnitZ();
  optical_in_body.col(2) = Vector3::UnitX();
  return Pose{Vector3(0.2, 0.0, 0.05), Quaternion(optical_in_body)};
}

TEST(WorldTransformTest, GivenMountAndOdometryThenACameraPointLandsWhereTheChainPutsIt) {
  const WorldTransform transform(forwardCamera());
  const Pose body{Vector3(4.5, 1.0, 3.0), quaternionFromEuler(0.0, 0.0, degreesToRadians(90.0))};  // facing +y
  // 1.5 m straight ahead of the camera, facing it.
  const auto result = transform.toWorld(Vector3(0.0, 0.0, 1.5), Vector3(0.0, 0.0, -1.0), body);
  ASSERT_TRUE(result.ok());
  EXPECT_TRUE(result.value().position.isApprox(Vector3(4.5, 1.0 + 0.2 + 1.5, 3.05), 1e-12));
  EXPECT_TRUE(result.value().normal.isApprox(Vector3(0.0, -1.0, 0.0), 1e-12));
  EXPECT_FALSE(result.value().flipped);
  // A point 0.1 m right of and 0.1 m below the optical centre.
  const auto offset = transform.toWorld(Vector3(0.1, 0.1, 1.5), Vector3(0.0, 0.0, -1.0), body);
  EXPECT_TRUE(offset.value().position.isApprox(Vector3(4.5 + 0.1, 2.7, 2.95), 1e-12));
}

TEST(WorldTransformTest, GivenANormalFacingAwayFromTheVehicleThenEquation22FlipsIt) {
  const WorldTransform transform(forwardCamera());
  const Pose body{Vector3(5.0, 0.0, 3.0), Quaternion::Identity()};  // facing the pier wall at x = 6
  const auto away = transform.toWorld(Vector3(0.0, 0.0, 0.8), Vector3(0.0, 0.0, 1.0), body);  // +x: into the wall
  ASSERT_TRUE(away.ok());
  EXPECT_TRUE(away.value().flipped);
  EXPECT_TRUE(away.value().normal.isApprox(-Vector3::UnitX(), 1e-12));
  EXPECT_GE(away.value().orientation.col(0).dot(Vector3::UnitX()), 0.0);  // r1_B . r1_blob >= 0
  EXPECT_NEAR(away.value().orientation.determinant(), 1.0, 1e-12);
  const auto toward = transform.toWorld(Vector3(0.0, 0.0, 0.8), Vector3(0.0, 0.0, -1.0), body);
  EXPECT_FALSE(toward.value().flipped);
  EXPECT_TRUE(toward.value().normal.isApprox(-Vector3::UnitX(), 1e-12));
}

TEST(WorldTransformTest, GivenEquation22ThenTheTurnIsRBlobTimesDiag) {
  const Matrix3 blob = blobOrientationFromNormal(Vector3::UnitX());  // r1 = -x
  const Matrix3 body = Matrix3::Identity();
  const Matrix3 turned = disambiguateBlobOrientation(blob, body);
  EXPECT_TRUE(turned.isApprox(blob * Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal(), 1e-15));
  EXPECT_TRUE(disambiguateBlobOrientation(turned, body).isApprox(turned, 1e-15));  // already facing
}

// The 68 deg girder face, seen from below and in front: its outward normal
// points down and back toward the vehicle, and stays so.
TEST(WorldTransformTest, GivenTheInclinedGirderFaceThenItsNormalIsKept) {
  const double angle = degreesToRadians(68.0);
  const Vector3 outward(-std::cos(angle), 0.0, -std::sin(angle));
  const Matrix3 blob = blobOrientationFromNormal(outward);
  const Matrix3 turned = disambiguateBlobOrientation(blob, Matrix3::Identity());
  EXPECT_TRUE((-turned.col(0)).isApprox(outward.normalized(), 1e-12));
}

TEST(WorldTransformTest, GivenAnyNormalThenTheBlobFrameIsARotationWithR1IntoTheSurface) {
  RandomStream random(11, "blob-frames");
  for (int i = 0; i < 200; ++i) {
    Vector3 normal = random.gaussianVector(1.0);
    if (i == 0) normal = Vector3::UnitZ();   // a floor
    if (i == 1) normal = -Vector3::UnitZ();  // a ceiling
    const Matrix3 frame = blobOrientationFromNormal(normal);
    EXPECT_TRUE((frame.transpose() * frame).isApprox(Matrix3::Identity(), 1e-12));
    EXPECT_NEAR(frame.determinant(), 1.0, 1e-12);
    EXPECT_TRUE(frame.col(0).isApprox(-normal.normalized(), 1e-12));
  }
}

TEST(WorldTransformTest, GivenNonFiniteOrZeroInputThenItIsRejected) {
  const WorldTransform transform(forwardCamera());
  const Pose body;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(transform.toWorld(Vector3(nan, 0, 1), -Vector3::UnitZ(), body).code(), PerceptionCode::invalid_input);
  EXPECT_EQ(transform.toWorld(Vector3(0, 0, 1), Vector3::Zero(), body).code(), PerceptionCode::invalid_input);
  Pose bad_body;
  bad_body.position.x() = nan;
  EXPECT_EQ(transform.toWorld(Vector3(0, 0, 1), -Vector3::UnitZ(), bad_body).code(), PerceptionCode::invalid_input);
}

}  // namespace
}  // namespace bondline::perception
