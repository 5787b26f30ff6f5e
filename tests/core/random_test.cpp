#include "bondline/core/random.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace bondline {
namespace {

TEST(RandomStreamTest, GivenSameSeedAndNameWhenDrawingThenSequencesAreIdentical) {
  RandomStream a(42, "imu");
  RandomStream b(42, "imu");
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.gaussian(1.0), b.gaussian(1.0));
}

TEST(RandomStreamTest, GivenDifferentNamesWhenDrawingThenSequencesDiffer) {
  RandomStream a(42, "imu");
  RandomStream b(42, "odometry");
  RandomStream c(43, "imu");
  int equal_ab = 0;
  int equal_ac = 0;
  for (int i = 0; i < 100; ++i) {
    const double x = a.uniform(0, 1);
    equal_ab += x == b.uniform(0, 1);
    equal_ac += x == c.uniform(0, 1);
  }
  EXPECT_EQ(equal_ab, 0);
  EXPECT_EQ(equal_ac, 0);
}

TEST(RandomStreamTest, GivenManySamplesThenGaussianMomentsMatch) {
  RandomStream random(7, "moments");
  const int count = 200000;
  double sum = 0.0;
  double sum_squares = 0.0;
  for (int i = 0; i < count; ++i) {
    const double x = random.gaussian(2.0);
    sum += x;
    sum_squares += x * x;
  }
  const double mean = sum / count;
  const double deviation = std::sqrt(sum_squares / count - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.02);          // 4.5 standard errors
  EXPECT_NEAR(deviation, 2.0, 0.015);
}

TEST(RandomStreamTest, GivenManySamplesThenGaussianQuantilesAndTailsMatchTheNormalDistribution) {
  RandomStream random(19, "quantiles");
  const int count = 1000000;
  int below_minus_one = 0, below_zero = 0, below_one = 0, beyond_three = 0, beyond_r = 0;
  double fourth_moment = 0.0;
  for (int i = 0; i < count; ++i) {
    const double x = random.gaussian(1.0);
    below_minus_one += x < -1.0;
    below_zero += x < 0.0;
    below_one += x < 1.0;
    beyond_three += std::abs(x) > 3.0;
    beyond_r += std::abs(x) > 3.442619855899;  // drawn by the tail branch
    fourth_moment += x * x * x * x;
  }
  // Normal CDF: 0.158655 at -1, 0.5 at 0, 0.841345 at 1; P(|x| > 3) = 0.0026998,
  // P(|x| > r) = 0.000576; E[x^4] = 3. Tolerances are about five standard errors.
  EXPECT_NEAR(below_minus_one / double(count), 0.158655, 0.0019);
  EXPECT_NEAR(below_zero / double(count), 0.5, 0.0025);
  EXPECT_NEAR(below_one / double(count), 0.841345, 0.0019);
  EXPECT_NEAR(beyond_three / double(count), 0.0026998, 0.00026);
  EXPECT_NEAR(beyond_r / double(count), 0.000576, 0.00012);
  EXPECT_NEAR(fourth_moment / count, 3.0, 0.05);
}

TEST(RandomStreamTest, UniformStaysInRange) {
  RandomStream random(3, "uniform");
  for (int i = 0; i < 10000; ++i) {
    const double x = random.uniform(-1.5, 2.5);
    ASSERT_GE(x, -1.5);
    ASSERT_LT(x, 2.5);
  }
}

}  // namespace
}  // namespace bondline
