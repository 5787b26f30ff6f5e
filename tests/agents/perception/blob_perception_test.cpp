// BlobPerception on frames from the simulated camera: the reference bridge
// with a disc of resin on the pier wall, seen from a vehicle whose poses are
// known, fed as the hardware interface delivers them (odometry at its own
// rate, colour on the 30 Hz grid, depth 3 ms later).
#include "bondline/agents/perception/blob_perception.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "bondline/core/units.hpp"
#include "support/perception_test_support.hpp"
#include "support/painted_bridge_scene.hpp"

namespace bondline {
namespace {

using perception::BlobPerception;
using perception::PerceptionFrameReport;
using testing::PaintedBridgeScene;

constexpr double kBlobRadius = 0.0625;  // a 12.5 cm blob
constexpr double kBlobY = 0.0;
constexpr double kBlobZ = 3.0;

struct FlightPlan {
  std::function<Pose(double)> body_at;            // true body pose at time t
  std::function<bool(double)> camera_on = [](double) { return true; };
  double odometry_rate_hz = 250.0;
  double duration_s = 3.0;
};

struct FlightLog {
  std::vector<PerceptionFrameReport> reports;
  int detection_messages = 0;
};

// Steps time in 1 ms and delivers what a vehicle's hardware would: odometry
// on its grid, colour on the camera's, depth at the camera's offset after it.
FlightLog fly(BlobPerception& perception, PaintedBridgeScene& scene, const FlightPlan& plan) {
  FlightLog log;
  const CameraParameters& camera = scene.camera();
  const auto period_ms = [](double rate_hz) { return static_cast<int>(std::lround(1000.0 / rate_hz)); };
  const int odometry_period = period_ms(plan.odometry_rate_hz);
  const double frame_period_s = 1.0 / camera.rate_hz;
  const int offset_ms = static_cast<int>(std::lround(camera.depth_time_offset_s * 1000.0));
  int next_frame = 0;
  double pending_depth_stamp = -1.0;
  // Frames expose before the end; the loop runs on until the last depth is in.
  const int steps = static_cast<int>(std::lround(plan.duration_s * 1000.0)) + offset_ms + 1;
  ColorImage color;
  DepthImage depth;
  for (int step = 0; step <= steps; ++step) {
    const double t = step * 1e-3;
    SensorReadings readings;
    control::VehicleEstimate estimate;
    if (step % odometry_period == 0) {
      OdometrySample odometry;
      odometry.time_s = t;
      odometry.pose = plan.body_at(t);
      const double h = 1e-3;
      odometry.linear_velocity = (plan.body_at(t + h).position - plan.body_at(t - h).position) / (2.0 * h);
      readings.odometry = odometry;
      estimate.pose = odometry.pose;
      estimate.linear_velocity = odometry.linear_velocity;
      estimate.valid = true;
    }
    // Colour exposes on the grid; the depth of the same frame offset_ms later.
    if (t + 1e-9 >= next_frame * frame_period_s && t < plan.duration_s - 1e-9) {
      if (plan.camera_on(t)) {
        const double depth_stamp = t + offset_ms * 1e-3;
        scene.render(plan.body_at(t), plan.body_at(depth_stamp), t, color, depth);
        readings.color_image = color;
        pending_depth_stamp = depth_stamp;
      }
      ++next_frame;
    }
    if (pending_depth_stamp >= 0.0 && std::abs(t - pending_depth_stamp) < 0.5e-3) {
      depth.stamp_s = pending_depth_stamp;
      readings.depth_image = depth;
      pending_depth_stamp = -1.0;
    }
    for (PerceptionFrameReport& report : perception.absorb(readings, estimate)) log.reports.push_back(report);
    if (perception.takeDetection(t)) ++log.detection_messages;
  }
  return log;
}

// A pass along the wall at `distance` from it (body origin), moving along +y.
FlightPlan surveyPass(double distance, double speed, double duration_s) {
  FlightPlan plan;
  plan.duration_s = duration_s;
  plan.body_at = [=](double t) {
    const double y = kBlobY - 0.5 * speed * duration_s + speed * t;
    return PaintedBridgeScene::bodyPose(Vector3(6.0 - distance, y, kBlobZ), 0.0);
  };
  return plan;
}

class BlobPerceptionTest : public ::testing::Test {
 protected:
  void SetUp() override { scene.paintDiscOnPierWall(kBlobY, kBlobZ, kBlobRadius); }

  PaintedBridgeScene scene{7};
  PerceptionParameters parameters;
};

TEST_F(BlobPerceptionTest, GivenASurveyPassAtOneAndAHalfMetresThenItLocksWithinOneCentimetreOfThePaint) {
  BlobPerception perception(parameters, scene.camera(), "manipulator");
  const FlightLog log = fly(perception, scene, surveyPass(1.5, 0.3, 3.0));
  const perception::PerceptionEstimate& estimate = perception.estimate();
  ASSERT_TRUE(estimate.valid);
  EXPECT_TRUE(estimate.locked);
  EXPECT_EQ(estimate.track_id, 1);
  // The goals are 1 cm and 1 deg; measured 0.41 mm and 0.047 deg (issue 18):
  // 1.5 mm and 0.25 deg, three and five times that (one rendered pass).
  EXPECT_LT((estimate.position - scene.paintCentroid()).norm(), 1.5e-3);
  EXPECT_LT(testing::angleDegrees(estimate.normal, -Vector3::UnitX()), 0.25);
  EXPECT_NEAR(estimate.radius_m, kBlobRadius, 0.1 * kBlobRadius);
  EXPECT_LE(estimate.position_std_m, parameters.lock.max_position_std_m);
  // 3 s at 30 Hz: 90 frames, every one paired and with a pose.
  const perception::PerceptionCounters& counters = perception.counters();
  EXPECT_EQ(counters.frames, 90u);
  EXPECT_EQ(counters.frames_without_pose, 0u);
  EXPECT_EQ(counters.failed_frames, 0u);
  EXPECT_GE(counters.detected_frames, 87u);
  EXPECT_EQ(log.detection_messages, static_cast<int>(counters.frames));
  // Every estimate after the lock lies within 1.5 mm too (the worst of 80
  // measured 0.50 mm), and the lock came after the configured run of detections.
  int first_locked = -1;
  for (std::size_t i = 0; i < log.reports.size(); ++i) {
    const PerceptionFrameReport& report = log.reports[i];
    EXPECT_GT(report.total_ms, 0.0);
    EXPECT_NEAR(report.depth_stamp_s - report.color_stamp_s, 0.003, 1e-9);
    if (report.estimate.locked && first_locked < 0) first_locked = static_cast<int>(i);
    if (first_locked >= 0) {
      EXPECT_LT((report.estimate.position - scene.paintCentroid()).norm(), 1.5e-3) << i;
    }
  }
  EXPECT_GE(first_locked, parameters.lock.min_consecutive_detections - 1);
  EXPECT_LT(first_locked, 30);
}

TEST_F(BlobPerceptionTest, GivenSparseOdometryOnAFastPassThenTheExposurePoseIsInterpolated) {
  // At 1 m/s odometry every 50 ms is up to 25 mm from any exposure: using the
  // latest pose instead of the interpolated one would smear the blob by that.
  parameters.frame_pose.max_extrapolation_s = 0.06;
  BlobPerception perception(parameters, scene.camera(), "manipulator");
  FlightPlan plan = surveyPass(1.2, 1.0, 1.0);
  plan.odometry_rate_hz = 20.0;
  const FlightLog log = fly(perception, scene, plan);
  ASSERT_TRUE(perception.estimate().valid);
  int measured = 0;
  for (const PerceptionFrameReport& report : log.reports) {
    ASSERT_TRUE(report.has_pose);
    EXPECT_LT((report.body_in_world.position - plan.body_at(report.color_stamp_s).position).norm(), 1e-6);
    if (report.detected) ++measured;
  }
  EXPECT_GT(measured, 25);
  EXPECT_LT((perception.estimate().position - scene.paintCentroid()).norm(), 1.5e-3) << "0.17 mm measured";
}

TEST_F(BlobPerceptionTest, GivenFramesWithoutOdometryThenTheyHaveNoPoseAndNoDetectionIsMade) {
  BlobPerception perception(parameters, scene.camera(), "manipulator");
  FlightPlan plan = surveyPass(1.5, 0.3, 0.5);
  plan.odometry_rate_hz = 1.0;  // one sample at t = 0 only
  const FlightLog log = fly(perception, scene, plan);
  const perception::PerceptionCounters& counters = perception.counters();
  EXPECT_EQ(counters.frames, 15u);
  // Only the frame at t = 0 is within the extrapolation limit of the sample.
  EXPECT_EQ(counters.frames_without_pose, 14u);
  EXPECT_EQ(counters.detected_frames, 1u);
  EXPECT_FALSE(perception.estimate().locked);
  EXPECT_EQ(log.detection_messages, 1);
}

TEST_F(BlobPerceptionTest, GivenAStaleFrameOrRepeatedStampsThenNoMessage) {
  BlobPerception perception(parameters, scene.camera(), "manipulator");
  const Pose body = PaintedBridgeScene::bodyPose(Vector3(4.5, 0.0, kBlobZ));
  SensorReadings readings;
  control::VehicleEstimate estimate;
  estimate.pose = body;
  estimate.valid = true;
  readings.odometry = OdometrySample{0.0, body, Vector3::Zero(), Vector3::Zero()};
  ColorImage color;
  DepthImage depth;
  scene.render(body, body, 0.0, color, depth);
  readings.color_image = color;
  readings.depth_image = depth;
  ASSERT_EQ(perception.absorb(readings, estimate).size(), 1u);
  EXPECT_FALSE(perception.takeDetection(5.0).has_value()) << "older than the filter's reset silence";
  EXPECT_EQ(perception.absorb(readings, estimate).size(), 0u) << "the same stamps again are refused";
  EXPECT_EQ(perception.counters().rejected_frames, 2u);
  EXPECT_FALSE(perception.takeDetection(0.1).has_value()) << "nothing new since the last call";
  perception.reset();
  EXPECT_FALSE(perception.estimate().valid);
  EXPECT_EQ(perception.counters().frames, 0u);
  EXPECT_EQ(perception.absorb(readings, estimate).size(), 1u) << "after a reset the stamps start afresh";
}

TEST_F(BlobPerceptionTest, GivenASingleFrameThenTheMessageNamesTheVehicleAndIsNotLocked) {
  BlobPerception perception(parameters, scene.camera(), "manipulator");
  const Pose body = PaintedBridgeScene::bodyPose(Vector3(4.5, 0.1, kBlobZ));
  SensorReadings readings;
  control::VehicleEstimate estimate;
  estimate.pose = body;
  estimate.valid = true;
  readings.odometry = OdometrySample{0.2, body, Vector3::Zero(), Vector3::Zero()};
  ColorImage color;
  DepthImage depth;
  scene.render(body, body, 0.2, color, depth);
  readings.color_image = color;
  readings.depth_image = depth;
  const std::vector<PerceptionFrameReport> reports = perception.absorb(readings, estimate);
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_TRUE(reports[0].detected);
  ASSERT_TRUE(reports[0].measured_blob.has_value());
  EXPECT_GT(reports[0].measured_blob->radius_px, 20.0);
  const std::optional<DetectionMessage> message = perception.takeDetection(0.25);
  ASSERT_TRUE(message.has_value());
  EXPECT_EQ(message->vehicle_id, "manipulator");
  EXPECT_DOUBLE_EQ(message->time_s, 0.25);
  EXPECT_FALSE(message->locked);
  EXPECT_EQ(message->track_id, 1);
  EXPECT_LT((message->position - scene.paintCentroid()).norm(), 0.02);
  EXPECT_NEAR(message->normal.norm(), 1.0, 1e-9);
  EXPECT_GT(message->radius_m, 0.8 * kBlobRadius);
  EXPECT_FALSE(perception.takeDetection(0.26).has_value()) << "once per frame";
}

TEST_F(BlobPerceptionTest, GivenADropoutThenTheLockIsLostAndRegained) {
  BlobPerception perception(parameters, scene.camera(), "manipulator");
  FlightPlan plan = surveyPass(1.5, 0.0, 3.0);
  // The camera looks away (yaw 60 deg: the blob leaves the image) from 1.0 to 1.6 s.
  const auto away = [](double t) { return t >= 1.0 && t < 1.6; };
  plan.body_at = [away](double t) {
    return PaintedBridgeScene::bodyPose(Vector3(4.5, kBlobY, kBlobZ), away(t) ? degreesToRadians(60.0) : 0.0);
  };
  const FlightLog log = fly(perception, scene, plan);
  bool locked_before = false;
  bool lost_during = false;
  bool locked_after = false;
  for (const PerceptionFrameReport& report : log.reports) {
    const double t = report.color_stamp_s;
    if (t < 1.0) locked_before = locked_before || report.estimate.locked;
    if (away(t)) {
      EXPECT_FALSE(report.detected) << t;
      lost_during = lost_during || !report.estimate.locked;
      EXPECT_TRUE(report.estimate.valid) << "the filter keeps predicting through the dropout";
    }
    if (t > 2.5) locked_after = locked_after || report.estimate.locked;
  }
  EXPECT_TRUE(locked_before);
  EXPECT_TRUE(lost_during);
  EXPECT_TRUE(locked_after);
  EXPECT_EQ(perception.estimate().track_id, 1) << "the tracker kept the blob through the dropout";
  EXPECT_LT((perception.estimate().position - scene.paintCentroid()).norm(), 1.5e-3) << "0.20 mm measured";
}

TEST(BlobPerceptionMountTest, GivenACameraPitchedDownAndOffsetThenTheMountIsUsed) {
  CameraParameters camera;
  camera.mount_position = Vector3(0.2, 0.05, -0.1);
  camera.mount_rpy = Vector3(0.0, degreesToRadians(25.0), 0.0);
  PaintedBridgeScene scene(3, camera);
  scene.paintDiscOnPierWall(0.3, 2.5, kBlobRadius);
  BlobPerception perception(PerceptionParameters{}, camera, "manipulator");
  FlightPlan plan;
  plan.duration_s = 1.5;
  // 0.7 m above the blob, 1.3 m out: the pitched camera looks down at it.
  plan.body_at = [](double t) { return PaintedBridgeScene::bodyPose(Vector3(4.7, 0.25 + 0.1 * t, 3.2), 0.0); };
  fly(perception, scene, plan);
  ASSERT_TRUE(perception.estimate().locked);
  // Measured 0.39 mm and 0.039 deg: 1.5 mm and 0.25 deg.
  EXPECT_LT((perception.estimate().position - scene.paintCentroid()).norm(), 1.5e-3);
  EXPECT_LT(testing::angleDegrees(perception.estimate().normal, -Vector3::UnitX()), 0.25);
}

}  // namespace
}  // namespace bondline
