#include "bondline/agents/perception/blob_pipeline.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "bondline/agents/perception/approximate_time_synchronizer.hpp"
#include "bondline/agents/perception/blob_world_estimator.hpp"
#include "support/perception_test_support.hpp"

namespace bondline::perception {
namespace {

using testing::angleDegrees;
using testing::renderSyntheticFrame;
using testing::SyntheticScene;

TEST(BlobPipelineTest, GivenAFrameThenItReportsBlobsTheTrackedOneAndItsStageTimes) {
  BlobPipeline pipeline{PerceptionParameters{}};
  const RgbdFrame frame = renderSyntheticFrame(SyntheticScene{});
  const auto result = pipeline.process(frame.color, frame.depth, frame.intrinsics);
  ASSERT_TRUE(result.ok()) << result.message();
  ASSERT_EQ(result.value().image_blobs.size(), 1u);
  ASSERT_EQ(result.value().blobs.size(), 1u);
  ASSERT_TRUE(result.value().tracked.has_value());
  EXPECT_TRUE(result.value().tracked->seen());
  const StageTimes& times = result.value().times;
  EXPECT_GT(times.mask_ms, 0.0);
  EXPECT_GE(times.blobs_ms, 0.0);
  EXPECT_GT(times.plane_ms, 0.0);
  EXPECT_LE(times.mask_ms + times.blobs_ms + times.plane_ms + times.tracker_ms, times.total_ms + 1e-9);
}

TEST(BlobPipelineTest, GivenImagesOfDifferentSizesThenTheFrameIsRejectedBeforeAnyStage) {
  BlobPipeline pipeline{PerceptionParameters{}};
  RgbdFrame frame = renderSyntheticFrame(SyntheticScene{});
  ASSERT_TRUE(pipeline.process(frame.color, frame.depth, frame.intrinsics).ok());
  DepthImage small;
  small.width = 320;
  small.height = 240;
  small.depth_m.assign(320 * 240, 1.0f);
  const auto result = pipeline.process(frame.color, small, frame.intrinsics);
  EXPECT_EQ(result.code(), PerceptionCode::invalid_input);
  EXPECT_NE(result.message().find("640x480"), std::string::npos);
  EXPECT_EQ(pipeline.tracker().tracks().front().unseen_frames, 0);  // the bad frame did not count
  CameraIntrinsics other = frame.intrinsics;
  other.width = 1280;
  EXPECT_EQ(pipeline.process(frame.color, frame.depth, other).code(), PerceptionCode::invalid_input);
}

// The paper's experiment in miniature (Figures 7-8): a vehicle flies past a
// blob on the pier wall at 1.3-1.8 m, moving and turning, with a 10-frame
// gap in detection. Colour and depth come 3 ms apart through the
// synchroniser; the world estimate is compared with the truth.
TEST(BlobPipelineTest, GivenAMovingVehicleThenTheFilteredWorldEstimateMeetsTheGoals) {
  const Vector3 blob_world(6.0, 0.3, 3.0);
  const Vector3 outward(-1.0, 0.0, 0.0);
  Matrix3 optical_in_body;
  optical_in_body.col(0) = -Vector3::UnitY();
  optical_in_body.col(1) = -Vector3::UnitZ();
  optical_in_body.col(2) = Vector3::UnitX();
  const Pose camera_in_body{Vector3(0.2, 0.0, 0.05), Quaternion(optical_in_body)};
  const PerceptionParameters parameters;
  BlobPipeline pipeline(parameters);
  BlobWorldEstimator estimator(parameters.kalman, camera_in_body);
  ApproximateTimeSynchronizer<ColorImage, DepthImage> synchronizer(parameters.synchronizer);

  const auto bodyAt = [](double t) {
    return Pose{Vector3(4.2 + 0.3 * std::sin(0.8 * t), -0.2 + 0.5 * t, 2.95 + 0.05 * std::sin(2.0 * t)),
                quaternionFromEuler(0.03 * std::sin(3.0 * t), 0.02, 0.15 * std::sin(t))};
  };
  double squared_error = 0.0, worst_normal_deg = 0.0;
  int compared = 0, detected = 0;
  for (int k = 0; k < 45; ++k) {
    const double t = k / 30.0;
    const Pose camera = bodyAt(t).compose(camera_in_body);
    SyntheticScene scene;
    scene.discs.front().center_m = camera.inverse().transformPoint(blob_world);
    scene.plane_normal = camera.orientation.conjugate() * outward;
    scene.seed = 100 + static_cast<std::uint64_t>(k);
    scene.stamp_s = t;
    RgbdFrame frame = renderSyntheticFrame(scene);
    frame.depth.stamp_s = t + 0.003;
    ASSERT_TRUE(synchronizer.pushFirst(std::move(frame.color)).ok());
    ASSERT_TRUE(synchronizer.pushSecond(std::move(frame.depth)).ok());
    while (auto pair = synchronizer.takePair()) {
      const double frame_time = pair->first.stamp_s;
      std::optional<TrackedBlob> tracked;
      if (k < 20 || k >= 30) {  // frames 20-29: the detector sees nothing (motion blur, say)
        const auto detections = pipeline.process(pair->first, pair->second, frame.intrinsics);
        ASSERT_TRUE(detections.ok()) << detections.message();
        tracked = detections.value().tracked;
        if (tracked && tracked->seen()) ++detected;
      }
      // Odometry at the colour frame's time (exact here).
      const auto estimate = estimator.update(frame_time, tracked, bodyAt(frame_time));
      ASSERT_TRUE(estimate.ok()) << estimate.message();
      ASSERT_TRUE(estimate.value().valid);
      if (frame_time > 0.15) {
        squared_error += (estimate.value().position - blob_world).squaredNorm();
        worst_normal_deg = std::max(worst_normal_deg, angleDegrees(estimate.value().normal, outward));
        ++compared;
      }
    }
  }
  EXPECT_EQ(detected, 34);  // 44 pairs out (the last waits for its successor), 10 not looked at
  ASSERT_GT(compared, 30);
  // The goals are RMSE < 1 cm and normal < 1 deg (docs/BENCHMARKS.md,
  // Perception); measured 0.26 mm and 0.13 deg (issue 18): 1 mm and 0.4 deg,
  // about four and three times that (one deterministic pass).
  EXPECT_LT(std::sqrt(squared_error / compared), 1e-3);
  EXPECT_LT(worst_normal_deg, 0.4);
}

}  // namespace
}  // namespace bondline::perception
