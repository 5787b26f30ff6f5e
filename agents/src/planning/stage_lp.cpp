#include "bondline/agents/planning/stage_lp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bondline::planning {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// One envelope evaluated at x, with the line that is active just left of x:
// that line is the piece Newton's method follows next. Index -1 is the
// controllable-set line of the next gridpoint, -2 none.
struct Piece {
  double value = 0.0;
  double slope = 0.0;
  double intercept = 0.0;  // the line's value at x = 0
  int index = -1;
};

// Calls visit(row, index) for every row of the stage, in a fixed order.
template <class Visit>
void forEachRow(const StageRows& rows, Visit&& visit) {
  int index = 0;
  for (const StageRow& row : rows.table) visit(row, index++);
  for (const StageRow& row : rows.added) visit(row, index++);
}

Piece lowerEnvelope(const StageRows& rows, double two_delta, double x) {
  Piece piece{-x / two_delta, -1.0 / two_delta, 0.0, -1};
  forEachRow(rows, [&](const StageRow& row, int index) {
    const double value = row.slope * x + row.lower;  // -infinity for one-sided rows: never chosen
    // A max of lines: left of a tie the smaller slope is the larger.
    if (value > piece.value || (value == piece.value && row.slope < piece.slope)) {
      piece = {value, row.slope, row.lower, index};
    }
  });
  return piece;
}

Piece upperEnvelope(const StageRows& rows, double two_delta, double next_upper, double x) {
  Piece piece{kInfinity, 0.0, kInfinity, -2};
  if (std::isfinite(next_upper)) piece = {(next_upper - x) / two_delta, -1.0 / two_delta, next_upper / two_delta, -1};
  forEachRow(rows, [&](const StageRow& row, int index) {
    if (!std::isfinite(row.upper)) return;
    const double value = row.slope * x + row.upper;
    // A min of lines: left of a tie the larger slope is the smaller.
    if (value < piece.value || (value == piece.value && row.slope > piece.slope)) {
      piece = {value, row.slope, row.upper, index};
    }
  });
  return piece;
}

// Where g = L - U starts, seen from x = +infinity: the steepest lower line
// against the flattest upper one. Returns +infinity when g never turns
// positive (x is unbounded), else the root of that last piece (>= x*,
// because g lies above each of its pieces).
double rootOfLastPiece(const StageRows& rows, double two_delta, double next_upper) {
  double lower_slope = -1.0 / two_delta;
  double lower_intercept = 0.0;
  bool has_upper = std::isfinite(next_upper);
  double upper_slope = has_upper ? -1.0 / two_delta : 0.0;
  double upper_intercept = has_upper ? next_upper / two_delta : 0.0;
  forEachRow(rows, [&](const StageRow& row, int) {
    if (std::isfinite(row.lower) &&
        (row.slope > lower_slope || (row.slope == lower_slope && row.lower > lower_intercept))) {
      lower_slope = row.slope;
      lower_intercept = row.lower;
    }
    if (std::isfinite(row.upper) &&
        (!has_upper || row.slope < upper_slope || (row.slope == upper_slope && row.upper < upper_intercept))) {
      has_upper = true;
      upper_slope = row.slope;
      upper_intercept = row.upper;
    }
  });
  const double slope = lower_slope - upper_slope;
  // g is convex: a last slope <= 0 means g never increases, so g <= g(0) <= 0 everywhere.
  if (!has_upper || !(slope > 0.0)) return kInfinity;
  return (upper_intercept - lower_intercept) / slope;
}

}  // namespace

std::optional<double> maxControllableX(const StageRows& rows, double x_upper, double two_delta, double next_upper) {
  if (!(next_upper >= 0.0) || !(x_upper >= 0.0)) return std::nullopt;
  double x = x_upper;
  if (!std::isfinite(x)) {
    x = rootOfLastPiece(rows, two_delta, next_upper);
    if (!std::isfinite(x)) return kInfinity;
    x = std::max(x, 0.0);
  }
  int previous_lower = -3;
  int previous_upper = -3;
  // Each pass moves to a new piece of g, strictly left; there are at most
  // rows + 2 lines per envelope, so the bound below is never the exit.
  const std::size_t passes = 2 * (rows.table.size() + rows.added.size()) + 4;
  for (std::size_t pass = 0; pass < passes; ++pass) {
    const Piece lower = lowerEnvelope(rows, two_delta, x);
    const Piece upper = upperEnvelope(rows, two_delta, next_upper, x);
    const double gap = lower.value - upper.value;
    if (gap <= 0.0) return x;
    // x is already the root of this very pair of lines: what is left of the
    // gap is round-off (the forward pass tolerates it, see toppra.cpp).
    if (lower.index == previous_lower && upper.index == previous_upper) return x;
    const double slope = lower.slope - upper.slope;
    // g convex and g(0) <= 0 force a positive slope left of any x with
    // g(x) > 0; a non-positive one means the origin is infeasible, which only
    // a broken stage (next_upper < 0, rejected above) can be.
    if (!(slope > 0.0)) return std::nullopt;
    // The crossing of the two lines from their own coefficients, not as
    // x - gap / slope: from a far start (x_upper can be 1e3 times x*) that
    // difference cancels and leaves x* wrong in the 11th digit.
    const double next = std::max((upper.intercept - lower.intercept) / slope, 0.0);
    if (!(next < x)) return x;
    previous_lower = lower.index;
    previous_upper = upper.index;
    x = next;
  }
  return x;
}

Interval admissibleAcceleration(const StageRows& rows, double two_delta, double next_upper, double x) {
  Interval interval{-x / two_delta, std::isfinite(next_upper) ? (next_upper - x) / two_delta : kInfinity};
  forEachRow(rows, [&](const StageRow& row, int) {
    interval.lower = std::max(interval.lower, row.slope * x + row.lower);
    interval.upper = std::min(interval.upper, row.slope * x + row.upper);
  });
  return interval;
}

}  // namespace bondline::planning
