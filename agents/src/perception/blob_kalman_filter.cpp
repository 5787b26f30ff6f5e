#include "bondline/agents/perception/blob_kalman_filter.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace bondline::perception {

BlobKalmanFilter::BlobKalmanFilter(const BlobKalmanParameters& parameters)
    : parameters_(parameters), step_s_(1.0 / (parameters.rate_hz > 0.0 ? parameters.rate_hz : 50.0)) {
  transition_ << 1.0, step_s_, 0.0, 1.0;
  const double density = parameters_.acceleration_noise * parameters_.acceleration_noise;
  process_noise_ << density * step_s_ * step_s_ * step_s_ / 3.0, density * step_s_ * step_s_ / 2.0,
      density * step_s_ * step_s_ / 2.0, density * step_s_;
}

void BlobKalmanFilter::reset() {
  estimate_ = BlobEstimate{};
  covariance_.setZero();
}

void BlobKalmanFilter::predictStep() {
  estimate_.position += step_s_ * estimate_.velocity;
  covariance_ = transition_ * covariance_ * transition_.transpose() + process_noise_;
  estimate_.time_s += step_s_;
  ++estimate_.steps_since_measurement;
}

Result<BlobEstimate, PerceptionCode> BlobKalmanFilter::update(double time_s, const std::optional<Vector3>& measurement) {
  if (!std::isfinite(time_s) || (measurement && !allFinite(*measurement))) {
    return failure(PerceptionCode::invalid_input, "non-finite time or measurement");
  }
  // Half a step of slack: a measurement stamped just before the last step
  // belongs to it.
  if (estimate_.valid && time_s < estimate_.time_s - 0.5 * step_s_) {
    return failure(PerceptionCode::invalid_input,
                   "time " + std::to_string(time_s) + " s is before the filter's " +
                       std::to_string(estimate_.time_s) + " s");
  }
  if (estimate_.valid && time_s - estimate_.last_measurement_s > parameters_.reset_silence_s) reset();
  if (!estimate_.valid) {
    if (measurement) {
      estimate_.valid = true;
      estimate_.position = *measurement;
      estimate_.velocity.setZero();
      estimate_.time_s = estimate_.last_measurement_s = estimate_.started_s = time_s;
      estimate_.steps_since_measurement = 0;
      covariance_ << parameters_.measurement_noise_m * parameters_.measurement_noise_m, 0.0, 0.0,
          parameters_.initial_velocity_std * parameters_.initial_velocity_std;
      estimate_.position_std = std::sqrt(covariance_(0, 0));
    }
    return estimate_;
  }
  // Whole steps only: the rate is the filter's, not the camera's.
  while (estimate_.time_s + step_s_ <= time_s + 1e-9 * step_s_) predictStep();
  if (measurement) {
    const double innovation_variance = covariance_(0, 0) + parameters_.measurement_noise_m * parameters_.measurement_noise_m;
    const Eigen::Vector2d gain = covariance_.col(0) / innovation_variance;
    const Vector3 innovation = *measurement - estimate_.position;
    estimate_.position += gain(0) * innovation;
    estimate_.velocity += gain(1) * innovation;
    // P - K H P, symmetrised against rounding.
    const Eigen::Matrix2d updated = covariance_ - gain * covariance_.row(0);
    covariance_ = 0.5 * (updated + updated.transpose());
    estimate_.last_measurement_s = time_s;
    estimate_.steps_since_measurement = 0;
  }
  estimate_.position_std = std::sqrt(std::max(covariance_(0, 0), 0.0));
  return estimate_;
}

}  // namespace bondline::perception
