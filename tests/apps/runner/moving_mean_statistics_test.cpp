#include "bondline/runner/moving_mean_statistics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace bondline::runner {
namespace {

constexpr std::size_t kWindow = 10;  // 10 ms at 1 kHz, as in the contact statistics

// A force as a 100 Hz loop leaves it at 1 kHz: a new random level every ten
// samples, held, plus a little sample noise.
std::vector<double> heldEveryTenSamples(std::size_t count) {
  std::mt19937 random(7);
  std::normal_distribution<double> level(5.0, 0.08);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<double> force(count);
  double held = 5.0;
  for (std::size_t i = 0; i < count; ++i) {
    if (i % 10 == 0) held = level(random);
    force[i] = held + noise(random);
  }
  return force;
}

double movingMeanStd(const std::vector<double>& force, std::size_t first) {
  MovingMeanStatistics statistics(kWindow);
  for (std::size_t i = first; i < force.size(); ++i) statistics.add(force[i], true);
  return statistics.summary().std;
}

// What the contact statistics did before: the means of disjoint 10-sample blocks.
double blockMeanStd(const std::vector<double>& force, std::size_t first) {
  std::vector<double> means;
  for (std::size_t i = first; i + kWindow <= force.size(); i += kWindow) {
    double sum = 0.0;
    for (std::size_t j = i; j < i + kWindow; ++j) sum += force[j];
    means.push_back(sum / kWindow);
  }
  double mean = 0.0;
  for (const double value : means) mean += value / static_cast<double>(means.size());
  double variance = 0.0;
  for (const double value : means) variance += (value - mean) * (value - mean) / static_cast<double>(means.size());
  return std::sqrt(variance);
}

TEST(MovingMeanStatistics, StdDoesNotDependOnWhereTheFirstSampleFallsInTheLoopPeriod) {
  const std::vector<double> force = heldEveryTenSamples(120000);  // a 120 s hold
  std::vector<double> moving, blocks;
  for (std::size_t first = 0; first < kWindow; ++first) {
    moving.push_back(movingMeanStd(force, first));
    blocks.push_back(blockMeanStd(force, first));
  }
  // The signal does make disjoint blocks depend on their alignment with the
  // loop: aligned they see each level whole, half a period off they average two.
  const auto [block_min, block_max] = std::minmax_element(blocks.begin(), blocks.end());
  ASSERT_GT(*block_max / *block_min, 1.2);
  // The moving mean at every sample sees every alignment: 120 s of a 100 Hz
  // process leave it a statistical scatter well under 1 %.
  const auto [moving_min, moving_max] = std::minmax_element(moving.begin(), moving.end());
  EXPECT_LT(*moving_max / *moving_min, 1.005);
  // ... and it is the blocks' std averaged over the alignments (in variance).
  double mean_block_variance = 0.0;
  for (const double value : blocks) mean_block_variance += value * value / static_cast<double>(blocks.size());
  EXPECT_NEAR(moving.front(), std::sqrt(mean_block_variance), 0.005 * moving.front());
}

TEST(MovingMeanStatistics, CountsCompleteMeansInsideTheWindowOnly) {
  MovingMeanStatistics statistics(kWindow);
  EXPECT_EQ(statistics.summary().count, 0U);
  // Samples 0..99 with the value of their index; the means counted from sample 20 on.
  for (int i = 0; i < 100; ++i) statistics.add(static_cast<double>(i), i >= 20);
  const MovingMeanSummary summary = statistics.summary();
  EXPECT_EQ(summary.count, 80U);
  // The first counted mean is over samples 11..20, the last over 90..99:
  // earlier samples fill the mean although they are not counted themselves.
  EXPECT_DOUBLE_EQ(summary.min, 15.5);
  EXPECT_DOUBLE_EQ(summary.max, 94.5);
  EXPECT_NEAR(summary.mean, 55.0, 1e-9);
  EXPECT_NEAR(summary.std, std::sqrt((80.0 * 80.0 - 1.0) / 12.0), 1e-9);  // a uniform ramp of 80 means
}

TEST(MovingMeanStatistics, ConstantSignalHasNoSpread) {
  MovingMeanStatistics statistics(kWindow);
  for (int i = 0; i < 5; ++i) statistics.add(5.0, true);
  EXPECT_EQ(statistics.summary().count, 0U);  // the first mean needs ten samples
  for (int i = 0; i < 1000; ++i) statistics.add(5.0, true);
  const MovingMeanSummary summary = statistics.summary();
  EXPECT_EQ(summary.count, 996U);
  EXPECT_DOUBLE_EQ(summary.mean, 5.0);
  EXPECT_NEAR(summary.std, 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(summary.min, 5.0);
  EXPECT_DOUBLE_EQ(summary.max, 5.0);
}

}  // namespace
}  // namespace bondline::runner
