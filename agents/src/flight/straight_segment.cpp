#include "bondline/agents/flight/straight_segment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bondline::flight {

StraightSegment::StraightSegment(const Vector3& start, double start_yaw, const Vector3& end, double end_yaw,
                                 const SegmentLimits& limits)
    : start_(start), displacement_(end - start), start_yaw_(start_yaw), yaw_change_(wrapAngle(end_yaw - start_yaw)) {
  const double length = displacement_.norm();
  const double turn = std::abs(yaw_change_);
  if (length < 1e-9 && turn < 1e-9) return;  // nothing to do: zero duration
  const double infinity = std::numeric_limits<double>::infinity();
  peak_rate_ = std::min(length > 1e-9 ? limits.speed / length : infinity, turn > 1e-9 ? limits.yaw_rate / turn : infinity);
  acceleration_ = std::min(length > 1e-9 ? limits.acceleration / length : infinity,
                           turn > 1e-9 ? limits.yaw_acceleration / turn : infinity);
  // Triangle when the cruise rate cannot be reached within half the progress.
  if (peak_rate_ * peak_rate_ / acceleration_ > 1.0) peak_rate_ = std::sqrt(acceleration_);
  ramp_time_ = peak_rate_ / acceleration_;
  const double cruise_time = (1.0 - peak_rate_ * ramp_time_) / peak_rate_;
  duration_ = 2.0 * ramp_time_ + std::max(0.0, cruise_time);
}

SegmentSample StraightSegment::sample(double t) const {
  double s = 1.0;
  double s_rate = 0.0;
  double s_acceleration = 0.0;
  if (duration_ <= 0.0 || t >= duration_) {
    s = 1.0;
  } else if (t <= 0.0) {
    s = 0.0;
  } else if (t < ramp_time_) {
    s = 0.5 * acceleration_ * t * t;
    s_rate = acceleration_ * t;
    s_acceleration = acceleration_;
  } else if (t <= duration_ - ramp_time_) {
    s = 0.5 * acceleration_ * ramp_time_ * ramp_time_ + peak_rate_ * (t - ramp_time_);
    s_rate = peak_rate_;
  } else {
    const double remaining = duration_ - t;
    s = 1.0 - 0.5 * acceleration_ * remaining * remaining;
    s_rate = acceleration_ * remaining;
    s_acceleration = -acceleration_;
  }
  SegmentSample sample;
  sample.position = start_ + s * displacement_;
  sample.velocity = s_rate * displacement_;
  sample.acceleration = s_acceleration * displacement_;
  sample.yaw = wrapAngle(start_yaw_ + s * yaw_change_);
  return sample;
}

}  // namespace bondline::flight
