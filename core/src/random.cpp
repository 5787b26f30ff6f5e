#include "bondline/core/random.hpp"

#include <array>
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
  return standardNormal() * standard_deviation;
}

// Marsaglia and Tsang's ziggurat (2000) with 128 layers: almost every draw is
// one table look-up and one multiply, where the polar method needs a logarithm
// and a square root; sensor noise draws millions per simulated minute. The
// layer index and the 32-bit abscissa come from disjoint bits of one 64-bit
// draw, which avoids the original RNOR's correlation between the two.
double RandomStream::standardNormal() {
  struct Tables {
    std::array<std::uint32_t, 128> k{};
    std::array<double, 128> w{};
    std::array<double, 128> f{};
    Tables() {
      constexpr double m = 2147483648.0;  // 2^31
      double d = kZigguratTail;
      double t = d;
      const double v = 9.91256303526217e-3;  // area of each layer
      const double q = v / std::exp(-0.5 * d * d);
      k[0] = static_cast<std::uint32_t>((d / q) * m);
      k[1] = 0;
      w[0] = q / m;
      w[127] = d / m;
      f[0] = 1.0;
      f[127] = std::exp(-0.5 * d * d);
      for (int i = 126; i >= 1; --i) {
        d = std::sqrt(-2.0 * std::log(v / d + std::exp(-0.5 * d * d)));
        k[static_cast<std::size_t>(i) + 1] = static_cast<std::uint32_t>((d / t) * m);
        t = d;
        f[static_cast<std::size_t>(i)] = std::exp(-0.5 * d * d);
        w[static_cast<std::size_t>(i)] = d / m;
      }
    }
  };
  static const Tables tables;
  for (;;) {
    const std::uint64_t bits = engine_();
    const std::size_t layer = static_cast<std::size_t>(bits & 127u);
    const auto abscissa = static_cast<std::int32_t>(static_cast<std::uint32_t>(bits >> 32));
    const double x = abscissa * tables.w[layer];
    const std::uint32_t magnitude =
        abscissa < 0 ? static_cast<std::uint32_t>(-(static_cast<std::int64_t>(abscissa))) : static_cast<std::uint32_t>(abscissa);
    if (magnitude < tables.k[layer]) return x;
    if (layer == 0) {
      // The tail beyond r, by Marsaglia's exponential rejection.
      double tail = 0.0;
      double y = 0.0;
      do {
        tail = -std::log(1.0 - unitUniform()) / kZigguratTail;
        y = -std::log(1.0 - unitUniform());
      } while (y + y < tail * tail);
      return abscissa > 0 ? kZigguratTail + tail : -kZigguratTail - tail;
    }
    if (tables.f[layer] + unitUniform() * (tables.f[layer - 1] - tables.f[layer]) < std::exp(-0.5 * x * x)) return x;
  }
}

Vector3 RandomStream::gaussianVector(double standard_deviation) {
  const double x = gaussian(standard_deviation);
  const double y = gaussian(standard_deviation);
  const double z = gaussian(standard_deviation);
  return Vector3(x, y, z);
}

}  // namespace bondline
