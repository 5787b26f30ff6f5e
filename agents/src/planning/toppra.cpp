#include "bondline/agents/planning/toppra.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "bondline/agents/planning/stage_lp.hpp"
#include "in_stage_limits.hpp"

namespace bondline::planning {
namespace {

using detail::InStagePeak;
using detail::WorstRatios;

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kMaxGridpoints = 10'000'000;

// The forward pass solves each stage again for u at the x it arrived with.
// That x is the backward pass's optimum, on the boundary of the stage's
// feasible set, and in floating point it can sit outside it by a few ulp: the
// interval of admissible u then comes out empty by ~1e-16 relative. Gaps up to
// this relative size are taken as round-off and u is the interval's upper end;
// larger gaps are real infeasibility and reported. It matters most on the
// first stage, where the path starts on a clamped end (q' = 0, large q'') and
// the rows are at their worst conditioned.
constexpr double kRoundOffTolerance = 1e-9;

// A peak inside a stage above 1 + kPeakTolerance gets a row of its own at its
// point and the stage is solved again: in the forward pass (x fixed) the new
// peak is closer by the square of the excess; in the backward pass (x and u
// free) a peak between two rows moves half-way, so the excess falls fourfold
// per round. The rounds are capped; what is left above the limits at the end
// goes by slowing the trajectory down (solveToppra).
constexpr double kPeakTolerance = 1e-6;
constexpr int kMaxPeakRounds = 12;

// Adds |alpha u + beta x| <= 1: as two u lines, or, without a u term, as a
// bound on x. A row with neither term imposes nothing (a DoF that does not move here).
template <class Push>
void addAccelerationRow(double alpha, double beta, Push&& push, double& x_upper) {
  if (alpha != 0.0) {
    const double half_width = 1.0 / std::fabs(alpha);
    push(StageRow{-beta / alpha, -half_width, half_width});
  } else if (beta != 0.0) {
    x_upper = std::min(x_upper, 1.0 / std::fabs(beta));
  }
}

// The largest x at an end of the path (s = 0 or 1) that leaves every DoF at
// rest: q_dot = q' s_dot = 0 needs s_dot = 0 unless q' = 0 for every DoF,
// which the clamped spline guarantees exactly. Then s_dot is free at the end
// and only the acceleration it causes, |q'' x| <= a_max, bounds it. Starting
// and ending at s_dot = 0 instead would cost a stage at each end crawling
// out of rest: about 4.5 / N of the duration for a two-waypoint path.
double restingEndUpper(const CubicSplinePath& path, const ToppraLimits& limits, double s) {
  const Eigen::VectorXd first = path.firstDerivative(s);
  const Eigen::VectorXd second = path.secondDerivative(s);
  if (first.cwiseAbs().maxCoeff() != 0.0) return 0.0;
  double upper = kInfinity;
  for (int j = 0; j < path.dofCount(); ++j) {
    if (second[j] != 0.0) upper = std::min(upper, limits.acceleration[j] / std::fabs(second[j]));
  }
  return upper;
}

std::string where(const std::vector<double>& s, int i) {
  return std::to_string(i) + " (s = " + std::to_string(s[static_cast<std::size_t>(i)]) + ")";
}

// Everything one solve needs besides its result.
struct Workspace {
  const CubicSplinePath& path;
  const ToppraLimits& limits;
  const std::vector<double>& s;  // the gridpoints
  std::size_t dofs = 0;
  std::vector<int> limited;  // DoFs with any finite limit

  // The rows of every stage from the gridpoints, computed once per solve.
  std::vector<StageRow> rows;   // all stages, back to back
  std::vector<int> first_row;   // stage i owns rows [first_row[i], first_row[i + 1])
  std::vector<double> x_upper;  // velocity limits at s_i, rows without a u term, peaks
  // The velocity limit at s_i alone, and the largest u it allows with x on it (testAcceleration).
  std::vector<double> velocity_bound;
  std::vector<double> velocity_u_limit;
  std::vector<double> first;   // dq/ds at every gridpoint, gridpoint-major
  std::vector<double> second;  // d2q/ds2, same layout

  // Rows added for peaks, each stage's contiguous in one arena: a stage that
  // gets more rows later is first moved to the arena's end.
  std::vector<StageRow> added;
  std::vector<std::size_t> added_begin;
  std::vector<std::size_t> added_end;

  // The backward pass's last accepted check per stage, reused by the forward
  // pass when it takes the stage the same way (it follows the boundary of
  // the controllable sets wherever it brakes or cruises).
  std::vector<double> checked_x0;
  std::vector<double> checked_x1;
  std::vector<WorstRatios> checked_worst;

  detail::InStageLimits in_stage;
  std::vector<InStagePeak> peaks;
  WorstRatios last_worst;
  std::vector<double> scratch_first;
  std::vector<double> scratch_second;

  Workspace(const CubicSplinePath& path, const ToppraLimits& limits, const std::vector<double>& s);
  void buildStages();
  StageRows stageRows(std::size_t stage) const {
    const auto begin = static_cast<std::size_t>(first_row[stage]);
    const auto end = static_cast<std::size_t>(first_row[stage + 1]);
    return {{rows.data() + begin, end - begin},
            {added.data() + added_begin[stage], added_end[stage] - added_begin[stage]}};
  }
  void pushAdded(std::size_t stage, const StageRow& row);
  double testAcceleration(std::size_t stage, double x, const Interval& u) const;
  bool addPeakRows(std::size_t stage, double x0, double x1, bool add = true);
  int backward(std::vector<double>& k);
  int forward(const std::vector<double>& k, std::vector<double>& x, WorstRatios& worst);
};

Workspace::Workspace(const CubicSplinePath& spline, const ToppraLimits& given, const std::vector<double>& grid)
    : path(spline),
      limits(given),
      s(grid),
      dofs(static_cast<std::size_t>(spline.dofCount())),
      added_begin(grid.size() - 1, 0),
      added_end(grid.size() - 1, 0),
      checked_x0(grid.size() - 1, kNaN),
      checked_x1(grid.size() - 1, kNaN),
      checked_worst(grid.size() - 1),
      scratch_first(dofs),
      scratch_second(dofs) {
  for (int j = 0; j < path.dofCount(); ++j) {
    if (std::isfinite(limits.velocity[j]) || std::isfinite(limits.acceleration[j])) limited.push_back(j);
  }
  in_stage.reset(path, limits);
  buildStages();
}

// Interpolation discretisation: each stage's acceleration limits at s_i, and
// at s_{i+1} through x_{i+1} = x + 2 delta u; velocity limits at s_i (those
// at s_{i+1} belong to the next stage and reach this one through K_{i+1}).
void Workspace::buildStages() {
  const std::vector<double>& grid = s;
  const std::size_t stages = grid.size() - 1;
  first.resize(grid.size() * dofs);
  second.resize(grid.size() * dofs);
  for (std::size_t i = 0; i < grid.size(); ++i) path.evaluate(grid[i], nullptr, &first[i * dofs], &second[i * dofs]);
  rows.reserve(2 * limited.size() * stages);
  x_upper.assign(stages, kInfinity);
  velocity_bound.assign(stages, kInfinity);
  velocity_u_limit.assign(stages, kInfinity);
  const auto push = [&](const StageRow& row) { rows.push_back(row); };
  for (std::size_t i = 0; i < stages; ++i) {
    first_row.push_back(static_cast<int>(rows.size()));
    const double two_delta = 2.0 * (grid[i + 1] - grid[i]);
    const double* first_here = &first[i * dofs];
    const double* second_here = &second[i * dofs];
    const double* first_next = first_here + dofs;
    const double* second_next = second_here + dofs;
    for (const int j : limited) {
      const auto dof = static_cast<std::size_t>(j);
      const double v_max = limits.velocity[j];
      if (std::isfinite(v_max) && first_here[dof] != 0.0) {
        const double bound = v_max / std::fabs(first_here[dof]);
        if (bound * bound < velocity_bound[i]) {
          velocity_bound[i] = bound * bound;
          // b(s) = (v_max / q')^2 has b' = -2 v_max^2 q'' / q'^3; u <= b' / 2.
          const double q1 = first_here[dof];
          velocity_u_limit[i] = -v_max * v_max * second_here[dof] / (q1 * q1 * q1);
        }
      }
      const double a_max = limits.acceleration[j];
      if (!std::isfinite(a_max)) continue;
      const double inverse = 1.0 / a_max;
      addAccelerationRow(first_here[dof] * inverse, second_here[dof] * inverse, push, x_upper[i]);
      addAccelerationRow((first_next[dof] + two_delta * second_next[dof]) * inverse, second_next[dof] * inverse, push,
                         x_upper[i]);
    }
    x_upper[i] = std::min(x_upper[i], velocity_bound[i]);
  }
  first_row.push_back(static_cast<int>(rows.size()));
}

void Workspace::pushAdded(std::size_t stage, const StageRow& row) {
  if (added_end[stage] != added.size()) {
    const std::size_t begin = added.size();
    for (std::size_t r = added_begin[stage]; r < added_end[stage]; ++r) added.push_back(added[r]);
    added_begin[stage] = begin;
  }
  added.push_back(row);
  added_end[stage] = added.size();
}

// The largest admissible u at x, or the one to test. On the velocity limit
// at s_i, x = b(s_i) with b = (v_max / q')^2, the velocity inside the stage,
// x + 2 sigma u <= b(s_i + sigma), holds for small sigma only if
// 2 u <= b'(s_i). No row expresses that (it is the limit of rows at sigma -> 0,
// and peak rows would chase it, halving sigma each round), so it caps u here.
double Workspace::testAcceleration(std::size_t stage, double x, const Interval& u) const {
  if (x != velocity_bound[stage]) return u.upper;
  return std::max(u.lower, std::min(u.upper, velocity_u_limit[stage]));
}

// Finds the peaks of the stage traversed from x0 to x1 (the stage's worst
// ratios go to last_worst); when some exceed the tolerance, adds a row for
// each (if `add`) and returns true. A peak at sigma = s - s_i sees
// x + 2 sigma u: acceleration |(q' + 2 sigma q'') u + q'' x| <= a_max,
// velocity x + 2 sigma u <= (v_max / q')^2.
bool Workspace::addPeakRows(std::size_t stage, double x0, double x1, bool add) {
  const std::vector<double>& grid = s;
  peaks.clear();
  last_worst = in_stage.findPeaks(static_cast<int>(stage), grid[stage], grid[stage + 1], x0, x1, &first[stage * dofs],
                                  &second[stage * dofs], 1.0 + kPeakTolerance, peaks);
  if (peaks.empty() || !add) return !peaks.empty();
  const auto push = [&](const StageRow& row) { pushAdded(stage, row); };
  for (const InStagePeak& peak : peaks) {
    path.evaluate(peak.s, nullptr, scratch_first.data(), scratch_second.data());
    const double sigma = peak.s - grid[stage];
    const double q1 = scratch_first[static_cast<std::size_t>(peak.dof)];
    const double q2 = scratch_second[static_cast<std::size_t>(peak.dof)];
    if (!peak.velocity) {
      const double a_max = limits.acceleration[peak.dof];
      addAccelerationRow((q1 + 2.0 * sigma * q2) / a_max, q2 / a_max, push, x_upper[stage]);
    } else if (q1 != 0.0) {
      const double bound = limits.velocity[peak.dof] / std::fabs(q1);
      if (sigma > 0.0) {
        push(StageRow{-1.0 / (2.0 * sigma), -kInfinity, bound * bound / (2.0 * sigma)});
      } else {
        x_upper[stage] = std::min(x_upper[stage], bound * bound);
      }
    }
  }
  return true;
}

// Controllable sets K_i = [0, k_i], from k.back(); returns the failing gridpoint or -1.
int Workspace::backward(std::vector<double>& k) {
  const std::vector<double>& grid = s;
  for (int i = static_cast<int>(grid.size()) - 2; i >= 0; --i) {
    const auto stage = static_cast<std::size_t>(i);
    const double two_delta = 2.0 * (grid[stage + 1] - grid[stage]);
    std::optional<double> x;
    for (int round = 0;; ++round) {
      x = maxControllableX(stageRows(stage), x_upper[stage], two_delta, k[stage + 1]);
      if (!x) return i;
      if (!std::isfinite(*x) || round == kMaxPeakRounds) break;
      // Check the optimum inside the stage: at a vertex u is unique; on a
      // limit without a u term (x_upper) the largest u that can hold is tested.
      const Interval interval = admissibleAcceleration(stageRows(stage), two_delta, k[stage + 1], *x);
      const double u = testAcceleration(stage, *x, interval);
      const double next = std::clamp(*x + two_delta * u, 0.0, k[stage + 1]);
      if (!std::isfinite(next)) break;
      if (!addPeakRows(stage, *x, next)) {
        checked_x0[stage] = *x;
        checked_x1[stage] = next;
        checked_worst[stage] = last_worst;
        break;
      }
    }
    k[stage] = *x;
  }
  return -1;
}

// Greedy from x[0]: on each stage the largest u that keeps the next
// gridpoint controllable and the limits inside the stage. Returns the
// failing stage or -1; `worst` gets the largest ratios above 1 anywhere.
int Workspace::forward(const std::vector<double>& k, std::vector<double>& x, WorstRatios& worst) {
  const std::vector<double>& grid = s;
  for (std::size_t stage = 0; stage + 1 < grid.size(); ++stage) {
    if (!std::isfinite(x[stage])) {
      // Only a stage that imposes nothing has an unbounded K_i: any next x is reachable.
      x[stage + 1] = k[stage + 1];
      continue;
    }
    const double two_delta = 2.0 * (grid[stage + 1] - grid[stage]);
    double next = 0.0;
    WorstRatios stage_worst;
    for (int round = 0;; ++round) {
      const Interval u = admissibleAcceleration(stageRows(stage), two_delta, k[stage + 1], x[stage]);
      const double scale = std::max({1.0, std::fabs(u.lower), std::fabs(u.upper)});
      if (u.lower - u.upper > kRoundOffTolerance * scale) {
        if (round == 0) return static_cast<int>(stage);
        break;  // the last peak row over-constrained: keep the previous u, its excess is in stage_worst
      }
      const double chosen = testAcceleration(stage, x[stage], u);
      next = std::isfinite(chosen) ? std::clamp(x[stage] + two_delta * chosen, 0.0, k[stage + 1]) : k[stage + 1];
      if (!std::isfinite(next)) {
        stage_worst = {};
        break;
      }
      if (x[stage] == checked_x0[stage] && next == checked_x1[stage]) {
        stage_worst = checked_worst[stage];
        break;
      }
      const bool more_rows = addPeakRows(stage, x[stage], next, round < kMaxPeakRounds);
      stage_worst = last_worst;
      if (!more_rows || round == kMaxPeakRounds) break;
    }
    x[stage + 1] = next;
    worst.velocity = std::max(worst.velocity, stage_worst.velocity);
    worst.acceleration = std::max(worst.acceleration, stage_worst.acceleration);
  }
  return -1;
}

}  // namespace

int defaultGridpoints(int waypoints) { return std::max(100, 2 * waypoints); }

Result<ToppraSolution, PlanningCode> solveToppra(const CubicSplinePath& path, const ToppraLimits& limits,
                                                 const ToppraOptions& options) {
  const int dofs = path.dofCount();
  if (dofs < 1 || path.waypointCount() < 2) return failure(PlanningCode::invalid_input, "empty path");
  if (limits.velocity.size() != dofs || limits.acceleration.size() != dofs) {
    return failure(PlanningCode::invalid_input, "limits for " + std::to_string(limits.velocity.size()) +
                                                    " and " + std::to_string(limits.acceleration.size()) +
                                                    " DoFs, the path has " + std::to_string(dofs));
  }
  for (int j = 0; j < dofs; ++j) {
    // +infinity is allowed (not limited); NaN fails the comparison.
    if (!(limits.velocity[j] > 0.0) || !(limits.acceleration[j] > 0.0)) {
      return failure(PlanningCode::invalid_input, "DoF " + std::to_string(j) +
                                                      ": limits must be > 0, got velocity " +
                                                      std::to_string(limits.velocity[j]) + ", acceleration " +
                                                      std::to_string(limits.acceleration[j]));
    }
  }
  const int gridpoints = options.gridpoints == 0 ? defaultGridpoints(path.waypointCount()) : options.gridpoints;
  // Two gridpoints leave one stage that must start and end at rest: no motion at all.
  if (gridpoints < 3 || gridpoints > kMaxGridpoints) {
    return failure(
        PlanningCode::invalid_input,
        "gridpoints must be in [3, " + std::to_string(kMaxGridpoints) + "], got " + std::to_string(gridpoints));
  }

  ToppraSolution solution;
  std::vector<double>& s = solution.s;
  s.resize(static_cast<std::size_t>(gridpoints));
  for (int i = 0; i < gridpoints; ++i) s[static_cast<std::size_t>(i)] = static_cast<double>(i) / (gridpoints - 1);
  std::vector<double>& k = solution.controllable_upper;
  std::vector<double>& x = solution.x;
  k.assign(s.size(), 0.0);
  x.assign(s.size(), 0.0);
  k.back() = restingEndUpper(path, limits, 1.0);

  Workspace workspace(path, limits, s);
  if (const int failed = workspace.backward(k); failed >= 0) {
    return failure(PlanningCode::infeasible, "no controllable velocity at gridpoint " + where(s, failed));
  }
  // From the fastest resting start that is controllable.
  x.front() = std::min(k.front(), restingEndUpper(path, limits, 0.0));
  WorstRatios worst;
  if (const int failed = workspace.forward(k, x, worst); failed >= 0) {
    return failure(PlanningCode::infeasible, "no admissible acceleration on stage " + where(s, failed));
  }
  // What the peak rounds left above the limits (at most kPeakTolerance, unless
  // a stage ran out of rounds) goes by slowing the whole trajectory down:
  // velocity scales with 1 / lambda, acceleration with 1 / lambda^2.
  const double slowdown_squared = std::max({1.0, worst.velocity * worst.velocity, worst.acceleration});
  if (slowdown_squared > 1.0) {
    for (double& value : x) value /= slowdown_squared;
    solution.slowdown = std::sqrt(slowdown_squared);
  }
  return solution;
}

}  // namespace bondline::planning
