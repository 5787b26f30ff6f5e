#include "bondline/agents/planning/stage_lp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "bondline/core/random.hpp"

namespace bondline::planning {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// A boundary line a_u u + a_x x = b of the feasible polygon, feasible side a . v <= b.
struct HalfPlane {
  double a_u, a_x, b;
};

std::vector<HalfPlane> halfPlanes(const std::vector<StageRow>& rows, double x_upper, double two_delta,
                                  double next_upper) {
  std::vector<HalfPlane> planes{{0.0, -1.0, 0.0}, {-two_delta, -1.0, 0.0}};  // x >= 0, x + 2 delta u >= 0
  if (std::isfinite(x_upper)) planes.push_back({0.0, 1.0, x_upper});
  if (std::isfinite(next_upper)) planes.push_back({two_delta, 1.0, next_upper});
  for (const auto& row : rows) {
    if (std::isfinite(row.lower)) planes.push_back({-1.0, row.slope, -row.lower});  // u >= slope x + lower
    if (std::isfinite(row.upper)) planes.push_back({1.0, -row.slope, row.upper});   // u <= slope x + upper
  }
  return planes;
}

// Brute force for a bounded polygon: the best feasible vertex.
double bruteForceMaxX(const std::vector<HalfPlane>& planes) {
  double best = -kInfinity;
  for (std::size_t i = 0; i < planes.size(); ++i) {
    for (std::size_t j = i + 1; j < planes.size(); ++j) {
      const double det = planes[i].a_u * planes[j].a_x - planes[i].a_x * planes[j].a_u;
      if (std::fabs(det) < 1e-14) continue;
      const double u = (planes[i].b * planes[j].a_x - planes[i].a_x * planes[j].b) / det;
      const double x = (planes[i].a_u * planes[j].b - planes[i].b * planes[j].a_u) / det;
      bool feasible = true;
      for (const auto& plane : planes) {
        const double scale = 1.0 + std::fabs(plane.a_u * u) + std::fabs(plane.a_x * x) + std::fabs(plane.b);
        if (plane.a_u * u + plane.a_x * x > plane.b + 1e-10 * scale) feasible = false;
      }
      if (feasible) best = std::max(best, x);
    }
  }
  return best;
}

std::vector<StageRow> randomRows(RandomStream& random, int count) {
  std::vector<StageRow> rows;
  // Mostly symmetric acceleration rows, some one-sided velocity rows.
  for (int k = 0; k < count; ++k) {
    const double slope = random.uniform(-30.0, 30.0);
    const double width = random.uniform(0.05, 20.0);
    if (random.uniform(0.0, 1.0) < 0.2) {
      rows.push_back({-std::fabs(slope), -kInfinity, width});
    } else {
      rows.push_back({slope, -width, width});
    }
  }
  return rows;
}

TEST(StageLpTest, GivenRandomBoundedStagesThenTheOptimumMatchesVertexEnumeration) {
  RandomStream random(3, "stage-lp");
  for (int trial = 0; trial < 2000; ++trial) {
    const auto rows = randomRows(random, static_cast<int>(random.uniform(1.0, 27.0)));
    const double two_delta = random.uniform(0.001, 0.1);
    const double x_upper = random.uniform(0.0, 5.0);
    const double next_upper = random.uniform(0.0, 1.0) < 0.2 ? kInfinity : random.uniform(0.0, 5.0);
    const auto optimum = maxControllableX({rows, {}}, x_upper, two_delta, next_upper);
    ASSERT_TRUE(optimum.has_value());
    const double expected = bruteForceMaxX(halfPlanes(rows, x_upper, two_delta, next_upper));
    EXPECT_NEAR(*optimum, expected, 1e-9 * (1.0 + expected)) << "trial " << trial;
  }
}

TEST(StageLpTest, GivenRowsSplitBetweenTableAndAddedThenTheSameOptimum) {
  RandomStream random(5, "stage-lp-split");
  for (int trial = 0; trial < 200; ++trial) {
    const auto rows = randomRows(random, static_cast<int>(random.uniform(2.0, 20.0)));
    const auto split = static_cast<std::ptrdiff_t>(random.uniform(0.0, static_cast<double>(rows.size())));
    const std::span<const StageRow> all(rows);
    const StageRows parts{all.first(static_cast<std::size_t>(split)), all.subspan(static_cast<std::size_t>(split))};
    const double two_delta = random.uniform(0.001, 0.1);
    const double x_upper = random.uniform(0.0, 5.0);
    EXPECT_EQ(maxControllableX(parts, x_upper, two_delta, 2.0), maxControllableX({all, {}}, x_upper, two_delta, 2.0));
  }
}

TEST(StageLpTest, GivenNoVelocityBoundThenTheOptimumIsFeasibleAndNothingAboveIt) {
  RandomStream random(4, "stage-lp-unbounded-x");
  int bounded = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const auto rows = randomRows(random, static_cast<int>(random.uniform(0.0, 6.0)));
    const double two_delta = random.uniform(0.001, 0.1);
    const double next_upper = random.uniform(0.0, 1.0) < 0.5 ? kInfinity : random.uniform(0.0, 5.0);
    const auto optimum = maxControllableX({rows, {}}, kInfinity, two_delta, next_upper);
    ASSERT_TRUE(optimum.has_value());
    const double x = *optimum;
    if (!std::isfinite(x)) {
      // Unbounded: then arbitrarily large x must be feasible.
      EXPECT_FALSE(admissibleAcceleration({rows, {}}, two_delta, next_upper, 1e12).empty()) << "trial " << trial;
      continue;
    }
    ++bounded;
    const Interval at = admissibleAcceleration({rows, {}}, two_delta, next_upper, x);
    EXPECT_LE(at.lower - at.upper, 1e-9 * (1.0 + std::fabs(at.upper))) << "trial " << trial;
    const Interval above = admissibleAcceleration({rows, {}}, two_delta, next_upper, x * (1.0 + 1e-7) + 1e-9);
    EXPECT_TRUE(above.empty()) << "trial " << trial;
  }
  EXPECT_GT(bounded, 500);
}

TEST(StageLpTest, GivenOneRowThenXIsUnboundedExactlyWhenTheRowAllowsBrakingToZero) {
  const double two_delta = 0.02;
  // u between slope x +- w, and u >= -x / (2 delta) so the next x stays >= 0: with
  // slope >= -1 / (2 delta) u = slope x works for any x; steeper, it does not.
  const std::vector<StageRow> gentle{{-10.0, -1.0, 1.0}};
  EXPECT_EQ(maxControllableX({gentle, {}}, kInfinity, two_delta, kInfinity), kInfinity);
  const std::vector<StageRow> steep{{-100.0, -1.0, 1.0}};
  const auto x = maxControllableX({steep, {}}, kInfinity, two_delta, kInfinity);
  ASSERT_TRUE(x.has_value());
  EXPECT_NEAR(*x, 1.0 / (100.0 - 50.0), 1e-15);  // -100 x + 1 = -50 x
  EXPECT_EQ(maxControllableX({}, kInfinity, two_delta, 3.0), kInfinity);
  EXPECT_EQ(maxControllableX({}, 2.0, two_delta, 0.0), 2.0);  // with no rows any x can brake to 0
}

TEST(StageLpTest, GivenABrokenNextSetThenInfeasible) {
  EXPECT_FALSE(maxControllableX({}, 1.0, 0.02, -1.0).has_value());
}

}  // namespace
}  // namespace bondline::planning
