#include "bondline/sim/wind_field.hpp"

#include <cmath>

namespace bondline::sim {

WindField::WindField(const WindParameters& parameters, std::uint64_t seed)
    : parameters_(parameters), random_(seed, "wind") {}

void WindField::update(double dt) {
  const double sigma = parameters_.gust_standard_deviation;
  if (sigma <= 0.0) return;
  if (dt != cached_dt_) {
    cached_dt_ = dt;
    decay_ = std::exp(-dt / parameters_.gust_time_constant);
    drive_ = sigma * std::sqrt(1.0 - decay_ * decay_);
  }
  gust_ = decay_ * gust_ + random_.gaussianVector(drive_);
}

}  // namespace bondline::sim
