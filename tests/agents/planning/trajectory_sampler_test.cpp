#include "bondline/agents/planning/trajectory_sampler.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "planning_test_support.hpp"

namespace bondline::planning {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct Planned {
  CubicSplinePath path;
  ToppraLimits limits;
  ToppraSolution solution;
};

Planned plan(const Eigen::MatrixXd& waypoints, const ToppraLimits& limits, int gridpoints = 0) {
  Planned planned{testing::splineOf(waypoints), limits, {}};
  const auto solution = solveToppra(planned.path, limits, {gridpoints});
  EXPECT_TRUE(solution.ok()) << solution.message();
  planned.solution = solution.value();
  return planned;
}

ToppraLimits uniformLimits(int dofs, double velocity, double acceleration) {
  return {Eigen::VectorXd::Constant(dofs, velocity), Eigen::VectorXd::Constant(dofs, acceleration)};
}

TEST(TrajectorySamplerTest, GivenAParametrisationThenSamplesComeEveryTsAndEndAtTheLastWaypointAtRest) {
  RandomStream random(43, "sampler");
  const auto problem = testing::randomProblem(random, 4, 5);
  const Planned planned = plan(problem.waypoints, problem.limits);
  const auto trajectory = sampleTrajectory(planned.path, planned.solution, {0.02, kDefaultStepRate, {}});
  ASSERT_TRUE(trajectory.ok()) << trajectory.message();
  const SampledTrajectory& t = trajectory.value();
  const double duration = gridpointTimes(planned.solution).back();
  EXPECT_DOUBLE_EQ(t.duration, duration);
  ASSERT_EQ(t.time.size(), static_cast<std::size_t>(std::ceil(duration / 0.02 - 1e-9)) + 1);
  for (std::size_t k = 0; k + 1 < t.time.size(); ++k) EXPECT_NEAR(t.time[k], 0.02 * static_cast<double>(k), 1e-12);
  EXPECT_GE(t.time.back(), duration);
  EXPECT_NEAR((t.position.row(0).transpose() - problem.waypoints.row(0).transpose()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((t.position.bottomRows(1).transpose() - problem.waypoints.bottomRows(1).transpose()).norm(), 0.0, 1e-12);
  EXPECT_EQ(t.velocity.row(0).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(t.velocity.bottomRows(1).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(t.acceleration.bottomRows(1).cwiseAbs().maxCoeff(), 0.0);
}

TEST(TrajectorySamplerTest, GivenSamplesThenVelocityIsTheRateOfChangeOfPosition) {
  RandomStream random(47, "sampler-derivative");
  for (int trial = 0; trial < 20; ++trial) {
    const auto problem = testing::randomProblem(random, 1 + static_cast<int>(random.uniform(0.0, 8.0)),
                                                2 + static_cast<int>(random.uniform(0.0, 6.0)));
    const Planned planned = plan(problem.waypoints, problem.limits);
    const auto trajectory = sampleTrajectory(planned.path, planned.solution, {0.005, kDefaultStepRate, {}});
    ASSERT_TRUE(trajectory.ok());
    const SampledTrajectory& t = trajectory.value();
    // The mean of v over [t - Ts, t + Ts] is off v(t) by at most Ts a_max / 2.
    for (Eigen::Index j = 0; j < t.position.cols(); ++j) {
      const double tolerance = 0.005 * problem.limits.acceleration[j] * (1.0 + 1e-3) / 2.0 + 1e-12;
      for (Eigen::Index k = 1; k + 2 < t.position.rows(); ++k) {
        const double mean_velocity = (t.position(k + 1, j) - t.position(k - 1, j)) / (2.0 * 0.005);
        ASSERT_NEAR(mean_velocity, t.velocity(k, j), tolerance) << "trial " << trial << " sample " << k;
      }
    }
  }
}

// One DoF, two waypoints: the time law is the bang-bang profile (see
// toppra_test.cpp), so the sampled acceleration is +a, then 0 while cruising
// at v, then -a, apart from the samples near the switches.
TEST(TrajectorySamplerTest, GivenAStraightMoveThenTheSamplesFollowTheBangBangProfile) {
  Eigen::MatrixXd waypoints(2, 1);
  waypoints << 0.0, 3.0;
  const Planned planned = plan(waypoints, uniformLimits(1, 1.0, 0.5), 2000);
  const auto trajectory = sampleTrajectory(planned.path, planned.solution);
  ASSERT_TRUE(trajectory.ok());
  const SampledTrajectory& t = trajectory.value();
  const double end = t.path_duration;  // ~5 s: 2 s up, 1 s at 1 m/s, 2 s down
  int off_profile = 0;
  for (std::size_t k = 0; k < t.time.size(); ++k) {
    const double time = t.time[k];
    const double expected = time < 2.0 ? 0.5 : time < end - 2.0 ? 0.0 : time < end ? -0.5 : 0.0;
    if (std::fabs(t.acceleration(static_cast<Eigen::Index>(k), 0) - expected) > 0.01) ++off_profile;
    const double speed = time < 2.0 ? 0.5 * time : time < end - 2.0 ? 1.0 : std::max(0.0, 0.5 * (end - time));
    EXPECT_NEAR(t.velocity(static_cast<Eigen::Index>(k), 0), speed, 0.01) << "t " << time;
  }
  EXPECT_LE(off_profile, 4);
}

TEST(TrajectorySamplerTest, GivenGridpointTimesThenTheyAreTheExactStageTimes) {
  ToppraSolution solution;
  solution.s = {0.0, 0.25, 0.5, 0.75, 1.0};
  solution.x = {0.0, 1.0, 4.0, 1.0, 0.0};  // at rest at both ends
  const std::vector<double> times = gridpointTimes(solution);
  // 2 ds / (sqrt(x_i) + sqrt(x_{i+1})): finite at x = 0, where 1 / sqrt(x) is not.
  EXPECT_DOUBLE_EQ(times[1], 0.5);
  EXPECT_DOUBLE_EQ(times[2], 0.5 + 0.5 / 3.0);
  EXPECT_DOUBLE_EQ(times[4], 2.0 * (0.5 + 0.5 / 3.0));
  for (std::size_t i = 0; i < solution.s.size(); ++i) {
    EXPECT_DOUBLE_EQ(timeAtPathParameter(solution, times, solution.s[i]), times[i]);
  }
  EXPECT_LT(timeAtPathParameter(solution, times, 0.1), timeAtPathParameter(solution, times, 0.2));
}

TEST(TrajectorySamplerTest, GivenThePathStoppingMidwayThenTimeStaysFiniteAndTheSamplesPassTheStop) {
  Eigen::MatrixXd waypoints(3, 1);
  waypoints << 0.0, 1.0, 2.0;
  const CubicSplinePath path = testing::splineOf(waypoints);
  ToppraSolution solution;
  solution.s = {0.0, 0.25, 0.5, 0.75, 1.0};
  solution.x = {0.0, 0.04, 0.0, 0.04, 0.0};  // s_dot -> 0 at s = 0.5
  const auto trajectory = sampleTrajectory(path, solution, {0.01, kDefaultStepRate, {}});
  ASSERT_TRUE(trajectory.ok()) << trajectory.message();
  const SampledTrajectory& t = trajectory.value();
  EXPECT_DOUBLE_EQ(t.path_duration, 4.0 * 2.0 * 0.25 / 0.2);
  const auto stop = static_cast<Eigen::Index>(std::lround(t.path_duration / 2.0 / 0.01));
  EXPECT_NEAR(t.position(stop, 0), 1.0, 1e-9);
  EXPECT_NEAR(t.velocity(stop, 0), 0.0, 1e-9);
  for (Eigen::Index k = 1; k < t.position.rows(); ++k) EXPECT_GE(t.position(k, 0), t.position(k - 1, 0));
  EXPECT_NEAR(t.position(t.position.rows() - 1, 0), 2.0, 1e-12);
}

TEST(TrajectorySamplerTest, GivenStepDofsThenTheyOnlyMoveOnTheFinalSegmentAtTheRateAndNeverOvershoot) {
  RandomStream random(53, "sampler-steps");
  for (int trial = 0; trial < 30; ++trial) {
    const int count = 2 + static_cast<int>(random.uniform(0.0, 6.0));
    auto problem = testing::randomProblem(random, 5, count);
    // DoFs 3 and 4 are force and beta: held, then stepped at the last waypoint.
    const double force = random.uniform(0.0, 10.0);
    const double beta = random.uniform(0.0, 1.0);
    problem.waypoints.col(3).setConstant(0.0);
    problem.waypoints.col(4).setConstant(0.5);
    problem.waypoints(count - 1, 3) = force;
    problem.waypoints(count - 1, 4) = beta;
    problem.limits.velocity.tail(2).setConstant(kInfinity);
    problem.limits.acceleration.tail(2).setConstant(kInfinity);
    const Planned planned = plan(problem.waypoints, problem.limits);
    const auto result = sampleTrajectory(planned.path, planned.solution, {0.01, kDefaultStepRate, {3, 4}});
    ASSERT_TRUE(result.ok()) << result.message();
    const SampledTrajectory& t = result.value();
    const std::vector<double> times = gridpointTimes(planned.solution);
    const double final_segment = timeAtPathParameter(planned.solution, times, planned.path.knot(count - 2));
    for (Eigen::Index k = 0; k < t.position.rows(); ++k) {
      const double time = t.time[static_cast<std::size_t>(k)];
      if (time < final_segment) {
        EXPECT_EQ(t.position(k, 3), 0.0) << "trial " << trial;
        EXPECT_EQ(t.position(k, 4), 0.5) << "trial " << trial;
      }
      EXPECT_GE(t.position(k, 3), 0.0);
      EXPECT_LE(t.position(k, 3), force);
      EXPECT_GE(t.position(k, 4), std::min(0.5, beta));
      EXPECT_LE(t.position(k, 4), std::max(0.5, beta));
      EXPECT_LE(std::fabs(t.velocity(k, 3)), kDefaultStepRate * (1.0 + 1e-9));
      EXPECT_EQ(t.acceleration(k, 3), 0.0);
      if (k > 0) {
        EXPECT_GE(t.position(k, 3), t.position(k - 1, 3)) << "monotone";
        EXPECT_GE((beta - 0.5) * (t.position(k, 4) - t.position(k - 1, 4)), 0.0) << "monotone";
      }
    }
    EXPECT_EQ(t.position(t.position.rows() - 1, 3), force);
    EXPECT_EQ(t.position(t.position.rows() - 1, 4), beta);
  }
}

TEST(TrajectorySamplerTest, GivenOnlyAStepLeftThenTheTrajectoryIsExtendedForTheRamp) {
  Eigen::MatrixXd waypoints(2, 2);  // x stays, the force steps 0 -> 5 N: the path itself takes no time
  waypoints << 1.0, 0.0, 1.0, 5.0;
  const ToppraLimits limits{Eigen::Vector2d(0.5, kInfinity), Eigen::Vector2d(0.5, kInfinity)};
  const Planned planned = plan(waypoints, limits);
  const auto result = sampleTrajectory(planned.path, planned.solution, {0.01, kDefaultStepRate, {1}});
  ASSERT_TRUE(result.ok()) << result.message();
  const SampledTrajectory& t = result.value();
  EXPECT_EQ(t.path_duration, 0.0);
  EXPECT_NEAR(t.duration, 0.05, 1e-12);
  ASSERT_EQ(t.time.size(), 6u);
  for (Eigen::Index k = 0; k < 6; ++k) {
    EXPECT_NEAR(t.position(k, 1), static_cast<double>(k), 1e-9);
    EXPECT_EQ(t.position(k, 0), 1.0);
  }
}

TEST(TrajectorySamplerTest, GivenAStepDofThatChangesEarlyOrBadOptionsThenInvalidInput) {
  Eigen::MatrixXd waypoints(3, 2);
  waypoints << 0.0, 0.0, 1.0, 2.0, 2.0, 2.0;  // DoF 1 changes at waypoint 1, before the final segment
  const ToppraLimits limits{Eigen::Vector2d(0.5, kInfinity), Eigen::Vector2d(0.5, kInfinity)};
  const Planned planned = plan(waypoints, limits);
  const auto early = sampleTrajectory(planned.path, planned.solution, {0.01, kDefaultStepRate, {1}});
  EXPECT_EQ(early.code(), PlanningCode::invalid_input);
  EXPECT_NE(early.message().find("changes at waypoint 1"), std::string::npos) << early.message();
  EXPECT_EQ(sampleTrajectory(planned.path, planned.solution, {0.01, kDefaultStepRate, {2}}).code(),
            PlanningCode::invalid_input);
  EXPECT_EQ(sampleTrajectory(planned.path, planned.solution, {0.01, kDefaultStepRate, {0, 0}}).code(),
            PlanningCode::invalid_input);
  EXPECT_EQ(sampleTrajectory(planned.path, planned.solution, {0.0, kDefaultStepRate, {}}).code(),
            PlanningCode::invalid_input);
  EXPECT_EQ(sampleTrajectory(planned.path, planned.solution, {0.01, -1.0, {0}}).code(), PlanningCode::invalid_input);
}

// Roll and pitch are carried: not limited, sampled on the spline at the same s
// as everything else. A carried copy of a planned DoF is sampled exactly like it.
TEST(TrajectorySamplerTest, GivenACarriedDofThenItFollowsTheSplineAtTheSamePathParameter) {
  RandomStream random(59, "sampler-carried");
  const auto problem = testing::randomProblem(random, 2, 4);
  Eigen::MatrixXd waypoints(4, 3);
  waypoints << problem.waypoints, problem.waypoints.col(0);
  const ToppraLimits limits{Eigen::Vector3d(problem.limits.velocity[0], problem.limits.velocity[1], kInfinity),
                            Eigen::Vector3d(problem.limits.acceleration[0], problem.limits.acceleration[1], kInfinity)};
  const Planned planned = plan(waypoints, limits);
  const auto result = sampleTrajectory(planned.path, planned.solution);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result.value().position.col(2), result.value().position.col(0));
  EXPECT_EQ(result.value().velocity.col(2), result.value().velocity.col(0));
  EXPECT_EQ(result.value().acceleration.col(2), result.value().acceleration.col(0));
  // The ratios count limited DoFs only.
  const LimitRatios ratios = maxLimitRatios(result.value(), limits);
  EXPECT_GT(ratios.velocity, 0.0);
  EXPECT_LE(ratios.velocity, 1.0 + 1e-3);
}

}  // namespace
}  // namespace bondline::planning
