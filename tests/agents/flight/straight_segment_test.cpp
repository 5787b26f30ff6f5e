#include "bondline/agents/flight/straight_segment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "bondline/core/units.hpp"

namespace bondline::flight {
namespace {

constexpr double kStep = 0.001;  // 1 ms sampling
constexpr double kDeg = kPi / 180.0;

SegmentLimits limits() {
  SegmentLimits limits;
  limits.speed = 2.0;
  limits.acceleration = 1.5;
  return limits;
}

struct Extremes {
  double speed = 0.0;
  double acceleration = 0.0;     // as reported by the samples
  double fd_speed = 0.0;         // finite differences of position
  double fd_acceleration = 0.0;  // finite differences of velocity
  double fd_yaw_rate = 0.0;
  double turned = 0.0;           // signed sum of the wrapped yaw steps
};

Extremes sampleEvery1ms(const StraightSegment& segment) {
  Extremes extremes;
  SegmentSample previous = segment.sample(0.0);
  for (double t = kStep; t <= segment.duration() + 0.05; t += kStep) {
    const SegmentSample sample = segment.sample(t);
    extremes.speed = std::max(extremes.speed, sample.velocity.norm());
    extremes.acceleration = std::max(extremes.acceleration, sample.acceleration.norm());
    extremes.fd_speed = std::max(extremes.fd_speed, (sample.position - previous.position).norm() / kStep);
    extremes.fd_acceleration = std::max(extremes.fd_acceleration, (sample.velocity - previous.velocity).norm() / kStep);
    const double yaw_step = wrapAngle(sample.yaw - previous.yaw);
    extremes.fd_yaw_rate = std::max(extremes.fd_yaw_rate, std::abs(yaw_step) / kStep);
    extremes.turned += yaw_step;
    previous = sample;
  }
  return extremes;
}

TEST(StraightSegmentTest, GivenSegmentWhenSampledAtStartThenAtRestAtStart) {
  const Vector3 start(1.0, 2.0, 3.0);
  const StraightSegment segment(start, 0.3, Vector3(6.0, -1.0, 4.0), 0.3, limits());
  for (const double t : {0.0, -1.0}) {
    const SegmentSample sample = segment.sample(t);
    EXPECT_TRUE(sample.position.isApprox(start, 1e-15));
    EXPECT_EQ(sample.velocity, Vector3::Zero());
    EXPECT_NEAR(sample.yaw, 0.3, 1e-15);
  }
}

TEST(StraightSegmentTest, GivenSegmentWhenSampledAtOrAfterEndThenAtRestAtEnd) {
  const Vector3 end(6.0, -1.0, 4.0);
  const StraightSegment segment(Vector3(1.0, 2.0, 3.0), 0.0, end, 1.0, limits());
  for (const double t : {segment.duration(), segment.duration() + 10.0}) {
    const SegmentSample sample = segment.sample(t);
    EXPECT_TRUE(sample.position.isApprox(end, 1e-15));
    EXPECT_EQ(sample.velocity, Vector3::Zero());
    EXPECT_EQ(sample.acceleration, Vector3::Zero());
    EXPECT_NEAR(sample.yaw, 1.0, 1e-15);
  }
  // Just before the end the vehicle is already almost stopped there.
  const SegmentSample almost = segment.sample(segment.duration() - 1e-6);
  EXPECT_NEAR((almost.position - end).norm(), 0.0, 1e-9);
  EXPECT_NEAR(almost.velocity.norm(), 0.0, 1e-5);
}

TEST(StraightSegmentTest, GivenLongSegmentWhenPlannedThenTrapezoidDuration) {
  const double length = 10.0;  // longer than v^2 / a = 2.67 m, so it cruises
  const StraightSegment segment(Vector3::Zero(), 0.0, Vector3(6.0, 8.0, 0.0) * length / 10.0, 0.0, limits());
  EXPECT_NEAR(segment.duration(), length / limits().speed + limits().speed / limits().acceleration, 1e-12);
  // Halfway through in time is halfway along, at cruise speed.
  const SegmentSample middle = segment.sample(segment.duration() / 2.0);
  EXPECT_NEAR(middle.position.norm(), length / 2.0, 1e-9);
  EXPECT_NEAR(middle.velocity.norm(), limits().speed, 1e-12);
}

TEST(StraightSegmentTest, GivenShortSegmentWhenPlannedThenTriangleDuration) {
  const double length = 1.0;
  const StraightSegment segment(Vector3::Zero(), 0.0, Vector3(0.0, 0.0, -length), 0.0, limits());
  EXPECT_NEAR(segment.duration(), 2.0 * std::sqrt(length / limits().acceleration), 1e-12);
  const Extremes extremes = sampleEvery1ms(segment);
  EXPECT_LT(extremes.speed, limits().speed);
  EXPECT_NEAR(extremes.speed, std::sqrt(length * limits().acceleration), 1e-3);
}

TEST(StraightSegmentTest, GivenSegmentsWhenSampledEveryMillisecondThenSpeedAndAccelerationWithinLimits) {
  for (const double length : {0.5, 2.0, 2.6, 2.7, 10.0, 40.0}) {
    const StraightSegment segment(Vector3(1.0, 1.0, 1.0), 0.0, Vector3(1.0, 1.0, 1.0) + Vector3(1.0, -2.0, 2.0) / 3.0 * length,
                                  0.0, limits());
    const Extremes extremes = sampleEvery1ms(segment);
    EXPECT_LE(extremes.speed, limits().speed + 1e-9) << "length " << length;
    EXPECT_LE(extremes.fd_speed, limits().speed + 1e-9) << "length " << length;
    EXPECT_LE(extremes.acceleration, limits().acceleration + 1e-9) << "length " << length;
    EXPECT_LE(extremes.fd_acceleration, limits().acceleration + 1e-9) << "length " << length;
    EXPECT_NEAR(extremes.acceleration, limits().acceleration, 1e-9) << "uses the whole acceleration";
  }
}

TEST(StraightSegmentTest, GivenSegmentWhenSampledThenPositionStaysOnTheLineAndProgresses) {
  const Vector3 start(-2.0, 0.0, 1.0);
  const Vector3 end(3.0, 4.0, 1.0);
  const StraightSegment segment(start, 0.0, end, 0.0, limits());
  const Vector3 direction = (end - start).normalized();
  double progress = 0.0;
  for (double t = 0.0; t <= segment.duration(); t += 0.01) {
    const Vector3 offset = segment.sample(t).position - start;
    EXPECT_NEAR((offset - offset.dot(direction) * direction).norm(), 0.0, 1e-12);
    EXPECT_GE(offset.dot(direction), progress - 1e-12);
    progress = offset.dot(direction);
  }
}

TEST(StraightSegmentTest, GivenYawAcrossPiWhenPlannedThenTurnsShortWayWithinYawRate) {
  const SegmentLimits segment_limits = limits();
  const StraightSegment segment(Vector3::Zero(), 170.0 * kDeg, Vector3::Zero(), -170.0 * kDeg, segment_limits);
  const double turn = 20.0 * kDeg;
  ASSERT_GT(segment.duration(), 0.0);
  // 20 degrees is less than yaw_rate^2 / yaw_acceleration, so a triangle in yaw.
  EXPECT_NEAR(segment.duration(), 2.0 * std::sqrt(turn / segment_limits.yaw_acceleration), 1e-12);
  const Extremes extremes = sampleEvery1ms(segment);
  EXPECT_NEAR(extremes.turned, turn, 1e-9);  // positive: through 180, not back through 0
  EXPECT_LE(extremes.fd_yaw_rate, segment_limits.yaw_rate + 1e-9);
  EXPECT_NEAR(std::abs(segment.sample(segment.duration() / 2.0).yaw), kPi, 1e-9);
  EXPECT_NEAR(segment.sample(segment.duration()).yaw, -170.0 * kDeg, 1e-12);
  EXPECT_EQ(segment.sample(segment.duration() / 2.0).position, Vector3::Zero());
}

TEST(StraightSegmentTest, GivenLargeTurnWithShortMoveWhenPlannedThenYawLimitsGovern) {
  const SegmentLimits segment_limits = limits();
  const StraightSegment segment(Vector3::Zero(), -1.5, Vector3(0.5, 0.0, 0.0), 1.5, segment_limits);
  // Yaw alone: trapezoid 3 rad / 0.6 + 0.6 / 0.6 = 6 s; the move alone would take 1.15 s.
  EXPECT_NEAR(segment.duration(), 3.0 / segment_limits.yaw_rate + segment_limits.yaw_rate / segment_limits.yaw_acceleration,
              1e-12);
  const Extremes extremes = sampleEvery1ms(segment);
  EXPECT_LE(extremes.fd_yaw_rate, segment_limits.yaw_rate + 1e-9);
  EXPECT_NEAR(extremes.fd_yaw_rate, segment_limits.yaw_rate, 1e-6);
  EXPECT_LE(extremes.speed, segment_limits.speed + 1e-9);
  EXPECT_NEAR(extremes.turned, 3.0, 1e-9);
}

TEST(StraightSegmentTest, GivenZeroLengthSegmentWhenPlannedThenZeroDurationAndEndPoint) {
  const Vector3 point(4.0, -3.0, 2.0);
  const StraightSegment segment(point, 0.7, point, 0.7, limits());
  EXPECT_EQ(segment.duration(), 0.0);
  for (const double t : {0.0, 1.0}) {
    const SegmentSample sample = segment.sample(t);
    EXPECT_EQ(sample.position, point);
    EXPECT_EQ(sample.velocity, Vector3::Zero());
    EXPECT_EQ(sample.acceleration, Vector3::Zero());
    EXPECT_NEAR(sample.yaw, 0.7, 1e-15);
  }
}

}  // namespace
}  // namespace bondline::flight
