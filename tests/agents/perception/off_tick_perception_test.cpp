// The perception off the control tick hands the perception exactly what the
// tick would have: the same poses (its ring of odometry kept while the
// camera is off is dropped as the perception itself drops them) and the same
// frames, so every frame report and the estimate come out bit for bit as
// when the BlobPerception runs in the tick.
#include "bondline/agents/perception/off_tick_perception.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/painted_bridge_scene.hpp"

namespace bondline {
namespace {

using perception::BlobPerception;
using perception::OffTickPerception;
using perception::PerceptionFrameReport;
using testing::PaintedBridgeScene;

// A slow pass along the pier wall, 1.5 m off it, so that interpolating the
// pose at an exposure matters (a wrong sample is off by millimetres).
Pose bodyAt(double t) { return PaintedBridgeScene::bodyPose(Vector3(4.5, -0.6 + 0.3 * t, 3.0), 0.0); }

TEST(OffTickPerception, GivenSecondsOfOdometryWithTheCameraOffThenFramesThenEveryReportEqualsTheInTickPerceptions) {
  PaintedBridgeScene scene(7);
  scene.paintDiscOnPierWall(0.0, 3.0, 0.0625);
  const PerceptionParameters parameters;
  BlobPerception in_tick(parameters, scene.camera(), "manipulator");
  InlineComputeWorker worker(0.0);
  OffTickPerception off_tick(parameters, scene.camera(), "manipulator", worker);

  // 3 s of odometry at 250 Hz with the camera off (750 samples: the ring
  // grows and wraps while it keeps the last history_s of them), then frames
  // on the camera's 30 Hz grid for 0.5 s, depth 3 ms after colour.
  const double camera_on_s = 3.0;
  const double end_s = 3.5;
  const double frame_period_s = 1.0 / scene.camera().rate_hz;
  std::vector<PerceptionFrameReport> expected;
  std::vector<PerceptionFrameReport> delivered;
  ColorImage color;
  DepthImage depth;
  int next_frame = static_cast<int>(std::ceil(camera_on_s / frame_period_s));
  double pending_depth_s = -1.0;
  for (int step = 0; step <= static_cast<int>(std::lround(end_s * 1000.0)) + 4; ++step) {
    const double t = step * 1e-3;
    SensorReadings readings;
    control::VehicleEstimate estimate;
    if (step % 4 == 0) {
      OdometrySample odometry;
      odometry.time_s = t;
      odometry.pose = bodyAt(t);
      odometry.linear_velocity = Vector3(0.0, 0.3, 0.0);
      readings.odometry = odometry;
      estimate.pose = odometry.pose;
      estimate.linear_velocity = odometry.linear_velocity;
      estimate.valid = true;
    }
    if (t + 1e-9 >= next_frame * frame_period_s && t < end_s) {
      scene.render(bodyAt(t), bodyAt(t + 0.003), t, color, depth);
      readings.color_image = color;
      pending_depth_s = t + 0.003;
      ++next_frame;
    }
    if (pending_depth_s >= 0.0 && std::abs(t - pending_depth_s) < 0.5e-3) {
      depth.stamp_s = pending_depth_s;
      readings.depth_image = depth;
      pending_depth_s = -1.0;
    }
    for (PerceptionFrameReport& report : in_tick.absorb(readings, estimate)) expected.push_back(report);
    off_tick.absorb(std::move(readings), estimate, t);
    off_tick.deliver(t);
    for (const PerceptionFrameReport& report : off_tick.reports()) delivered.push_back(report);
  }

  ASSERT_EQ(expected.size(), 15u) << "0.5 s of frames at 30 Hz";
  ASSERT_EQ(delivered.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_TRUE(delivered[i].has_pose) << i;
    EXPECT_EQ(delivered[i].color_stamp_s, expected[i].color_stamp_s) << i;
    EXPECT_EQ(delivered[i].body_in_world.position, expected[i].body_in_world.position) << i;
    EXPECT_EQ(delivered[i].body_in_world.orientation.coeffs(), expected[i].body_in_world.orientation.coeffs()) << i;
    EXPECT_EQ(delivered[i].detected, expected[i].detected) << i;
    EXPECT_EQ(delivered[i].estimate.position, expected[i].estimate.position) << i;
  }
  EXPECT_TRUE(expected.back().detected);
  EXPECT_EQ(off_tick.estimate().position, in_tick.estimate().position);
  EXPECT_EQ(off_tick.counters().frames, in_tick.counters().frames);
}

}  // namespace
}  // namespace bondline
