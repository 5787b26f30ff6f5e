#include "bondline/agents/control/force_measurement_chain.hpp"

#include <algorithm>
#include <cmath>

namespace bondline::control {
namespace {

constexpr double kMinQuaternionNorm = 1e-9;

}  // namespace

template <int Capacity>
void ForceMeasurementChain::SampleWindow<Capacity>::push(const Vector3& sample) {
  samples[static_cast<std::size_t>(next)] = sample;
  next = (next + 1) % length;
  count = std::min(count + 1, length);
}

ForceMeasurementChain::ForceMeasurementChain(const ForceFilterParameters& parameters)
    : lag_time_constant_(parameters.lag_time_constant) {
  median_window_.length = std::clamp(parameters.median_window, 1, kMaxMedianWindow);
  average_window_.length = std::clamp(parameters.moving_average_window, 1, kMaxAverageWindow);
}

void ForceMeasurementChain::pushMedianSample(const Vector3& sample) {
  SampleWindow<kMaxMedianWindow>& window = median_window_;
  const bool full = window.count == window.length;
  const Vector3 outgoing = window.samples[static_cast<std::size_t>(window.next)];
  for (int axis = 0; axis < 3; ++axis) {
    std::array<double, kMaxMedianWindow>& sorted = sorted_[static_cast<std::size_t>(axis)];
    const auto begin = sorted.begin();
    auto end = begin + window.count;
    if (full) {
      // The same double went into both copies: it is found exactly.
      const auto gone = std::lower_bound(begin, end, outgoing[axis]);
      std::move(gone + 1, end, gone);
      --end;
    }
    const auto place = std::upper_bound(begin, end, sample[axis]);
    std::move_backward(place, end, end + 1);
    *place = sample[axis];
  }
  window.push(sample);
}

Vector3 ForceMeasurementChain::median() const {
  const int count = median_window_.count;
  Vector3 result;
  for (int axis = 0; axis < 3; ++axis) {
    const std::array<double, kMaxMedianWindow>& sorted = sorted_[static_cast<std::size_t>(axis)];
    const std::size_t middle = static_cast<std::size_t>(count / 2);
    // An even count has no middle sample: average the two around the middle.
    result[axis] = count % 2 == 1 ? sorted[middle] : 0.5 * (sorted[middle] + sorted[middle - 1]);
  }
  return result;
}

Vector3 ForceMeasurementChain::average() const {
  // Summed afresh each time (at most 64 samples) so no running-sum drift builds up over hours.
  Vector3 sum = Vector3::Zero();
  for (std::size_t i = 0; i < static_cast<std::size_t>(average_window_.count); ++i) {
    sum += average_window_.samples[i];
  }
  return sum / average_window_.count;
}

Result<FilteredForce, ControlCode> ForceMeasurementChain::update(const Vector3& force_tool, const Quaternion& tool_orientation,
                                                                 double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) return {failure(ControlCode::non_positive_dt), latest_};
  const double norm = tool_orientation.norm();
  if (!force_tool.allFinite() || !std::isfinite(norm) || norm < kMinQuaternionNorm) {
    return {failure(ControlCode::non_finite_input), latest_};
  }

  pushMedianSample(force_tool - offset_);
  const Vector3 median_output = median();
  if (!has_sample_ || !(lag_time_constant_ > 0.0)) {
    lag_state_ = median_output;  // start on the first value, not from zero
  } else {
    // Exact discretisation of the first-order lag for a sample held over dt.
    const double alpha = 1.0 - std::exp(-dt / lag_time_constant_);
    lag_state_ += alpha * (median_output - lag_state_);
  }
  has_sample_ = true;
  average_window_.push(lag_state_);

  latest_.tool = average();
  last_orientation_ = tool_orientation.normalized();
  latest_.world = last_orientation_ * latest_.tool;
  return latest_;
}

bool ForceMeasurementChain::zero() {
  if (!has_sample_) return false;
  // The filter stages keep their history, shifted by the new offset: the
  // output continues from zero, filtered. Restarting them instead passes the
  // next raw samples straight through, and a sensor that vibrates with the
  // airframe then reads a fraction of a newton at once (a false contact).
  const Vector3 shift = latest_.tool;
  offset_ += shift;
  for (int i = 0; i < median_window_.count; ++i) median_window_.samples[static_cast<std::size_t>(i)] -= shift;
  // Rounding is monotone: the shifted values keep their order, and equal the
  // window's shifted samples bit for bit.
  for (int axis = 0; axis < 3; ++axis) {
    for (int i = 0; i < median_window_.count; ++i) {
      sorted_[static_cast<std::size_t>(axis)][static_cast<std::size_t>(i)] -= shift[axis];
    }
  }
  for (int i = 0; i < average_window_.count; ++i) average_window_.samples[static_cast<std::size_t>(i)] -= shift;
  lag_state_ -= shift;
  latest_.tool = average();
  latest_.world = last_orientation_ * latest_.tool;
  return true;
}

void ForceMeasurementChain::reset() {
  median_window_.clear();
  average_window_.clear();
  lag_state_.setZero();
  has_sample_ = false;
  latest_ = FilteredForce{};
}

}  // namespace bondline::control
