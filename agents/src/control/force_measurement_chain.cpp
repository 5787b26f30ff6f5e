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

Vector3 ForceMeasurementChain::median() const {
  // Until the window is full, `count` samples sit in slots [0, count), so the
  // first `count` slots are always exactly the window's contents.
  const int count = median_window_.count;
  Vector3 result;
  std::array<double, kMaxMedianWindow> scratch;
  for (int axis = 0; axis < 3; ++axis) {
    for (std::size_t i = 0; i < static_cast<std::size_t>(count); ++i) scratch[i] = median_window_.samples[i][axis];
    const auto begin = scratch.begin();
    const auto upper = begin + count / 2;
    std::nth_element(begin, upper, begin + count);
    // An even count has no middle sample: average the two around the middle.
    result[axis] = count % 2 == 1 ? *upper : 0.5 * (*upper + *std::max_element(begin, upper));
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

StepResult<FilteredForce> ForceMeasurementChain::update(const Vector3& force_tool, const Quaternion& tool_orientation,
                                                        double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) return {ControlStatus::non_positive_dt, latest_};
  const double norm = tool_orientation.norm();
  if (!force_tool.allFinite() || !std::isfinite(norm) || norm < kMinQuaternionNorm) {
    return {ControlStatus::non_finite_input, latest_};
  }

  median_window_.push(force_tool - offset_);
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
  return {ControlStatus::ok, latest_};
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
