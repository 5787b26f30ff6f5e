#pragma once
// Time-optimal path parametrisation by reachability analysis (TOPP-RA, Pham &
// Pham 2018), the planner of the paper's section 5.2, for per-DoF velocity and
// acceleration limits along a CubicSplinePath.
//
// With u = s_ddot and x = s_dot^2 the limits are linear in (u, x):
//   velocity      |q'(s)| sqrt(x) <= v_max     ->  x <= (v_max / |q'(s)|)^2
//   acceleration  |q'(s) u + q''(s) x| <= a_max
// The path is cut into N gridpoints, uniform in s, and u is constant on each
// stage, so x_{i+1} = x_i + 2 delta u_i. Discretisation "interpolation": the
// acceleration limits of stage i hold at both of its ends, s_i and s_{i+1}
// (the latter with x_{i+1} written through x_i and u_i); velocity limits are
// upper bounds on x at each gridpoint.
//
// Backward pass: the controllable set K_i = [0, k_i] of each gridpoint, the
// x from which the end can still be reached, one exact two-variable LP per
// stage (stage_lp.hpp). Its lower end is exactly 0: standing still,
// (u, x) = (0, 0), satisfies every limit. Forward pass: from the start, the
// greatest u that keeps the next gridpoint controllable. The result is
// time-optimal on the grid: on every stage some limit, or the controllable set
// of the next gridpoint, stops u from being larger.
//
// Two departures from the textbook algorithm, both measured:
// - Limits between gridpoints. Gridpoint limits alone let a stage overshoot
//   in between, by up to 10 % at N = 100 on a path through ten waypoints. Each
//   stage's peaks are found in closed form (in_stage_limits.hpp) and, where
//   one exceeds its limit, a row at the peak's point joins that stage's LP,
//   which is solved again; a last excess of at most 1e-6 is removed by
//   stretching time (`slowdown`). The limits then hold everywhere along the
//   trajectory the sampler produces, for about twice the cost.
// - The ends. The spline is clamped, q' = 0 at s = 0 and 1, so every DoF is
//   at rest there whatever s_dot is: the path starts and ends with the
//   largest s_dot the accelerations allow (|q''| x <= a_max), not with
//   s_dot = 0, which would cost a slow stage at each end (4.5 / N of the
//   duration on a two-waypoint path).
//
// Nothing bounds s_dot but the limits: where the path does not move at all (a
// constant stretch, or DoFs without limits) x is +infinity and that stretch
// takes no time. DoFs with infinite limits impose nothing: that is how step
// DoFs (force, beta) and the carried roll and pitch are left out.
#include <Eigen/Core>
#include <vector>

#include "bondline/agents/planning/cubic_spline_path.hpp"
#include "bondline/agents/planning/planning_status.hpp"

namespace bondline::planning {

struct ToppraLimits {
  Eigen::VectorXd velocity;      // per path DoF, > 0; +infinity = not limited
  Eigen::VectorXd acceleration;  // per path DoF, > 0; +infinity = not limited
};

struct ToppraOptions {
  int gridpoints = 0;  // N, including both ends; 0 = defaultGridpoints(waypoints)
};

// max(100, 2 x waypoints), the reference's choice (docs/REFERENCE_PARAMETERS.md).
int defaultGridpoints(int waypoints);

struct ToppraSolution {
  std::vector<double> s;                   // the gridpoints, s_i = i / (N - 1)
  std::vector<double> x;                   // s_dot^2 at each gridpoint
  std::vector<double> controllable_upper;  // k_i of K_i = [0, k_i]
  double slowdown = 1.0;                   // >= 1: time stretch for what the in-stage rows left
  int gridpointCount() const { return static_cast<int>(s.size()); }
  double delta() const { return 1.0 / (static_cast<double>(s.size()) - 1.0); }
};

Result<ToppraSolution, PlanningCode> solveToppra(const CubicSplinePath& path, const ToppraLimits& limits,
                                                 const ToppraOptions& options = {});

}  // namespace bondline::planning
