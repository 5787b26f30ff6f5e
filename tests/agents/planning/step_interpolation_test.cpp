#include "bondline/agents/planning/step_interpolation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "bondline/core/random.hpp"

namespace bondline::planning {
namespace {

TEST(StepInterpolationTest, GivenAnyRampThenItIsMonotoneNeverOvershootsAndMovesAtTheRate) {
  RandomStream random(37, "step-ramp");
  for (int trial = 0; trial < 200; ++trial) {
    const double from = random.uniform(-10.0, 10.0);
    const double to = random.uniform(-10.0, 10.0);
    const double segment_start = random.uniform(0.0, 5.0);
    const double arrival = segment_start + random.uniform(0.0, 0.5);
    const double rate = random.uniform(1.0, 200.0);
    const auto ramp = planStepRamp(from, to, segment_start, arrival, rate);
    ASSERT_TRUE(ramp.ok()) << ramp.message();
    EXPECT_GE(ramp.value().start_time, segment_start) << "changes only on the final segment";
    EXPECT_GE(ramp.value().end_time, arrival);
    double previous = from;
    for (double t = segment_start - 0.1; t < ramp.value().end_time + 0.1; t += 1e-4) {
      const double value = ramp.value().value(t);
      ASSERT_GE(value, std::min(from, to)) << "trial " << trial;
      ASSERT_LE(value, std::max(from, to)) << "trial " << trial;
      ASSERT_GE((to - from) * (value - previous), 0.0) << "monotone, trial " << trial;
      previous = value;
      if (t > ramp.value().start_time + 1e-9 && t < ramp.value().end_time - 1e-9) {
        EXPECT_NEAR(std::fabs(ramp.value().velocity(t)), rate, 1e-6 * rate);
      }
    }
    EXPECT_EQ(ramp.value().value(segment_start - 1.0), from);
    EXPECT_EQ(ramp.value().value(ramp.value().end_time), to);
    EXPECT_EQ(ramp.value().velocity(ramp.value().end_time + 1.0), 0.0);
  }
}

TEST(StepInterpolationTest, GivenALongFinalSegmentThenTheStepHappensJustBeforeArrival) {
  const auto ramp = planStepRamp(0.0, 5.0, 2.0, 6.0);  // 5 N at the reference's 100 N/s: 50 ms
  ASSERT_TRUE(ramp.ok());
  EXPECT_DOUBLE_EQ(ramp.value().end_time, 6.0);
  EXPECT_DOUBLE_EQ(ramp.value().start_time, 6.0 - 0.05);
  EXPECT_NEAR(ramp.value().value(6.0 - 0.025), 2.5, 1e-12);
}

TEST(StepInterpolationTest, GivenAFinalSegmentShorterThanTheRampThenItStartsWithTheSegmentAndEndsLater) {
  const auto ramp = planStepRamp(0.5, 0.0, 3.0, 3.001, 10.0);  // beta 0.5 -> 0 at 10 /s takes 50 ms
  ASSERT_TRUE(ramp.ok());
  EXPECT_DOUBLE_EQ(ramp.value().start_time, 3.0);
  EXPECT_DOUBLE_EQ(ramp.value().end_time, 3.05);
  EXPECT_NEAR(ramp.value().velocity(3.02), -10.0, 1e-12);
}

TEST(StepInterpolationTest, GivenNoChangeThenTheValueIsConstant) {
  const auto ramp = planStepRamp(1.5, 1.5, 0.0, 2.0);
  ASSERT_TRUE(ramp.ok());
  for (const double t : {-1.0, 0.0, 1.0, 2.0, 3.0}) {
    EXPECT_EQ(ramp.value().value(t), 1.5);
    EXPECT_EQ(ramp.value().velocity(t), 0.0);
  }
}

TEST(StepInterpolationTest, GivenInvalidInputThenInvalidInput) {
  EXPECT_EQ(planStepRamp(0.0, 1.0, 0.0, 1.0, 0.0).code(), PlanningCode::invalid_input);
  EXPECT_EQ(planStepRamp(0.0, 1.0, 0.0, 1.0, -5.0).code(), PlanningCode::invalid_input);
  EXPECT_EQ(planStepRamp(0.0, 1.0, 2.0, 1.0).code(), PlanningCode::invalid_input);
  EXPECT_EQ(planStepRamp(0.0, std::numeric_limits<double>::infinity(), 0.0, 1.0).code(), PlanningCode::invalid_input);
}

}  // namespace
}  // namespace bondline::planning
