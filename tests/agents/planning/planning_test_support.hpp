#pragma once
// Shared by the planning tests: seeded random paths and an independent check
// of the limits, evaluated from the spline rather than through the planner.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "bondline/agents/planning/cubic_spline_path.hpp"
#include "bondline/agents/planning/toppra.hpp"
#include "bondline/core/random.hpp"

namespace bondline::planning::testing {

struct RandomProblem {
  Eigen::MatrixXd waypoints;
  ToppraLimits limits;
};

// Waypoints of a few metres / radians, limits like the reference's (0.3-1).
inline RandomProblem randomProblem(RandomStream& random, int dofs, int waypoints) {
  RandomProblem problem;
  problem.waypoints.resize(waypoints, dofs);
  for (int i = 0; i < waypoints; ++i) {
    for (int j = 0; j < dofs; ++j) problem.waypoints(i, j) = random.uniform(-2.0, 2.0);
  }
  problem.limits.velocity.resize(dofs);
  problem.limits.acceleration.resize(dofs);
  for (int j = 0; j < dofs; ++j) {
    problem.limits.velocity[j] = random.uniform(0.3, 1.0);
    problem.limits.acceleration[j] = random.uniform(0.3, 1.0);
  }
  return problem;
}

inline CubicSplinePath splineOf(const Eigen::MatrixXd& waypoints) {
  return CubicSplinePath::fromWaypoints(waypoints).value();
}

// Largest |q'' x + q' u| / a_max over the limited DoFs at s, and |q'| sqrt(x) / v_max.
struct PointRatios {
  double velocity = 0.0;
  double acceleration = 0.0;
};

inline PointRatios ratiosAt(const CubicSplinePath& path, const ToppraLimits& limits, double s, double x, double u) {
  const Eigen::VectorXd first = path.firstDerivative(s);
  const Eigen::VectorXd second = path.secondDerivative(s);
  PointRatios ratios;
  for (int j = 0; j < path.dofCount(); ++j) {
    if (std::isfinite(limits.velocity[j])) {
      ratios.velocity = std::max(ratios.velocity, std::fabs(first[j]) * std::sqrt(x) / limits.velocity[j]);
    }
    if (std::isfinite(limits.acceleration[j])) {
      ratios.acceleration =
          std::max(ratios.acceleration, std::fabs(first[j] * u + second[j] * x) / limits.acceleration[j]);
    }
  }
  return ratios;
}

}  // namespace bondline::planning::testing
