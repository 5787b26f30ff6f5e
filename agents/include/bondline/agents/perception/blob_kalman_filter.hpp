#pragma once
// Smooths the blob's world position (paper eqs. 23-24): per axis a linear
// Kalman filter with a constant-velocity model, x = [position, velocity],
// F = [1 Ts; 0 1], H = [1 0], stepped at a fixed rate. Between measurements
// it keeps predicting (through dropouts of the detector, and after the
// tracker has let the blob go); after `reset_silence_s` without a measurement
// it forgets the blob, and the next measurement starts afresh.
//
// Process noise: white acceleration of spectral density q = acceleration_noise^2,
// Q = q [Ts^3/3 Ts^2/2; Ts^2/2 Ts]. All axes share F, Q and R and are measured
// together, so they share one 2x2 covariance. Time is an argument.
#include <optional>

#include "bondline/agents/perception/perception_status.hpp"
#include "bondline/core/frames.hpp"
#include "bondline/agents/perception/perception_parameters.hpp"

namespace bondline::perception {

struct BlobEstimate {
  bool valid = false;                  // false before the first measurement and after a reset
  Vector3 position = Vector3::Zero();  // m
  Vector3 velocity = Vector3::Zero();  // m/s
  double position_std = 0.0;           // m, per axis
  double time_s = 0.0;                 // time of the last prediction step
  double last_measurement_s = 0.0;
  double started_s = 0.0;              // the measurement that (re)started the filter
  int steps_since_measurement = 0;
};

class BlobKalmanFilter {
 public:
  explicit BlobKalmanFilter(const BlobKalmanParameters& parameters);

  // Predicts in steps of 1/rate_hz up to `time_s`, then corrects with the
  // measurement if there is one (applied at the last step not after it, at
  // most one step early). A non-finite time or measurement, or a time before
  // the filter's, is rejected and nothing changes.
  Result<BlobEstimate, PerceptionCode> update(double time_s, const std::optional<Vector3>& measurement);

  const BlobEstimate& estimate() const { return estimate_; }
  double stepSeconds() const { return step_s_; }
  void reset();

 private:
  void predictStep();

  BlobKalmanParameters parameters_;
  double step_s_;
  Eigen::Matrix2d covariance_ = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d transition_;
  Eigen::Matrix2d process_noise_;
  BlobEstimate estimate_;
};

}  // namespace bondline::perception
