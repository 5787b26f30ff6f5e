#pragma once
// The geometric path of the planner: one cubic spline per DoF through n >= 2
// waypoints, all sharing the path parameter s in [0, 1] with uniform knots
// s_i = i / (n - 1). The spline is clamped, dq/ds = 0 at both ends, so the
// vehicle starts and stops on the path at rest whatever the time scaling does.
//
// Knots are uniform in s rather than spaced by chord length: a waypoint list
// mixes metres, radians, newtons and beta, for which no distance is meaningful,
// and uniform knots make repeated waypoints (zero-length segments) harmless
// instead of a division by zero.
//
// Stored in Hermite form (value and slope at each knot), and evaluated in the
// Hermite basis, so that q and dq/ds at the knots, in particular dq/ds = 0 at
// s = 0 and s = 1, come out exactly rather than up to round-off: the planner
// treats an exact zero slope as "this DoF imposes no velocity limit here".
#include <Eigen/Core>
#include <vector>

#include "bondline/agents/planning/planning_status.hpp"

namespace bondline::planning {

class CubicSplinePath {
 public:
  CubicSplinePath() = default;  // no DoFs, no waypoints

  // waypoints: one row per waypoint, one column per DoF. Needs at least two
  // rows, one column and finite values.
  static Result<CubicSplinePath, PlanningCode> fromWaypoints(const Eigen::MatrixXd& waypoints);

  int dofCount() const { return dofs_; }
  int waypointCount() const { return waypoints_; }
  double knot(int index) const { return static_cast<double>(index) / (waypoints_ - 1); }
  double waypoint(int index, int dof) const { return values_[index * dofs_ + dof]; }

  // q(s), dq/ds and d2q/ds2 for every DoF at s (clamped into [0, 1]). Each
  // pointer is null or points at dofCount() doubles; nothing is allocated, the
  // planner calls this in its inner loops.
  void evaluate(double s, double* position, double* first, double* second) const;

  // The segment [knot(k), knot(k + 1)] that evaluate() uses for s, and d3q/ds3
  // for every DoF on it (constant there: the spline is cubic).
  int segmentAt(double s) const;
  void thirdDerivative(int segment, double* third) const;

  Eigen::VectorXd position(double s) const;
  Eigen::VectorXd firstDerivative(double s) const;
  Eigen::VectorXd secondDerivative(double s) const;

 private:
  int dofs_ = 0;
  int waypoints_ = 0;
  std::vector<double> values_;  // row-major: waypoint-major, DoFs contiguous
  std::vector<double> slopes_;  // dq/ds at the knots, same layout
};

}  // namespace bondline::planning
