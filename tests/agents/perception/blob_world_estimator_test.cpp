#include "bondline/agents/perception/blob_world_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "bondline/core/units.hpp"

namespace bondline::perception {
namespace {

Pose forwardCamera() {
  Matrix3 optical_in_body;
  optical_in_body.col(0) = -Vector3::UnitY();
  optical_in_body.col(1) = -Vector3::UnitZ();
  optical_in_body.col(2) = Vector3::UnitX();
  return Pose{Vector3(0.2, 0.0, 0.0), Quaternion(optical_in_body)};
}

TrackedBlob tracked(int id, const Vector3& position_camera, const Vector3& normal_camera, int unseen = 0) {
  TrackedBlob blob;
  blob.track_id = id;
  blob.blob.position_m = position_camera;
  blob.blob.normal = normal_camera;
  blob.unseen_frames = unseen;
  return blob;
}

TEST(BlobWorldEstimatorTest, GivenASeenBlobThenTheEstimateStartsAtItsWorldPosition) {
  BlobWorldEstimator estimator(BlobKalmanParameters{}, forwardCamera());
  const Pose body{Vector3(4.0, 0.0, 3.0), Quaternion::Identity()};
  const auto result = estimator.update(0.0, tracked(1, Vector3(0.0, 0.0, 1.8), -Vector3::UnitZ()), body);
  ASSERT_TRUE(result.ok());
  EXPECT_TRUE(result.value().valid);
  EXPECT_TRUE(result.value().measured);
  EXPECT_TRUE(result.value().position.isApprox(Vector3(6.0, 0.0, 3.0), 1e-12));
  EXPECT_TRUE(result.value().normal.isApprox(-Vector3::UnitX(), 1e-12));
}

// The tracker's remembered pose is in the camera frame of an older frame:
// feeding it with today's odometry would move the blob with the vehicle.
TEST(BlobWorldEstimatorTest, GivenARememberedBlobThenItIsNotAMeasurementAndTheFilterPredicts) {
  BlobWorldEstimator estimator(BlobKalmanParameters{}, forwardCamera());
  ASSERT_TRUE(estimator
                  .update(0.0, tracked(1, Vector3(0.0, 0.0, 1.8), -Vector3::UnitZ()),
                          Pose{Vector3(4.0, 0, 3), Quaternion::Identity()})
                  .ok());
  const auto result =
      estimator.update(0.1, tracked(1, Vector3(0.0, 0.0, 1.8), -Vector3::UnitZ(), 3), Pose{Vector3(4.5, 0, 3), Quaternion::Identity()});
  ASSERT_TRUE(result.value().valid);
  EXPECT_FALSE(result.value().measured);
  EXPECT_NEAR(result.value().position.x(), 6.0, 1e-9);  // not 6.5
}

TEST(BlobWorldEstimatorTest, GivenAChangeOfTrackThenTheFilterStartsAfreshAtTheNewBlob) {
  BlobWorldEstimator estimator(BlobKalmanParameters{}, forwardCamera());
  const Pose body{Vector3(4.0, 0.0, 3.0), Quaternion::Identity()};
  for (int k = 0; k < 10; ++k) {
    ASSERT_TRUE(estimator.update(0.033 * k, tracked(1, Vector3(0.0, 0.0, 1.8), -Vector3::UnitZ()), body).ok());
  }
  const auto result = estimator.update(0.4, tracked(2, Vector3(0.5, 0.0, 1.8), -Vector3::UnitZ()), body);
  EXPECT_EQ(result.value().track_id, 2);
  EXPECT_TRUE(result.value().position.isApprox(Vector3(6.0, -0.5, 3.0), 1e-12));
}

TEST(BlobWorldEstimatorTest, GivenNoisyNormalsThenTheEstimateIsTheirMean) {
  BlobWorldEstimator estimator(BlobKalmanParameters{}, forwardCamera());
  const Pose body{Vector3(4.0, 0.0, 3.0), Quaternion::Identity()};
  const double tilt = degreesToRadians(2.0);
  ASSERT_TRUE(
      estimator.update(0.0, tracked(1, Vector3(0, 0, 1.8), Vector3(std::sin(tilt), 0.0, -std::cos(tilt))), body).ok());
  const auto result =
      estimator.update(0.033, tracked(1, Vector3(0, 0, 1.8), Vector3(-std::sin(tilt), 0.0, -std::cos(tilt))), body);
  EXPECT_TRUE(result.value().normal.isApprox(-Vector3::UnitX(), 1e-12));
  EXPECT_NEAR(result.value().latest_measurement.normal.y(), std::sin(tilt), 1e-12);  // optical x is body -y
}

TEST(BlobWorldEstimatorTest, GivenNothingForLongerThanTheSilenceThenTheEstimateIsInvalid) {
  BlobWorldEstimator estimator(BlobKalmanParameters{}, forwardCamera());
  const Pose body{Vector3(4.0, 0.0, 3.0), Quaternion::Identity()};
  ASSERT_TRUE(estimator.update(0.0, tracked(1, Vector3(0, 0, 1.8), -Vector3::UnitZ()), body).ok());
  EXPECT_TRUE(estimator.update(1.0, std::nullopt, body).value().valid);
  EXPECT_FALSE(estimator.update(2.5, std::nullopt, body).value().valid);
}

}  // namespace
}  // namespace bondline::perception
