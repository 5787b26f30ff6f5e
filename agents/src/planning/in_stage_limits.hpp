#pragma once
// TOPP-RA imposes the limits at the gridpoints; between them a stage follows
// the spline with u constant, and on a path that turns quickly (ten waypoints,
// a hundred gridpoints) velocity and acceleration overshoot their limits there
// by up to ~10 %. Both are known in closed form within a stage, so their
// peaks can be found exactly and added to the stage's LP as extra rows (see
// toppra.cpp). On a piece of the stage between knots, with tau measured from
// the piece's start a and X = x at a:
//   q'(tau) = q'_a + q''_a tau + q''' tau^2 / 2,   x(tau) = X + 2 u tau,
//   acceleration  a(tau) = A0 + A1 tau + A2 tau^2,
//     A0 = q'_a u + q''_a X,  A1 = 3 q''_a u + q''' X,  A2 = 5/2 q''' u,
//   velocity^2    V(tau) = q'(tau)^2 x(tau),  dV/ds = 2 q' a,
// so the acceleration peaks at the ends or at its vertex, and the velocity at
// the ends or where the acceleration is zero. The sampler follows exactly this
// model, so no sample can exceed a peak found here.
#include <vector>

#include "bondline/agents/planning/cubic_spline_path.hpp"
#include "bondline/agents/planning/toppra.hpp"

namespace bondline::planning::detail {

// The worst point of one limit of one DoF inside a stage.
struct InStagePeak {
  int stage = 0;
  int dof = 0;
  bool velocity = false;  // else acceleration
  double s = 0.0;         // where, in [s_i, s_{i+1}]
  double ratio = 0.0;     // |v| / v_max or |a| / a_max there
};

struct WorstRatios {
  double velocity = 0.0;
  double acceleration = 0.0;
};

class InStageLimits {
 public:
  // Keeps a pointer to the path until the next reset.
  void reset(const CubicSplinePath& path, const ToppraLimits& limits);

  // Appends the peaks above `threshold` (>= 1) of each limited DoF on stage
  // `stage` = [s0, s1], traversed with x going linearly from x0 to x1 (both
  // finite), and returns the stage's largest ratios, exact where they exceed
  // 1 (a DoF shown to stay within its limits does not count). first and
  // second: dq/ds and d2q/ds2 of every DoF at s0.
  WorstRatios findPeaks(int stage, double s0, double s1, double x0, double x1, const double* first,
                        const double* second, double threshold, std::vector<InStagePeak>& peaks);

 private:
  const CubicSplinePath* path_ = nullptr;
  std::vector<int> limited_;
  std::vector<double> inverse_velocity_squared_;  // per limited DoF, 0 when not limited
  std::vector<double> inverse_acceleration_;
  std::vector<double> third_;  // d3q/ds3, segment-major
  std::vector<double> first_;  // scratch, one per DoF
  std::vector<double> second_;
};

}  // namespace bondline::planning::detail
