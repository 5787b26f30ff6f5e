#include "bondline/agents/perception/perception_parameters.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "bondline/core/config_error.hpp"

namespace bondline {
namespace {

using ::testing::HasSubstr;

std::string errorsOf(const std::string& text) {
  try {
    loadPerceptionParametersText(text, "perception.yaml");
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

TEST(PerceptionParametersTest, GivenAnEmptyMappingThenTheReferenceDefaultsApply) {
  const PerceptionParameters parameters = loadPerceptionParametersText("{}", "perception.yaml");
  EXPECT_DOUBLE_EQ(parameters.detector.hsv_low.hue, 5.0);
  EXPECT_DOUBLE_EQ(parameters.detector.hsv_high.saturation, 255.0);
  EXPECT_EQ(parameters.detector.method, BlobDetectionMethod::contours);
  EXPECT_DOUBLE_EQ(parameters.plane.ransac_threshold_m, 0.01);
  EXPECT_EQ(parameters.plane.ransac_iterations, 100);
  EXPECT_EQ(parameters.tracker.max_unseen_frames, 50);
  EXPECT_DOUBLE_EQ(parameters.kalman.rate_hz, 50.0);
  EXPECT_DOUBLE_EQ(parameters.kalman.reset_silence_s, 2.0);
  EXPECT_DOUBLE_EQ(parameters.synchronizer.max_interval_s, 0.015);
}

TEST(PerceptionParametersTest, GivenValuesThenEverySectionIsRead) {
  const PerceptionParameters parameters = loadPerceptionParametersText(R"(
detector: {hsv_low: [170, 120, 40], hsv_high: [10, 255, 250], min_area_px: 50, max_area_px: 9000,
           min_inertia_ratio: 0.3, max_blobs: 2, method: simple_blob_detector}
plane: {ransac_threshold_m: 0.02, ransac_iterations: 50, ransac_max_points: 500, fit_max_points: 4000,
        region_scale: 1.2, min_points: 40}
tracker: {gate_m: 0.5, max_unseen_frames: 10}
kalman: {rate_hz: 100, acceleration_noise: 0.5, measurement_noise_m: 0.02, initial_velocity_std: 1.0,
         reset_silence_s: 3}
synchronizer: {max_interval_s: 0.01, queue_size: 3, min_frame_period_s: 0.03}
)", "perception.yaml");
  EXPECT_DOUBLE_EQ(parameters.detector.hsv_low.hue, 170.0);
  EXPECT_DOUBLE_EQ(parameters.detector.hsv_high.value, 250.0);
  EXPECT_DOUBLE_EQ(parameters.detector.max_area_px, 9000.0);
  EXPECT_EQ(parameters.detector.max_blobs, 2);
  EXPECT_EQ(parameters.detector.method, BlobDetectionMethod::simple_blob_detector);
  EXPECT_DOUBLE_EQ(parameters.plane.ransac_threshold_m, 0.02);
  EXPECT_EQ(parameters.plane.fit_max_points, 4000);
  EXPECT_DOUBLE_EQ(parameters.plane.region_scale, 1.2);
  EXPECT_DOUBLE_EQ(parameters.tracker.gate_m, 0.5);
  EXPECT_EQ(parameters.tracker.max_unseen_frames, 10);
  EXPECT_DOUBLE_EQ(parameters.kalman.rate_hz, 100.0);
  EXPECT_DOUBLE_EQ(parameters.kalman.reset_silence_s, 3.0);
  EXPECT_EQ(parameters.synchronizer.queue_size, 3);
  EXPECT_DOUBLE_EQ(parameters.synchronizer.min_frame_period_s, 0.03);
}

TEST(PerceptionParametersTest, GivenBadValuesThenEveryProblemIsReportedWithItsPath) {
  const std::string errors = errorsOf(R"(
detector: {hsv_low: [200, 10, 10], min_area_px: 500, max_area_px: 100, method: blobs}
plane: {ransac_threshold_m: -0.01}
tracker: {gate: 0.3}
kalman: {rate_hz: 0}
)");
  EXPECT_THAT(errors, HasSubstr("detector.hsv_low: hue must be <= 180"));
  EXPECT_THAT(errors, HasSubstr("detector.min_area_px: must be below max_area_px"));
  EXPECT_THAT(errors, HasSubstr("detector.method"));
  EXPECT_THAT(errors, HasSubstr("plane.ransac_threshold_m: must be > 0"));
  EXPECT_THAT(errors, HasSubstr("tracker.gate: unknown key (did you mean 'gate_m'?)"));
  EXPECT_THAT(errors, HasSubstr("kalman.rate_hz"));
}

TEST(PerceptionParametersTest, GivenLockAndFramePoseSectionsThenTheyAreReadAndChecked) {
  const PerceptionParameters defaults = loadPerceptionParametersText("{}", "perception.yaml");
  EXPECT_EQ(defaults.lock.min_consecutive_detections, 10);
  EXPECT_DOUBLE_EQ(defaults.lock.max_position_std_m, 0.006);
  EXPECT_DOUBLE_EQ(defaults.frame_pose.history_s, 1.0);
  EXPECT_DOUBLE_EQ(defaults.frame_pose.max_extrapolation_s, 0.02);
  const PerceptionParameters parameters = loadPerceptionParametersText(
      "lock: {min_consecutive_detections: 5, max_position_std_m: 0.01}\n"
      "frame_pose: {history_s: 2, max_extrapolation_s: 0.05}",
      "perception.yaml");
  EXPECT_EQ(parameters.lock.min_consecutive_detections, 5);
  EXPECT_DOUBLE_EQ(parameters.lock.max_position_std_m, 0.01);
  EXPECT_DOUBLE_EQ(parameters.frame_pose.history_s, 2.0);
  EXPECT_DOUBLE_EQ(parameters.frame_pose.max_extrapolation_s, 0.05);
  const std::string errors = errorsOf(
      "lock: {min_consecutive_detections: 0, max_position_std_m: 0}\nframe_pose: {history_s: 0, max_extrapolation: 1}");
  EXPECT_THAT(errors, HasSubstr("lock.min_consecutive_detections: must be >= 1"));
  EXPECT_THAT(errors, HasSubstr("lock.max_position_std_m: must be > 0"));
  EXPECT_THAT(errors, HasSubstr("frame_pose.history_s"));
  EXPECT_THAT(errors, HasSubstr("frame_pose.max_extrapolation: unknown key"));
}

TEST(PerceptionParametersTest, GivenSaturationBoundsInTheWrongOrderThenItIsAnError) {
  EXPECT_THAT(errorsOf("detector: {hsv_low: [5, 200, 50], hsv_high: [22, 150, 255]}"),
              HasSubstr("detector.hsv_low: saturation above hsv_high's"));
}

}  // namespace
}  // namespace bondline
