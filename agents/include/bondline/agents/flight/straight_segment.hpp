#pragma once
// A rest-to-rest straight move with a turn of heading: one trapezoidal profile
// of the progress s in [0, 1], scaled so that neither the speed and acceleration
// along the line nor the yaw rate and yaw acceleration exceed their limits.
#include "bondline/core/frames.hpp"

namespace bondline::flight {

struct SegmentLimits {
  double speed = 1.0;             // m/s
  double acceleration = 1.0;      // m/s^2
  double yaw_rate = 0.6;          // rad/s
  double yaw_acceleration = 0.6;  // rad/s^2
};

struct SegmentSample {
  Vector3 position = Vector3::Zero();
  Vector3 velocity = Vector3::Zero();
  Vector3 acceleration = Vector3::Zero();
  double yaw = 0.0;
};

class StraightSegment {
 public:
  StraightSegment(const Vector3& start, double start_yaw, const Vector3& end, double end_yaw,
                  const SegmentLimits& limits);
  double duration() const { return duration_; }
  SegmentSample sample(double time_since_start) const;

 private:
  Vector3 start_;
  Vector3 displacement_;
  double start_yaw_;
  double yaw_change_;
  double peak_rate_ = 0.0;   // of s, 1/s
  double acceleration_ = 0.0;  // of s, 1/s^2
  double ramp_time_ = 0.0;
  double duration_ = 0.0;
};

}  // namespace bondline::flight
