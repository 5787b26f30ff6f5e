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
  // A compare, not `%`: an integer division per sample on the F/T path.
  next = next + 1 == length ? 0 : next + 1;
  if (count < length) ++count;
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
    double* const begin = sorted.data();
    double* const end = begin + window.count;
    const double value = sample[axis];
    // Where the new value goes among the samples held (after the equal ones).
    double* const place = std::upper_bound(begin, end, value);
    if (!full) {
      std::move_backward(place, end, end + 1);
      *place = value;
      continue;
    }
    // The oldest leaves as the new one comes in: one shift of the samples
    // between the two places, not a shift out and a shift back in. The same
    // double went into both copies, so lower_bound finds it exactly; the
    // result is element for element what removing, then inserting, gives.
    // (A walk of the hole instead of the second search and the shift costs
    // as much: the window's values trend, the two places are far apart.)
    double* const gone = std::lower_bound(begin, end, outgoing[axis]);
    if (place > gone) {
      // Without the leaving sample the new one goes one place further down.
      std::move(gone + 1, place, gone);
      *(place - 1) = value;
    } else {
      std::move_backward(place, gone, gone + 1);
      *place = value;
    }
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
    // The factor is recomputed only when dt changes (the same expression, so
    // the same bits): the stamps' differences repeat on about a third of the
    // samples at the F/T rate, an exp saved each time.
    if (dt != lag_dt_) {
      lag_dt_ = dt;
      lag_alpha_ = 1.0 - std::exp(-dt / lag_time_constant_);
    }
    lag_state_ += lag_alpha_ * (median_output - lag_state_);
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
