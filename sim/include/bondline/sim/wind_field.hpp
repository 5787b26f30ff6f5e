#pragma once
// Uniform wind: a steady part plus gusts, each axis a first-order Gauss-Markov
// process with the configured standard deviation and correlation time.
#include "bondline/core/random.hpp"
#include "bondline/core/world_parameters.hpp"

namespace bondline::sim {

class WindField {
 public:
  WindField(const WindParameters& parameters, std::uint64_t seed);
  void update(double dt);
  Vector3 velocity() const { return parameters_.steady + gust_; }

 private:
  WindParameters parameters_;
  RandomStream random_;
  Vector3 gust_ = Vector3::Zero();
  // The step's decay and drive depend on dt only: kept for the last dt.
  double cached_dt_ = -1.0;
  double decay_ = 0.0;
  double drive_ = 0.0;
};

}  // namespace bondline::sim
