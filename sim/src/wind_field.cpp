#include "bondline/sim/wind_field.hpp"

#include <cmath>

namespace bondline::sim {

WindField::WindField(const WindParameters& parameters, std::uint64_t seed)
    : parameters_(parameters), random_(seed, "wind") {}

void WindField::update(double dt) {
  const double sigma = parameters_.gust_standard_deviation;
  if (sigma <= 0.0) return;
  const double decay = std::exp(-dt / parameters_.gust_time_constant);
  const double drive = sigma * std::sqrt(1.0 - decay * decay);
  gust_ = decay * gust_ + random_.gaussianVector(drive);
}

}  // namespace bondline::sim
