#pragma once
// Conditioning of the wrist force sensor, as in the paper's setup (1 kHz): per
// axis a median filter, which removes single-sample spikes (contact chatter,
// EMI) without smearing them into the average, then a first-order lag and a
// moving average against broadband noise. Filtering happens in the tool
// frame, where the sensor offset and noise live; the result is also rotated to
// the world frame with the latest tool orientation for the impedance loop.
// Storage is fixed-capacity: an update never allocates.
#include <array>

#include "bondline/agents/control/control_status.hpp"
#include "bondline/agents/contact/contact_parameters.hpp"

namespace bondline::control {

struct FilteredForce {
  Vector3 world = Vector3::Zero();  // N
  Vector3 tool = Vector3::Zero();   // N
};

class ForceMeasurementChain {
 public:
  static constexpr int kMaxMedianWindow = 63;
  static constexpr int kMaxAverageWindow = 64;

  // Windows outside [1, capacity] are clamped; lag_time_constant <= 0 disables the lag.
  explicit ForceMeasurementChain(const ForceFilterParameters& parameters);

  // force_tool: raw reading in the tool frame (N), offset not yet removed;
  // tool_orientation: rotates tool-frame vectors into the world frame (any
  // non-zero norm, it is normalised); dt: time since the previous sample (s).
  Result<FilteredForce, ControlCode> update(const Vector3& force_tool, const Quaternion& tool_orientation, double dt);

  // Takes the current filtered tool-frame reading as sensor offset (added to
  // any earlier one) and shifts the filter stages' history by it, so the
  // output continues from zero, still filtered: no decaying step, and no raw
  // sample passed through. False, and no change, before the first sample.
  bool zero();
  const Vector3& offset() const { return offset_; }  // N, tool frame

  // Forgets the filter history; the offset is a calibration and is kept.
  void reset();

  const FilteredForce& latest() const { return latest_; }
  // Both windows are full: the output is the filters' own, not a start-up
  // transient of the first few samples.
  bool warm() const {
    return median_window_.count == median_window_.length && average_window_.count == average_window_.length;
  }

 private:
  // The last `capacity` samples, oldest overwritten first.
  template <int Capacity>
  struct SampleWindow {
    std::array<Vector3, Capacity> samples{};
    int length = 0;  // configured window, <= Capacity
    int count = 0;   // samples held, <= length
    int next = 0;

    void push(const Vector3& sample);
    void clear() { count = next = 0; }
  };

  // The median window's samples per axis, kept in ascending order as they come
  // and go (a sample in, the oldest out: a shift of at most the window), so the
  // median is read off the middle instead of selected afresh per sample.
  void pushMedianSample(const Vector3& sample);
  std::array<std::array<double, kMaxMedianWindow>, 3> sorted_{};
  Vector3 median() const;
  Vector3 average() const;

  double lag_time_constant_;
  double lag_dt_ = 0.0;     // the dt `lag_alpha_` was computed for (0: none yet)
  double lag_alpha_ = 0.0;  // 1 - exp(-lag_dt_ / lag_time_constant_)
  SampleWindow<kMaxMedianWindow> median_window_;
  SampleWindow<kMaxAverageWindow> average_window_;
  Vector3 lag_state_ = Vector3::Zero();
  bool has_sample_ = false;
  Vector3 offset_ = Vector3::Zero();
  Quaternion last_orientation_ = Quaternion::Identity();
  FilteredForce latest_;
};

}  // namespace bondline::control
