#include "bondline/agents/perception/blob_3d.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "bondline/core/random.hpp"
#include "support/perception_test_support.hpp"

namespace bondline::perception {
namespace {

using testing::angleDegrees;
using testing::detectOnce;
using testing::discCenterOnPlane;
using testing::renderSyntheticFrame;
using testing::SyntheticScene;
using testing::tiltedNormal;

struct Tilt {
  double about_x_deg;
  double about_y_deg;
};

// Frames of known truth at 1-2 m, five orientations (up to 60 deg off the
// optical axis), bright and dim light, three noise seeds each (90 frames, the
// frames of BM_DetectionAccuracy): the goals of issue 5 are a position RMSE
// <= 1 cm and a normal error <= 1 deg. Measured (main at cef0f79, issue 18):
// position error max 1.49 mm, RMSE 0.65 mm overall and 1.05 mm at the worst
// distance, normal error max 0.52 deg. The limits sit near those: 2.5 mm per
// frame (1 mm above the worst of 90), 0.8 deg (0.28 deg above), RMSE 1.6 mm at
// each distance and 1 mm overall (about 1.5x).
TEST(Blob3dTest, GivenFramesOfKnownTruthAt1To2MetresThenPositionAndNormalMeetTheGoals) {
  const Tilt tilts[] = {{0, 0}, {30, 0}, {0, 45}, {20, -30}, {0, 60}};
  double squared_error_sum = 0.0;
  int frames = 0;
  for (const double distance : {1.0, 1.5, 2.0}) {
    double squared_error_at_distance = 0.0;
    int frames_at_distance = 0;
    for (const Tilt& tilt : tilts) {
      for (const double lighting : {1.0, 0.4}) {
        for (std::uint64_t seed = 1; seed <= 3; ++seed) {
          SyntheticScene scene;
          scene.discs.front().center_m = Vector3(0.1, -0.05, distance);
          scene.plane_normal = tiltedNormal(degreesToRadians(tilt.about_x_deg), degreesToRadians(tilt.about_y_deg));
          scene.lighting = lighting;
          scene.seed = seed;
          const FrameDetections detections = detectOnce(renderSyntheticFrame(scene));
          ASSERT_EQ(detections.blobs.size(), 1u) << distance << " m, tilt " << tilt.about_x_deg << "/"
                                                 << tilt.about_y_deg << ", light " << lighting;
          const Blob3d& blob = detections.blobs.front();
          const double error = (blob.position_m - discCenterOnPlane(scene, 0)).norm();
          const double normal_error = angleDegrees(blob.normal, scene.plane_normal);
          EXPECT_LT(error, 2.5e-3) << distance << " m, tilt " << tilt.about_x_deg << "/" << tilt.about_y_deg;
          EXPECT_LT(normal_error, 0.8) << distance << " m, tilt " << tilt.about_x_deg << "/" << tilt.about_y_deg;
          EXPECT_NEAR(blob.normal.norm(), 1.0, 1e-9);
          EXPECT_LT(blob.normal.dot(blob.position_m), 0.0);  // faces the camera
          EXPECT_GT(blob.inlier_ratio, 0.95);
          squared_error_at_distance += error * error;
          ++frames_at_distance;
        }
      }
    }
    const double rmse_at_distance = std::sqrt(squared_error_at_distance / frames_at_distance);
    EXPECT_LT(rmse_at_distance, 1.6e-3) << distance << " m";
    squared_error_sum += squared_error_at_distance;
    frames += frames_at_distance;
  }
  EXPECT_LT(std::sqrt(squared_error_sum / frames), 1e-3);
}

TEST(Blob3dTest, GivenNoDepthNoiseThenTheEstimateIsExactToAFractionOfAMillimetre) {
  SyntheticScene scene;
  scene.discs.front().center_m = Vector3(-0.2, 0.1, 1.4);
  scene.plane_normal = tiltedNormal(degreesToRadians(-25.0), degreesToRadians(35.0));
  scene.depth_noise_coefficient = 0.0;
  scene.hole_probability = 0.0;
  const FrameDetections detections = detectOnce(renderSyntheticFrame(scene));
  ASSERT_EQ(detections.blobs.size(), 1u);
  EXPECT_LT((detections.blobs[0].position_m - discCenterOnPlane(scene, 0)).norm(), 3e-4);
  EXPECT_LT(angleDegrees(detections.blobs[0].normal, scene.plane_normal), 0.02);
  EXPECT_NEAR(detections.blobs[0].plane_offset_m, -scene.plane_normal.dot(discCenterOnPlane(scene, 0)), 1e-4);
}

// The perspective sampling bias: an unweighted mean of the pixels of a
// tilted blob lies on its near side. The footprint weighting removes it;
// this guards the weighting with a noise-free 60 deg view at 1 m.
TEST(Blob3dTest, GivenAStronglyTiltedBlobThenTheCentroidIsNotPulledTowardTheNearSide) {
  SyntheticScene scene;
  scene.discs.front().center_m = Vector3(0.0, 0.0, 1.0);
  scene.plane_normal = tiltedNormal(0.0, degreesToRadians(60.0));
  scene.depth_noise_coefficient = 0.0;
  scene.hole_probability = 0.0;
  const FrameDetections detections = detectOnce(renderSyntheticFrame(scene));
  ASSERT_EQ(detections.blobs.size(), 1u);
  EXPECT_LT((detections.blobs[0].position_m - discCenterOnPlane(scene, 0)).norm(), 5e-4);
}

TEST(Blob3dTest, GivenManyHolesThenTheBlobIsStillFoundAccurately) {
  SyntheticScene scene;
  scene.discs.front().center_m = Vector3(0.0, 0.0, 1.5);
  scene.hole_probability = 0.5;
  const FrameDetections detections = detectOnce(renderSyntheticFrame(scene));
  ASSERT_EQ(detections.blobs.size(), 1u);
  // Measured 0.29 mm and 0.19 deg: 1.5 mm and 0.5 deg.
  EXPECT_LT((detections.blobs[0].position_m - discCenterOnPlane(scene, 0)).norm(), 1.5e-3);
  EXPECT_LT(angleDegrees(detections.blobs[0].normal, scene.plane_normal), 0.5);
}

// Depth spikes (flying pixels, a second surface behind) on a third of the
// points: RANSAC and the gate keep them out of the fit.
TEST(Blob3dTest, GivenOutliersOnAThirdOfThePointsThenThePlaneIgnoresThem) {
  SyntheticScene scene;
  scene.discs.front().center_m = Vector3(0.05, 0.0, 1.2);
  scene.plane_normal = tiltedNormal(degreesToRadians(15.0), 0.0);
  RgbdFrame frame = renderSyntheticFrame(scene);
  RandomStream random(9, "outliers");
  for (float& depth : frame.depth.depth_m) {
    if (depth > 0.0f && random.uniform(0.0, 1.0) < 0.33) depth += static_cast<float>(random.uniform(0.3, 1.5));
  }
  const FrameDetections detections = detectOnce(frame);
  ASSERT_EQ(detections.blobs.size(), 1u);
  // Measured 0.44 mm and 0.06 deg: 1.5 mm and 0.3 deg.
  EXPECT_LT((detections.blobs[0].position_m - discCenterOnPlane(scene, 0)).norm(), 1.5e-3);
  EXPECT_LT(angleDegrees(detections.blobs[0].normal, scene.plane_normal), 0.3);
  EXPECT_NEAR(detections.blobs[0].inlier_ratio, 0.67, 0.05);
}

TEST(Blob3dTest, GivenNoDepthAroundTheBlobThenItReportsInsufficientDepth) {
  SyntheticScene scene;
  RgbdFrame frame = renderSyntheticFrame(scene);
  std::fill(frame.depth.depth_m.begin(), frame.depth.depth_m.end(), 0.0f);
  BlobDetector detector{BlobDetectorParameters{}};
  MaskImage mask;
  const auto blobs = detector.detect(frame.color, mask);
  ASSERT_EQ(blobs.value().size(), 1u);
  Blob3dEstimator estimator{BlobPlaneParameters{}};
  const auto result = estimator.estimate(blobs.value()[0], mask, frame.depth, frame.intrinsics);
  EXPECT_EQ(result.code(), PerceptionCode::insufficient_depth);
  EXPECT_NE(result.message().find("0 points with depth"), std::string::npos);
}

TEST(Blob3dTest, GivenMismatchedImagesOrBadIntrinsicsThenTheInputIsRejected) {
  const RgbdFrame frame = renderSyntheticFrame(SyntheticScene{});
  BlobDetector detector{BlobDetectorParameters{}};
  MaskImage mask;
  const auto blobs = detector.detect(frame.color, mask);
  ASSERT_EQ(blobs.value().size(), 1u);
  Blob3dEstimator estimator{BlobPlaneParameters{}};
  CameraIntrinsics bad = frame.intrinsics;
  bad.fx = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(estimator.estimate(blobs.value()[0], mask, frame.depth, bad).code(), PerceptionCode::invalid_input);
  DepthImage small = frame.depth;
  small.width = 320;
  small.height = 240;
  small.depth_m.resize(320 * 240);
  EXPECT_EQ(estimator.estimate(blobs.value()[0], mask, small, frame.intrinsics).code(), PerceptionCode::invalid_input);
  ImageBlob nan_blob = blobs.value()[0];
  nan_blob.u = std::numeric_limits<double>::infinity();
  EXPECT_EQ(estimator.estimate(nan_blob, mask, frame.depth, frame.intrinsics).code(), PerceptionCode::invalid_input);
}

}  // namespace
}  // namespace bondline::perception
