#pragma once
// The two-variable linear programs of one TOPP-RA stage, solved exactly.
//
// Variables: u = s_ddot (constant over the stage) and x = s_dot^2 at the
// stage's first gridpoint; the next gridpoint has x + 2 delta u. Every limit
// that involves u bounds it between two parallel lines in x:
//   slope * x + lower <= u <= slope * x + upper.
// An acceleration limit |alpha u + beta x| <= 1 (normalised), alpha != 0, has
// slope = -beta / alpha and lower = -upper = -1 / |alpha|; a velocity limit
// inside the stage, x + 2 sigma u <= c, is one-sided: slope = -1 / (2 sigma),
// upper = c / (2 sigma), lower = -infinity. Limits without a u term bound x
// alone and are folded into x_upper by the caller. The controllable set of the
// next gridpoint, [0, next_upper], adds -x / (2 delta) <= u <= (next_upper - x) / (2 delta).
//
// Feasible x form an interval [0, x*]: (u, x) = (0, 0) always satisfies every
// row, and the set is convex. x* is where the lower envelope of the u bounds,
// L(x) = max of lines (convex), meets the upper one, U(x) = min of lines
// (concave). g = L - U is convex and piecewise linear with g(0) <= 0, so
// Newton's method on g started right of x* walks left from piece to piece and
// lands exactly on the piece that crosses zero: finite, no tolerance, no
// iteration count to tune. No artificial bound is put on x or u: when g never
// becomes positive, x* is +infinity, and the caller gets exactly that.
#include <optional>
#include <span>

namespace bondline::planning {

struct StageRow {
  double slope = 0.0;
  double lower = 0.0;  // intercept of the lower line, may be -infinity
  double upper = 0.0;  // intercept of the upper line, >= lower, may be +infinity
};

// A stage's rows live in two places: the table built once from the gridpoints,
// and the rows added later for peaks inside the stage.
struct StageRows {
  std::span<const StageRow> table;
  std::span<const StageRow> added;
};

struct Interval {
  double lower = 0.0;
  double upper = 0.0;
  bool empty() const { return lower > upper; }
};

// The largest x in [0, x_upper] for which some u satisfies every row and
// brings the next gridpoint into [0, next_upper]; +infinity when no row bounds
// it. x_upper and next_upper may be +infinity; two_delta = 2 (s_{i+1} - s_i) > 0.
// Needs lower <= 0 <= upper on every row (standing still is allowed); nullopt
// when even x = 0 is infeasible (next_upper < 0: a broken caller).
std::optional<double> maxControllableX(const StageRows& rows, double x_upper, double two_delta, double next_upper);

// The u that satisfy every row and keep the next gridpoint in [0, next_upper],
// at a given finite x. Empty when none do.
Interval admissibleAcceleration(const StageRows& rows, double two_delta, double next_upper, double x);

}  // namespace bondline::planning
