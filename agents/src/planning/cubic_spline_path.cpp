#include "bondline/agents/planning/cubic_spline_path.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace bondline::planning {

Result<CubicSplinePath, PlanningCode> CubicSplinePath::fromWaypoints(const Eigen::MatrixXd& waypoints) {
  if (waypoints.rows() < 2) {
    return failure(PlanningCode::invalid_input,
                   "a path needs at least 2 waypoints, got " + std::to_string(waypoints.rows()));
  }
  if (waypoints.cols() < 1) return failure(PlanningCode::invalid_input, "a path needs at least 1 DoF");
  for (Eigen::Index row = 0; row < waypoints.rows(); ++row) {
    for (Eigen::Index col = 0; col < waypoints.cols(); ++col) {
      if (!std::isfinite(waypoints(row, col))) {
        return failure(PlanningCode::invalid_input,
                       "waypoint " + std::to_string(row) + ", DoF " + std::to_string(col) + " is not finite");
      }
    }
  }
  CubicSplinePath path;
  path.waypoints_ = static_cast<int>(waypoints.rows());
  path.dofs_ = static_cast<int>(waypoints.cols());
  const int n = path.waypoints_;
  const int m = path.dofs_;
  path.values_.resize(static_cast<std::size_t>(n * m));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) path.values_[static_cast<std::size_t>(i * m + j)] = waypoints(i, j);
  }
  // Slopes: m_0 = m_{n-1} = 0 (clamped) and, for the interior knots, C2
  // continuity m_{i-1} + 4 m_i + m_{i+1} = 3 (y_{i+1} - y_{i-1}) / h. The
  // system is strictly diagonally dominant, so the Thomas algorithm needs no
  // pivoting; one elimination serves every DoF.
  path.slopes_.assign(static_cast<std::size_t>(n * m), 0.0);
  if (n > 2) {
    const double inverse_h = static_cast<double>(n - 1);
    const int interior = n - 2;
    std::vector<double> upper(static_cast<std::size_t>(interior), 0.0);  // modified super-diagonal
    std::vector<double> rhs(static_cast<std::size_t>(interior * m), 0.0);
    double previous_upper = 0.0;
    for (int k = 0; k < interior; ++k) {
      const int i = k + 1;
      const double pivot = 4.0 - (k > 0 ? previous_upper : 0.0);
      upper[static_cast<std::size_t>(k)] = 1.0 / pivot;
      for (int j = 0; j < m; ++j) {
        const double d = 3.0 * inverse_h * (waypoints(i + 1, j) - waypoints(i - 1, j));
        const double carried = k > 0 ? rhs[static_cast<std::size_t>((k - 1) * m + j)] : 0.0;
        rhs[static_cast<std::size_t>(k * m + j)] = (d - carried) / pivot;
      }
      previous_upper = upper[static_cast<std::size_t>(k)];
    }
    for (int k = interior - 1; k >= 0; --k) {
      for (int j = 0; j < m; ++j) {
        const double next = k + 1 < interior ? path.slopes_[static_cast<std::size_t>((k + 2) * m + j)] : 0.0;
        path.slopes_[static_cast<std::size_t>((k + 1) * m + j)] =
            rhs[static_cast<std::size_t>(k * m + j)] - upper[static_cast<std::size_t>(k)] * next;
      }
    }
  }
  return path;
}

int CubicSplinePath::segmentAt(double s) const {
  const int segments = waypoints_ - 1;
  return std::min(static_cast<int>(std::clamp(s, 0.0, 1.0) * segments), segments - 1);
}

void CubicSplinePath::thirdDerivative(int segment, double* third) const {
  const double inverse_h = static_cast<double>(waypoints_ - 1);
  const double* y0 = &values_[static_cast<std::size_t>(segment * dofs_)];
  const double* m0 = &slopes_[static_cast<std::size_t>(segment * dofs_)];
  for (int j = 0; j < dofs_; ++j) {
    const double chord = (y0[j + dofs_] - y0[j]) * inverse_h;
    third[j] = (6.0 * (m0[j] + m0[j + dofs_]) - 12.0 * chord) * inverse_h * inverse_h;
  }
}

void CubicSplinePath::evaluate(double s, double* position, double* first, double* second) const {
  const int segments = waypoints_ - 1;
  const double scaled = std::clamp(s, 0.0, 1.0) * segments;
  const int k = std::min(static_cast<int>(scaled), segments - 1);
  const double t = scaled - k;  // in [0, 1] within segment k
  const double h = 1.0 / segments;
  const double inverse_h = static_cast<double>(segments);
  const double* y0 = &values_[static_cast<std::size_t>(k * dofs_)];
  const double* y1 = y0 + dofs_;
  const double* m0 = &slopes_[static_cast<std::size_t>(k * dofs_)];
  const double* m1 = m0 + dofs_;
  // Hermite basis and its derivatives; at t = 0 and t = 1 they are exactly 0
  // or 1. The position uses h00 = 1 - h01, so a DoF that does not move stays
  // exactly where it is.
  const double t2 = t * t;
  const double t3 = t2 * t;
  const double h10 = (t3 - 2.0 * t2 + t) * h;
  const double h01 = -2.0 * t3 + 3.0 * t2;
  const double h11 = (t3 - t2) * h;
  const double d_chord = 6.0 * t * (1.0 - t);  // times the chord slope (y1 - y0) / h
  const double d_m0 = 3.0 * t2 - 4.0 * t + 1.0;
  const double d_m1 = 3.0 * t2 - 2.0 * t;
  const double dd_chord = (6.0 - 12.0 * t) * inverse_h;
  const double dd_m0 = (6.0 * t - 4.0) * inverse_h;
  const double dd_m1 = (6.0 * t - 2.0) * inverse_h;
  for (int j = 0; j < dofs_; ++j) {
    const double chord = (y1[j] - y0[j]) * inverse_h;
    if (position) position[j] = y0[j] + h01 * (y1[j] - y0[j]) + h10 * m0[j] + h11 * m1[j];
    if (first) first[j] = d_chord * chord + d_m0 * m0[j] + d_m1 * m1[j];
    if (second) second[j] = dd_chord * chord + dd_m0 * m0[j] + dd_m1 * m1[j];
  }
}

Eigen::VectorXd CubicSplinePath::position(double s) const {
  Eigen::VectorXd result(dofs_);
  evaluate(s, result.data(), nullptr, nullptr);
  return result;
}

Eigen::VectorXd CubicSplinePath::firstDerivative(double s) const {
  Eigen::VectorXd result(dofs_);
  evaluate(s, nullptr, result.data(), nullptr);
  return result;
}

Eigen::VectorXd CubicSplinePath::secondDerivative(double s) const {
  Eigen::VectorXd result(dofs_);
  evaluate(s, nullptr, nullptr, result.data());
  return result;
}

}  // namespace bondline::planning
