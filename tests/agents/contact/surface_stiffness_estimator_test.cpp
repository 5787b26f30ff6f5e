#include "bondline/agents/contact/surface_stiffness_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace bondline::contact {
namespace {

// A press as the agent sees it, with the simulation's sensor figures: the tool
// approaches at 2.5 cm/s (the slow part of the approach), touches the surface
// at depth 0 and goes on at that speed until the force reaches the contact
// threshold (0.5 N); then the force ramps to 5 N in 0.5 s and is held. Past the
// threshold the depth creeps towards f / k with time constant damping /
// stiffness (0: at once). Odometry (250 Hz) sees the depth with 1 mm of white
// noise, the wrist sensor (500 Hz) the force with 0.02 N.
struct SyntheticPress {
  double stiffness_n_per_m = 1e3;
  double creep_time_constant_s = 0.0;
  double force_n = 5.0;
  double hold_s = 10.0;
  double depth_noise_m = 1e-3;
  double force_noise_n = 0.02;
  double jerk_spike_n = 0.0;  // an inertial spike at the start of the approach (3 samples)
  unsigned seed = 1;
};

constexpr double kApproachSpeed = 0.025;
constexpr double kApproachTime = 2.0;
constexpr double kRamp = 0.5;
constexpr double kHoldDelay = 1.0;  // as the contact skill: the hold counts from 1 s after the ramp
constexpr double kStep = 0.002;     // 500 Hz; odometry every second step

std::optional<SurfaceStiffnessEstimate> runPress(const SyntheticPress& press, SurfaceStiffnessEstimator& estimator) {
  std::mt19937_64 random(press.seed);
  std::normal_distribution<double> depth_noise(0.0, press.depth_noise_m);
  std::normal_distribution<double> force_noise(0.0, press.force_noise_n);
  const double surface = 0.37;  // any origin: the estimator must not care
  double depth = -kApproachSpeed * kApproachTime;
  for (int i = 0; i * kStep < kApproachTime; ++i) {
    const double t = i * kStep;
    depth = -kApproachSpeed * (kApproachTime - t);
    double force = force_noise(random);
    if (i >= 5 && i < 8) force += press.jerk_spike_n;
    estimator.addApproachForce(t, force);
    if (i % 2 == 0) estimator.addApproachDepth(t, surface + depth + depth_noise(random));
  }
  // Into the surface at the approach speed until the threshold force.
  double t = kApproachTime;
  constexpr double kThreshold = 0.5;
  for (int i = 0;; ++i) {
    depth = kApproachSpeed * i * kStep;
    const double force = press.stiffness_n_per_m * depth;
    if (force >= kThreshold) break;
    t = kApproachTime + i * kStep;
    estimator.addApproachForce(t, force + force_noise(random));
    if (i % 2 == 0) estimator.addApproachDepth(t, surface + depth + depth_noise(random));
  }
  const double detection = t;
  for (int i = 1; i * kStep < kRamp + kHoldDelay + press.hold_s; ++i) {
    const double since_detection = i * kStep;
    t = detection + since_detection;
    const double force = kThreshold + (press.force_n - kThreshold) * std::min(1.0, since_detection / kRamp);
    const double rest = force / press.stiffness_n_per_m;
    depth = press.creep_time_constant_s > 0.0 ? depth + (rest - depth) * kStep / press.creep_time_constant_s : rest;
    if (since_detection < kRamp + kHoldDelay) {
      // The touch's run of onset samples may end after the detection; the
      // steady hold alone goes into the end window.
      estimator.addApproachForce(t, force + force_noise(random));
      continue;
    }
    estimator.addHoldForce(t, force + force_noise(random));
    if (i % 2 == 0) estimator.addHoldDepth(t, surface + depth + depth_noise(random));
  }
  return estimator.estimate();
}

std::optional<SurfaceStiffnessEstimate> runPress(const SyntheticPress& press) {
  SurfaceStiffnessEstimator estimator;
  return runPress(press, estimator);
}

class ResolvableStiffnessTest : public ::testing::TestWithParam<double> {};

// GIVEN a surface soft enough that 5 N presses it in by more than the noise
// WHEN pressing with twenty noise realisations
// THEN the estimate is resolved and its 2-sigma interval holds the truth in at
//      least 17 of 20 (it is a ~95 % interval: 17 or fewer happens with ~1.6 %)
TEST_P(ResolvableStiffnessTest, GivenSoftSurfaceThenTheIntervalHoldsTheTruth) {
  const double stiffness = GetParam();
  int covered = 0, settled = 0;
  double log_error_sum = 0.0;
  constexpr int kSeeds = 20;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    SyntheticPress press;
    press.stiffness_n_per_m = stiffness;
    press.seed = seed;
    const auto estimate = runPress(press);
    ASSERT_TRUE(estimate) << "seed " << seed;
    EXPECT_TRUE(estimate->resolved) << "seed " << seed;
    if (estimate->settled) ++settled;
    EXPECT_NEAR(estimate->force_n, 5.0, 0.01);
    EXPECT_LE(estimate->lower_bound_n_per_m, estimate->stiffness_n_per_m);
    EXPECT_GE(estimate->upper_bound_n_per_m, estimate->stiffness_n_per_m);
    if (estimate->lower_bound_n_per_m <= stiffness && stiffness <= estimate->upper_bound_n_per_m) ++covered;
    log_error_sum += std::log(estimate->stiffness_n_per_m / stiffness);
  }
  EXPECT_GE(covered, 17);
  EXPECT_GE(settled, 19) << "a 3-sigma creep check";
  EXPECT_LT(std::abs(log_error_sum / kSeeds), 0.1) << "no bias beyond noise";
}

INSTANTIATE_TEST_SUITE_P(Stiffnesses, ResolvableStiffnessTest, ::testing::Values(1e2, 1e3, 5e3));

// GIVEN concrete (5 N presses it in by 25-50 um, 1 mm odometry noise)
// WHEN pressing
// THEN the estimate is not resolved and reports a lower bound that the truth
//      exceeds, still high enough to tell concrete from a soft surface
TEST(SurfaceStiffnessEstimatorTest, GivenStiffSurfaceThenOnlyALowerBoundIsReported) {
  for (const double stiffness : {1e5, 2e5}) {
    int unresolved = 0, below_truth = 0;
    for (unsigned seed = 1; seed <= 20; ++seed) {
      SyntheticPress press;
      press.stiffness_n_per_m = stiffness;
      press.seed = seed;
      const auto estimate = runPress(press);
      ASSERT_TRUE(estimate);
      EXPECT_GT(estimate->lower_bound_n_per_m, 5e3) << "seed " << seed;
      if (estimate->lower_bound_n_per_m <= stiffness) ++below_truth;
      // A 2-sigma test calls noise "resolved" in ~2 % of runs; then the interval is still right.
      if (estimate->resolved) {
        EXPECT_GT(estimate->upper_bound_n_per_m, 0.5 * stiffness) << "seed " << seed;
        continue;
      }
      ++unresolved;
      EXPECT_EQ(estimate->stiffness_n_per_m, estimate->lower_bound_n_per_m);
      EXPECT_TRUE(std::isinf(estimate->upper_bound_n_per_m));
    }
    EXPECT_GE(unresolved, 18) << stiffness;
    EXPECT_GE(below_truth, 19) << stiffness;
  }
}

// GIVEN the tool's inertia kicks the sensor for 3 samples as the approach starts
// THEN that is not the touch: the travel is the one from the real touch
TEST(SurfaceStiffnessEstimatorTest, GivenInertialSpikeThenTheTouchIsTheSustainedForce) {
  SyntheticPress press;
  press.stiffness_n_per_m = 1e3;
  press.jerk_spike_n = 2.4;
  const auto estimate = runPress(press);
  ASSERT_TRUE(estimate);
  EXPECT_NEAR(estimate->travel_m, 5e-3, 1e-3) << "a touch at the spike would add the whole 5 cm approach";
}

// GIVEN a viscous surface whose creep outlasts the hold
// THEN the estimate says it has not settled (and reads stiffer than the truth)
TEST(SurfaceStiffnessEstimatorTest, GivenCreepLongerThanTheHoldThenNotSettled) {
  SyntheticPress press;
  press.stiffness_n_per_m = 1e2;
  press.creep_time_constant_s = 20.0;
  const auto estimate = runPress(press);
  ASSERT_TRUE(estimate);
  EXPECT_FALSE(estimate->settled);
  EXPECT_GT(estimate->stiffness_n_per_m, 1e2);

  press.creep_time_constant_s = 0.2;
  const auto quick = runPress(press);
  ASSERT_TRUE(quick);
  EXPECT_TRUE(quick->settled);
}

TEST(SurfaceStiffnessEstimatorTest, GivenNoTouchOrNoHoldThenNothingIsEstimated) {
  SurfaceStiffnessEstimator estimator;
  EXPECT_FALSE(estimator.estimate());
  for (int i = 0; i < 500; ++i) estimator.addApproachDepth(i * 0.004, i * 1e-4);
  for (int i = 0; i < 1000; ++i) estimator.addHoldDepth(2.0 + i * 0.004, 0.05);
  EXPECT_FALSE(estimator.touched()) << "no force, no touch";
  EXPECT_FALSE(estimator.estimate());

  // A touch, but the hold presses less than the minimum force.
  for (int i = 0; i < 20; ++i) estimator.addApproachForce(2.0 + i * 0.002, 0.3);
  ASSERT_TRUE(estimator.touched());
  for (int i = 0; i < 2000; ++i) {
    estimator.addHoldDepth(3.0 + i * 0.004, 0.05);
    estimator.addHoldForce(3.0 + i * 0.004, 0.3);
  }
  EXPECT_FALSE(estimator.estimate());
}

TEST(SurfaceStiffnessEstimatorTest, GivenNonFiniteSamplesThenTheyAreIgnored) {
  SyntheticPress press;
  SurfaceStiffnessEstimator clean;
  const auto reference = runPress(press, clean);
  SurfaceStiffnessEstimator dirty;
  dirty.addApproachDepth(0.0, std::nan(""));
  dirty.addApproachForce(0.0, std::nan(""));
  dirty.addApproachDepth(std::nan(""), 0.0);
  const auto estimate = runPress(press, dirty);
  dirty.addHoldDepth(100.0, std::nan(""));
  dirty.addHoldForce(100.0, std::numeric_limits<double>::infinity());
  ASSERT_TRUE(reference && estimate);
  EXPECT_DOUBLE_EQ(estimate->compliance_m_per_n, reference->compliance_m_per_n);
  EXPECT_DOUBLE_EQ(dirty.estimate()->compliance_m_per_n, reference->compliance_m_per_n);
}

TEST(SurfaceStiffnessEstimatorTest, GivenResetThenASecondPressIsMeasuredAfresh) {
  SurfaceStiffnessEstimator estimator;
  SyntheticPress soft;
  soft.stiffness_n_per_m = 1e2;
  ASSERT_TRUE(runPress(soft, estimator));
  estimator.reset();
  EXPECT_FALSE(estimator.touched());
  EXPECT_FALSE(estimator.estimate());
  SyntheticPress firm;
  firm.stiffness_n_per_m = 1e3;
  const auto estimate = runPress(firm, estimator);
  ASSERT_TRUE(estimate && estimate->resolved);
  EXPECT_NEAR(estimate->stiffness_n_per_m / 1e3, 1.0, 0.1);
}

}  // namespace
}  // namespace bondline::contact
