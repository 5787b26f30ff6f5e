#include "bondline/core/random.hpp"

#include <cmath>

namespace bondline {
namespace {

std::uint64_t splitMix64(std::uint64_t value) {
  value += 0x9E3779B97F4A7C15ull;
  value = (value ^ (value >> 30)) * 0xBF58476D1CE4E5B9ull;
  value = (value ^ (value >> 27)) * 0x94D049BB133111EBull;
  return value ^ (value >> 31);
}

}  // namespace

std::uint64_t deriveSeed(std::uint64_t seed, std::string_view stream_name) {
  std::uint64_t hash = 0xCBF29CE484222325ull;  // FNV-1a
  for (const char character : stream_name) {
    hash ^= static_cast<unsigned char>(character);
    hash *= 0x100000001B3ull;
  }
  return splitMix64(seed ^ splitMix64(hash));
}

RandomStream::RandomStream(std::uint64_t seed, std::string_view stream_name)
    : engine_(deriveSeed(seed, stream_name)) {}

double RandomStream::unitUniform() {
  // 53 random bits into [0, 1).
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

double RandomStream::uniform(double low, double high) { return low + (high - low) * unitUniform(); }

double RandomStream::gaussian(double standard_deviation) {
  if (standard_deviation == 0.0) return 0.0;
  if (has_spare_) {
    has_spare_ = false;
    return spare_ * standard_deviation;
  }
  double u = 0.0;
  double v = 0.0;
  double s = 0.0;
  do {
    u = 2.0 * unitUniform() - 1.0;
    v = 2.0 * unitUniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double factor = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * factor;
  has_spare_ = true;
  return u * factor * standard_deviation;
}

Vector3 RandomStream::gaussianVector(double standard_deviation) {
  const double x = gaussian(standard_deviation);
  const double y = gaussian(standard_deviation);
  const double z = gaussian(standard_deviation);
  return Vector3(x, y, z);
}

}  // namespace bondline
