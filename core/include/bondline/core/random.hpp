#pragma once
// Seeded random streams. There is no global generator: every consumer owns a
// stream derived from the scenario seed and a stable name, so adding a new
// consumer never changes the numbers an existing one draws, and a run replays.
#include <cstdint>
#include <random>
#include <string_view>

#include "bondline/core/frames.hpp"

namespace bondline {

class RandomStream {
 public:
  RandomStream(std::uint64_t seed, std::string_view stream_name);

  double uniform(double low, double high);
  // Marsaglia's polar method on the engine's raw output: unlike
  // std::normal_distribution, the sequence is the same on every standard library.
  double gaussian(double standard_deviation);
  Vector3 gaussianVector(double standard_deviation);
  std::uint64_t nextRaw() { return engine_(); }

 private:
  double unitUniform();

  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

std::uint64_t deriveSeed(std::uint64_t seed, std::string_view stream_name);

}  // namespace bondline
