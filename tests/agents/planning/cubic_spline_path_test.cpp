#include "bondline/agents/planning/cubic_spline_path.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "planning_test_support.hpp"

namespace bondline::planning {
namespace {

TEST(CubicSplinePathTest, GivenTwoWaypointsThenItIsTheClampedCubic) {
  Eigen::MatrixXd waypoints(2, 2);
  waypoints << 1.0, -2.0, 4.0, 0.5;
  const auto path = CubicSplinePath::fromWaypoints(waypoints);
  ASSERT_TRUE(path.ok()) << path.message();
  for (const double s : {0.0, 0.1, 0.37, 0.5, 0.9, 1.0}) {
    for (int j = 0; j < 2; ++j) {
      const double q0 = waypoints(0, j);
      const double d = waypoints(1, j) - q0;
      EXPECT_NEAR(path.value().position(s)[j], q0 + d * (3 * s * s - 2 * s * s * s), 1e-12) << "s " << s;
      EXPECT_NEAR(path.value().firstDerivative(s)[j], 6 * d * s * (1 - s), 1e-12) << "s " << s;
      EXPECT_NEAR(path.value().secondDerivative(s)[j], d * (6 - 12 * s), 1e-12) << "s " << s;
    }
  }
}

TEST(CubicSplinePathTest, GivenRandomWaypointsThenItInterpolatesThemIsClampedAndTwiceContinuous) {
  RandomStream random(41, "spline");
  for (int trial = 0; trial < 50; ++trial) {
    const int dofs = 1 + static_cast<int>(random.uniform(0.0, 13.0));
    const int count = 2 + static_cast<int>(random.uniform(0.0, 9.0));
    const auto problem = testing::randomProblem(random, dofs, count);
    const CubicSplinePath path = testing::splineOf(problem.waypoints);
    ASSERT_EQ(path.dofCount(), dofs);
    ASSERT_EQ(path.waypointCount(), count);
    // Exact zero slopes at the ends: the planner relies on exact zeros.
    EXPECT_EQ(path.firstDerivative(0.0).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(path.firstDerivative(1.0).cwiseAbs().maxCoeff(), 0.0);
    for (int i = 0; i < count; ++i) {
      const double s = path.knot(i);
      EXPECT_NEAR((path.position(s) - problem.waypoints.row(i).transpose()).cwiseAbs().maxCoeff(), 0.0, 1e-12);
      if (i == 0 || i + 1 == count) continue;
      // Either side of the knot, 1e-11 apart: q''' < 1e4 here, so a continuous
      // q'' moves by < 1e-6 (a jump would be of the order of the waypoints' spread).
      const double e = 1e-11;
      EXPECT_NEAR((path.firstDerivative(s - e) - path.firstDerivative(s + e)).cwiseAbs().maxCoeff(), 0.0, 1e-6);
      EXPECT_NEAR((path.secondDerivative(s - e) - path.secondDerivative(s + e)).cwiseAbs().maxCoeff(), 0.0, 1e-6);
    }
    // The derivatives are those of the position: central differences within a
    // segment, where q is a cubic, are exact up to round-off for q'' and O(h^2) for q'.
    const double h = 1e-5;
    for (int segment = 0; segment + 1 < count; ++segment) {
      const double s = (segment + 0.37) / (count - 1);
      const Eigen::VectorXd numeric_first = (path.position(s + h) - path.position(s - h)) / (2 * h);
      const Eigen::VectorXd numeric_second = (path.firstDerivative(s + h) - path.firstDerivative(s - h)) / (2 * h);
      EXPECT_LT((numeric_first - path.firstDerivative(s)).cwiseAbs().maxCoeff(), 1e-5) << "trial " << trial;
      EXPECT_LT((numeric_second - path.secondDerivative(s)).cwiseAbs().maxCoeff(), 1e-5) << "trial " << trial;
    }
  }
}

TEST(CubicSplinePathTest, GivenRepeatedWaypointsThenTheSplineIsFiniteAndStillInterpolates) {
  Eigen::MatrixXd waypoints(5, 2);
  waypoints << 0.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 3.0, -1.0;
  const CubicSplinePath path = testing::splineOf(waypoints);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR((path.position(path.knot(i)) - waypoints.row(i).transpose()).norm(), 0.0, 1e-12);
  }
  for (double s = 0.0; s <= 1.0; s += 0.01) {
    EXPECT_TRUE(path.position(s).allFinite());
    EXPECT_TRUE(path.firstDerivative(s).allFinite());
    EXPECT_TRUE(path.secondDerivative(s).allFinite());
  }
}

TEST(CubicSplinePathTest, GivenAConstantDofThenItsDerivativesAreExactlyZero) {
  Eigen::MatrixXd waypoints(4, 2);
  waypoints << 2.5, 0.0, 2.5, 1.0, 2.5, -1.0, 2.5, 0.0;
  const CubicSplinePath path = testing::splineOf(waypoints);
  for (double s = 0.0; s <= 1.0; s += 0.05) {
    EXPECT_EQ(path.position(s)[0], 2.5);
    EXPECT_EQ(path.firstDerivative(s)[0], 0.0);
    EXPECT_EQ(path.secondDerivative(s)[0], 0.0);
  }
}

TEST(CubicSplinePathTest, GivenFewerThanTwoWaypointsOrNonFiniteValuesThenInvalidInput) {
  EXPECT_EQ(CubicSplinePath::fromWaypoints(Eigen::MatrixXd::Zero(1, 3)).code(), PlanningCode::invalid_input);
  EXPECT_EQ(CubicSplinePath::fromWaypoints(Eigen::MatrixXd::Zero(3, 0)).code(), PlanningCode::invalid_input);
  Eigen::MatrixXd waypoints = Eigen::MatrixXd::Zero(3, 2);
  waypoints(1, 1) = std::numeric_limits<double>::quiet_NaN();
  const auto result = CubicSplinePath::fromWaypoints(waypoints);
  EXPECT_EQ(result.code(), PlanningCode::invalid_input);
  EXPECT_NE(result.message().find("waypoint 1, DoF 1"), std::string::npos) << result.message();
}

}  // namespace
}  // namespace bondline::planning
