#include "bondline/agents/planning/toppra.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "bondline/agents/planning/trajectory_sampler.hpp"
#include "planning_test_support.hpp"

namespace bondline::planning {
namespace {

using testing::ratiosAt;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

ToppraLimits limitsOf(double velocity, double acceleration, int dofs = 1) {
  return {Eigen::VectorXd::Constant(dofs, velocity), Eigen::VectorXd::Constant(dofs, acceleration)};
}

double durationOf(const CubicSplinePath& path, const ToppraLimits& limits, int gridpoints = 0) {
  const auto solution = solveToppra(path, limits, {gridpoints});
  EXPECT_TRUE(solution.ok()) << solution.message();
  return gridpointTimes(solution.value()).back();
}

// Known answers. With one DoF and two waypoints the clamped cubic
// q(s) = q0 + D (3 s^2 - 2 s^3) has q' = 6 D s (1 - s) >= 0: it is monotone,
// so a time law along it is a time law of q itself from q0 to q0 + D, and the
// fastest one under |q_dot| <= v, |q_ddot| <= a is bang-bang: accelerate at a,
// cruise at v if D > v^2 / a, brake at a. T* = D / v + v / a, or
// 2 sqrt(D / a) when the cruise speed is never reached. Since the limits hold
// everywhere (not only at gridpoints), the planner cannot beat T*; the stage
// where it switches from accelerating to braking can do neither fully, which
// costs at most about one stage, T* / N.
// A lower bound on any trajectory's duration through `waypoints` (rows in
// order, one column per DoF): each DoF covers at least the sum of its steps
// between waypoints, at no more than its velocity limit.
double travelTimeBound(const Eigen::MatrixXd& waypoints, const ToppraLimits& limits) {
  double bound = 0.0;
  for (Eigen::Index dof = 0; dof < waypoints.cols(); ++dof) {
    if (!std::isfinite(limits.velocity[dof])) continue;
    double travel = 0.0;
    for (Eigen::Index k = 0; k + 1 < waypoints.rows(); ++k) travel += std::abs(waypoints(k + 1, dof) - waypoints(k, dof));
    bound = std::max(bound, travel / limits.velocity[dof]);
  }
  return bound;
}

TEST(ToppraTest, GivenOneDofAndTwoWaypointsThenTheDurationIsTheBangBangOptimum) {
  struct Case {
    double distance, velocity, acceleration, optimum;
  };
  for (const Case c : {Case{3.0, 1.0, 0.5, 3.0 / 1.0 + 1.0 / 0.5}, Case{0.5, 1.0, 0.5, 2.0 * std::sqrt(0.5 / 0.5)},
                       Case{-2.0, 0.4, 0.3, 2.0 / 0.4 + 0.4 / 0.3}}) {
    Eigen::MatrixXd waypoints(2, 1);
    waypoints << 1.0, 1.0 + c.distance;
    const CubicSplinePath path = testing::splineOf(waypoints);
    for (const int gridpoints : {100, 1000}) {
      const double duration = durationOf(path, limitsOf(c.velocity, c.acceleration), gridpoints);
      EXPECT_GE(duration, c.optimum * (1.0 - 1e-9)) << "D " << c.distance << ", N " << gridpoints;
      EXPECT_LE(duration, c.optimum * (1.0 + 1.0 / gridpoints)) << "D " << c.distance << ", N " << gridpoints;
    }
  }
}

// 0 -> 1 -> 0: the middle knot's slope is 3 (y2 - y0) / (4 h) = 0, so each half
// is the clamped cubic from 0 to 1 and back, with q' = 0 at the turn. At rest
// there, the optimum is twice the bang-bang time of D = 1 (< v^2 / a = 2: no
// cruise), 2 * 2 sqrt(1 / 0.5); the path parameter itself does not stop.
TEST(ToppraTest, GivenAPathThatTurnsBackThenTheDofStopsAtTheTurnAndTheDurationIsOptimal) {
  Eigen::MatrixXd waypoints(3, 1);
  waypoints << 0.0, 1.0, 0.0;
  const CubicSplinePath path = testing::splineOf(waypoints);
  const auto solution = solveToppra(path, limitsOf(1.0, 0.5), {1001});
  ASSERT_TRUE(solution.ok()) << solution.message();
  const double optimum = 4.0 * std::sqrt(2.0);
  const double duration = gridpointTimes(solution.value()).back();
  EXPECT_GE(duration, optimum * (1.0 - 1e-9));
  EXPECT_LE(duration, optimum * (1.0 + 1e-3));
  EXPECT_GT(solution.value().x[500], 0.0) << "s_dot need not vanish where q' does";
}

// Optimality certificate, checked from the spline, not through the planner's
// rows: (1) every controllable bound k_i is the largest x from which the rest
// of the path is reachable: at k_i (1 + 1e-4) no u keeps stage i within its
// limits (densely, inside the stage too) and brings x into K_{i+1};
// (2) on every stage some constraint stops u from being larger: a limit is
// reached somewhere in the stage, or x_{i+1} is on the controllable bound
// k_{i+1} (which (1) shows to be a real one).
TEST(ToppraTest, GivenRandomPathsThenEveryStageHasAnActiveConstraintAndTheBoundsAreTight) {
  RandomStream random(17, "toppra-certificate");
  constexpr int kDense = 256;
  for (int trial = 0; trial < 12; ++trial) {
    const int dofs = 2 + static_cast<int>(random.uniform(0.0, 12.0));
    const int count = 2 + static_cast<int>(random.uniform(0.0, 9.0));
    const auto problem = testing::randomProblem(random, dofs, count);
    const CubicSplinePath path = testing::splineOf(problem.waypoints);
    const auto result = solveToppra(path, problem.limits);
    ASSERT_TRUE(result.ok()) << result.message();
    const ToppraSolution& solution = result.value();
    const auto& s = solution.s;
    const auto& x = solution.x;
    const auto& k = solution.controllable_upper;
    for (std::size_t i = 0; i + 1 < s.size(); ++i) {
      const double two_delta = 2.0 * (s[i + 1] - s[i]);
      const double u = (x[i + 1] - x[i]) / two_delta;
      // Dense points, and the knots: the acceleration has a corner there, often its peak.
      std::vector<double> sigmas;
      for (int p = 0; p <= kDense; ++p) sigmas.push_back((s[i + 1] - s[i]) * p / kDense);
      for (int knot = 1; knot + 1 < count; ++knot) {
        if (path.knot(knot) > s[i] && path.knot(knot) < s[i + 1]) sigmas.push_back(path.knot(knot) - s[i]);
      }
      double most_active = 0.0;
      for (const double sigma : sigmas) {
        const auto ratios = ratiosAt(path, problem.limits, s[i] + sigma, x[i] + 2.0 * sigma * u, u);
        most_active = std::max({most_active, ratios.velocity, ratios.acceleration});
      }
      // x is the solved profile slowed down by `slowdown` (at most 1e-6 here).
      const bool on_bound = x[i + 1] * solution.slowdown * solution.slowdown >= k[i + 1] * (1.0 - 1e-9);
      EXPECT_TRUE(most_active >= 1.0 - 1e-5 || on_bound)
          << "trial " << trial << ", stage " << i << ": nothing active (" << most_active << ")";

      // (1): the u interval at x = k_i (1 + 1e-4), from the dense points.
      const double above = k[i] * (1.0 + 1e-4) + 1e-12;
      if (!std::isfinite(above)) continue;
      double lower = -above / two_delta;
      double upper = (k[i + 1] - above) / two_delta;
      for (const double sigma : sigmas) {
        const Eigen::VectorXd first = path.firstDerivative(s[i] + sigma);
        const Eigen::VectorXd second = path.secondDerivative(s[i] + sigma);
        for (int j = 0; j < dofs; ++j) {
          // |(q' + 2 sigma q'') u + q'' x| <= a_max, the point seeing x + 2 sigma u.
          const double alpha = first[j] + 2.0 * sigma * second[j];
          const double a_max = problem.limits.acceleration[j];
          if (alpha != 0.0) {
            const double bound_one = (a_max - second[j] * above) / alpha;
            const double bound_two = (-a_max - second[j] * above) / alpha;
            lower = std::max(lower, std::min(bound_one, bound_two));
            upper = std::min(upper, std::max(bound_one, bound_two));
          } else if (std::fabs(second[j] * above) > a_max) {
            lower = kInfinity;
          }
          // q'^2 (x + 2 sigma u) <= v_max^2.
          const double speed_room = std::pow(problem.limits.velocity[j] / first[j], 2) - above;
          if (sigma > 0.0) {
            upper = std::min(upper, speed_room / (2.0 * sigma));
          } else if (speed_room < 0.0) {
            lower = kInfinity;
          }
        }
      }
      EXPECT_GT(lower, upper) << "trial " << trial << ": k_" << i << " = " << k[i] << " is not the largest";
    }
  }
}

TEST(ToppraTest, GivenRandomPathsThenItNeverFailsAndTheLimitsHoldAtEverySample) {
  RandomStream random(23, "toppra-random");
  for (int trial = 0; trial < 300; ++trial) {
    const int dofs = 2 + static_cast<int>(random.uniform(0.0, 12.0));
    const int count = 2 + static_cast<int>(random.uniform(0.0, 9.0));
    const auto problem = testing::randomProblem(random, dofs, count);
    const CubicSplinePath path = testing::splineOf(problem.waypoints);
    const auto solution = solveToppra(path, problem.limits);
    ASSERT_TRUE(solution.ok()) << "trial " << trial << ": " << solution.message();
    ASSERT_EQ(solution.value().gridpointCount(), defaultGridpoints(count));
    for (const double x : solution.value().x) ASSERT_TRUE(std::isfinite(x) && x >= 0.0) << "trial " << trial;
    EXPECT_LE(solution.value().slowdown, 1.0 + 1e-6) << "trial " << trial;
    const auto trajectory = sampleTrajectory(path, solution.value());
    ASSERT_TRUE(trajectory.ok()) << trajectory.message();
    // No faster than the velocity limits allow: every DoF travels at least the
    // sum of its waypoint-to-waypoint steps, at no more than its limit.
    EXPECT_GE(trajectory.value().duration, (1.0 - 1e-9) * travelTimeBound(problem.waypoints, problem.limits))
        << "trial " << trial;
    EXPECT_TRUE(trajectory.value().position.allFinite() && trajectory.value().velocity.allFinite() &&
                trajectory.value().acceleration.allFinite());
    const LimitRatios ratios = maxLimitRatios(trajectory.value(), problem.limits);
    EXPECT_LE(ratios.velocity, 1.0 + 1e-3) << "trial " << trial;
    EXPECT_LE(ratios.acceleration, 1.0 + 1e-3) << "trial " << trial;
    // Time-optimal: somewhere a limit is reached.
    EXPECT_GT(std::max(ratios.velocity, ratios.acceleration), 0.99) << "trial " << trial;
  }
}

// N vs 2N: the discretisation error is O(1 / N) per segment of the spline.
// The reference's 100 gridpoints are plenty for a mission-like path (the
// reference limits, four waypoints); a random path through ten waypoints
// turns so often that it needs about 40 gridpoints per segment for 0.5 %.
TEST(ToppraTest, GivenTwiceTheGridpointsThenTheDurationChangesByLessThanHalfAPercent) {
  // x y z roll pitch yaw q1 q2 q3
  Eigen::MatrixXd mission(4, 9);
  mission << 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.5, -0.5,  //
      2.0, 1.0, 2.0, 0.0, 0.0, 0.5, 0.2, 0.8, -0.8,         //
      4.0, 1.5, 2.5, 0.0, 0.0, 0.8, -0.15, 0.95, -0.8,      //
      4.3, 1.5, 2.5, 0.0, 0.0, 0.8, -0.15, 0.95, -0.8;
  ToppraLimits reference{Eigen::VectorXd(9), Eigen::VectorXd(9)};
  reference.velocity << 0.5, 0.5, 0.35, kInfinity, kInfinity, 0.5, 0.5, 0.5, 0.5;
  reference.acceleration << 0.6, 0.6, 0.4, kInfinity, kInfinity, 0.3, 0.5, 0.5, 0.5;
  const CubicSplinePath mission_path = testing::splineOf(mission);
  EXPECT_NEAR(durationOf(mission_path, reference, 200) / durationOf(mission_path, reference, 100), 1.0, 5e-3);

  RandomStream random(29, "toppra-convergence");
  for (int trial = 0; trial < 40; ++trial) {
    const int count = 2 + static_cast<int>(random.uniform(0.0, 9.0));
    const auto problem = testing::randomProblem(random, 2 + static_cast<int>(random.uniform(0.0, 12.0)), count);
    const CubicSplinePath path = testing::splineOf(problem.waypoints);
    const int gridpoints = std::max(100, 40 * (count - 1));
    EXPECT_NEAR(durationOf(path, problem.limits, 2 * gridpoints) / durationOf(path, problem.limits, gridpoints), 1.0,
                5e-3)
        << "trial " << trial;
  }
}

TEST(ToppraTest, GivenRepeatedWaypointsThenTheLimitsHoldAndTheDurationIsFinite) {
  Eigen::MatrixXd waypoints(6, 3);
  waypoints << 0.0, 0.0, 0.0,  //
      1.0, 0.5, 0.2,           //
      1.0, 0.5, 0.2,           // a zero-length segment
      2.0, -0.5, 0.4,          //
      3.0, 0.0, 0.4,           //
      3.0, 0.0, 0.4;           // and another at the end
  const CubicSplinePath path = testing::splineOf(waypoints);
  const ToppraLimits limits = limitsOf(0.5, 0.6, 3);
  const auto solution = solveToppra(path, limits);
  ASSERT_TRUE(solution.ok()) << solution.message();
  const auto trajectory = sampleTrajectory(path, solution.value());
  ASSERT_TRUE(trajectory.ok());
  EXPECT_TRUE(std::isfinite(trajectory.value().duration));
  EXPECT_GE(trajectory.value().duration, (1.0 - 1e-9) * travelTimeBound(waypoints, limits));
  const LimitRatios ratios = maxLimitRatios(trajectory.value(), limits);
  EXPECT_GT(std::max(ratios.velocity, ratios.acceleration), 0.99) << "time-optimal: some limit is reached";
  EXPECT_LE(ratios.velocity, 1.0 + 1e-3);
  EXPECT_LE(ratios.acceleration, 1.0 + 1e-3);
  EXPECT_NEAR((trajectory.value().position.bottomRows(1).transpose() - waypoints.bottomRows(1).transpose()).norm(), 0.0,
              1e-12);
}

TEST(ToppraTest, GivenAPathThatDoesNotMoveThenItTakesNoTimeAndNothingIsNotANumber) {
  const CubicSplinePath path = testing::splineOf(Eigen::MatrixXd::Constant(4, 2, 1.5));
  const auto solution = solveToppra(path, limitsOf(0.5, 0.5, 2));
  ASSERT_TRUE(solution.ok()) << solution.message();
  for (const double x : solution.value().x) EXPECT_FALSE(std::isnan(x));
  EXPECT_EQ(gridpointTimes(solution.value()).back(), 0.0);
  const auto trajectory = sampleTrajectory(path, solution.value());
  ASSERT_TRUE(trajectory.ok());
  ASSERT_EQ(trajectory.value().time.size(), 1u);
  EXPECT_EQ(trajectory.value().position(0, 0), 1.5);
  EXPECT_EQ(trajectory.value().velocity(0, 1), 0.0);
}

TEST(ToppraTest, GivenADofWithoutLimitsThenItChangesNothing) {
  RandomStream random(31, "toppra-unlimited");
  const auto problem = testing::randomProblem(random, 3, 5);
  Eigen::MatrixXd with_free(5, 4);
  with_free << problem.waypoints, Eigen::VectorXd::LinSpaced(5, 0.0, 40.0);  // a fast-moving extra DoF
  ToppraLimits limits{Eigen::VectorXd(4), Eigen::VectorXd(4)};
  limits.velocity << problem.limits.velocity, kInfinity;
  limits.acceleration << problem.limits.acceleration, kInfinity;
  const auto alone = solveToppra(testing::splineOf(problem.waypoints), problem.limits);
  const auto together = solveToppra(testing::splineOf(with_free), limits);
  ASSERT_TRUE(alone.ok() && together.ok());
  EXPECT_EQ(alone.value().x, together.value().x);
}

TEST(ToppraTest, GivenInvalidInputThenItSaysWhat) {
  const CubicSplinePath path = testing::splineOf(Eigen::MatrixXd::Identity(3, 2));
  const auto expectInvalid = [&](const ToppraLimits& limits, int gridpoints, const std::string& words) {
    const auto result = solveToppra(path, limits, {gridpoints});
    EXPECT_EQ(result.code(), PlanningCode::invalid_input);
    EXPECT_NE(result.message().find(words), std::string::npos) << result.message();
  };
  expectInvalid(limitsOf(1.0, 1.0, 3), 0, "the path has 2");
  expectInvalid(limitsOf(0.0, 1.0, 2), 0, "must be > 0");
  expectInvalid(limitsOf(1.0, -1.0, 2), 0, "must be > 0");
  expectInvalid(limitsOf(std::numeric_limits<double>::quiet_NaN(), 1.0, 2), 0, "must be > 0");
  expectInvalid(limitsOf(1.0, 1.0, 2), 2, "gridpoints must be in [3");
  EXPECT_EQ(solveToppra(CubicSplinePath{}, limitsOf(1.0, 1.0, 0)).code(), PlanningCode::invalid_input);
}

}  // namespace
}  // namespace bondline::planning
