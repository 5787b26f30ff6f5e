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
  // A ziggurat on the engine's raw output: unlike std::normal_distribution,
  // the sequence is the same on every standard library.
  double gaussian(double standard_deviation);
  Vector3 gaussianVector(double standard_deviation);
  std::uint64_t nextRaw() { return engine_(); }

 private:
  double unitUniform();
  double standardNormal();

  static constexpr double kZigguratTail = 3.442619855899;  // r: where the ziggurat's base layer ends
  std::mt19937_64 engine_;
};

std::uint64_t deriveSeed(std::uint64_t seed, std::string_view stream_name);

}  // namespace bondline
