#include "in_stage_limits.hpp"

#include <algorithm>
#include <cmath>

namespace bondline::planning::detail {
namespace {

// Roots of c0 + c1 t + c2 t^2 in (0, length), written into roots; returns how many.
int rootsInside(double c0, double c1, double c2, double length, double roots[2]) {
  int count = 0;
  const auto keep = [&](double t) {
    if (t > 0.0 && t < length) roots[count++] = t;
  };
  if (c2 == 0.0) {
    if (c1 != 0.0) keep(-c0 / c1);
    return count;
  }
  const double discriminant = c1 * c1 - 4.0 * c2 * c0;
  if (discriminant < 0.0) return 0;
  // The stable pair: no cancellation between -c1 and the square root.
  const double q = -0.5 * (c1 + std::copysign(std::sqrt(discriminant), c1));
  if (q != 0.0) keep(c0 / q);
  keep(q / c2);
  return count;
}

}  // namespace

void InStageLimits::reset(const CubicSplinePath& path, const ToppraLimits& limits) {
  path_ = &path;
  const auto dofs = static_cast<std::size_t>(path.dofCount());
  first_.resize(dofs);
  second_.resize(dofs);
  limited_.clear();
  inverse_velocity_squared_.clear();
  inverse_acceleration_.clear();
  for (int j = 0; j < path.dofCount(); ++j) {
    const double v_max = limits.velocity[j];
    const double a_max = limits.acceleration[j];
    if (!std::isfinite(v_max) && !std::isfinite(a_max)) continue;
    limited_.push_back(j);
    inverse_velocity_squared_.push_back(std::isfinite(v_max) ? 1.0 / (v_max * v_max) : 0.0);
    inverse_acceleration_.push_back(std::isfinite(a_max) ? 1.0 / a_max : 0.0);
  }
  const int segments = path.waypointCount() - 1;
  third_.resize(static_cast<std::size_t>(segments) * dofs);
  for (int k = 0; k < segments; ++k) path.thirdDerivative(k, &third_[static_cast<std::size_t>(k) * dofs]);
}

WorstRatios InStageLimits::findPeaks(int stage, double s0, double s1, double x0, double x1, const double* first,
                                     const double* second, double threshold, std::vector<InStagePeak>& peaks) {
  WorstRatios worst;
  const CubicSplinePath& path = *path_;
  const double u = (x1 - x0) / (2.0 * (s1 - s0));
  const int segments = path.waypointCount() - 1;
  double a = s0;
  int segment = path.segmentAt(s0);
  while (a < s1) {
    // The piece ends at the next knot or at the stage's end.
    double b = std::min(s1, path.knot(segment + 1));
    if (!(b > a) && segment + 1 < segments) b = std::min(s1, path.knot(++segment + 1));
    if (!(b > a)) break;
    if (a > s0) {  // a knot inside the stage: the derivatives there
      path.evaluate(a, nullptr, first_.data(), second_.data());
      first = first_.data();
      second = second_.data();
    }
    const double length = b - a;
    const double x_a = std::max(x0 + 2.0 * u * (a - s0), 0.0);
    const double x_bound = std::max(x_a, x_a + 2.0 * u * length);
    const double* third = &third_[static_cast<std::size_t>(segment) * first_.size()];
    for (std::size_t k = 0; k < limited_.size(); ++k) {
      const auto j = static_cast<std::size_t>(limited_[k]);
      const double q1 = first[j];
      const double q2 = second[j];
      const double q3 = third[j];
      const double a0 = q1 * u + q2 * x_a;
      const double a1 = 3.0 * q2 * u + q3 * x_a;
      const double a2 = 2.5 * q3 * u;
      // Most DoFs are far from their limits on most stages: bounds from the
      // Taylor coefficients, without division or root, rule those out.
      const double inverse_a = inverse_acceleration_[k];
      if ((std::fabs(a0) + length * (std::fabs(a1) + length * std::fabs(a2))) * inverse_a > 1.0) {
        const auto ratio = [&](double t) { return std::fabs(a0 + t * (a1 + t * a2)) * inverse_a; };
        double peak = ratio(0.0), where = 0.0;
        if (const double at_end = ratio(length); at_end > peak) peak = at_end, where = length;
        if (a2 != 0.0) {
          const double vertex = -a1 / (2.0 * a2);
          if (vertex > 0.0 && vertex < length && ratio(vertex) > peak) peak = ratio(vertex), where = vertex;
        }
        worst.acceleration = std::max(worst.acceleration, peak);
        if (peak > threshold) peaks.push_back({stage, static_cast<int>(j), false, std::min(a + where, s1), peak});
      }
      const double inverse_v = inverse_velocity_squared_[k];
      const double slope_bound = std::fabs(q1) + length * (std::fabs(q2) + 0.5 * length * std::fabs(q3));
      if (slope_bound * slope_bound * x_bound * inverse_v > 1.0) {
        // Squared ratios until the end: one square root per DoF, not per candidate.
        const auto ratio_squared = [&](double t) {
          const double slope = q1 + t * (q2 + 0.5 * t * q3);
          return slope * slope * std::max(x_a + 2.0 * u * t, 0.0) * inverse_v;
        };
        double peak = ratio_squared(0.0), where = 0.0;
        if (const double at_end = ratio_squared(length); at_end > peak) peak = at_end, where = length;
        double roots[2];
        const int count = rootsInside(a0, a1, a2, length, roots);
        for (int r = 0; r < count; ++r) {
          if (const double value = ratio_squared(roots[r]); value > peak) peak = value, where = roots[r];
        }
        peak = std::sqrt(peak);
        worst.velocity = std::max(worst.velocity, peak);
        if (peak > threshold) peaks.push_back({stage, static_cast<int>(j), true, std::min(a + where, s1), peak});
      }
    }
    a = b;
    ++segment;
  }
  return worst;
}

}  // namespace bondline::planning::detail
