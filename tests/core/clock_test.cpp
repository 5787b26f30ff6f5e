#include "bondline/core/clock.hpp"

#include <gtest/gtest.h>

namespace bondline {
namespace {

TEST(ClockTest, GivenSimulationClockWhenAdvancedAnHourAtOneKilohertzThenNoDrift) {
  SimulationClock clock;
  const std::int64_t step = secondsToNanoseconds(0.001);
  for (int i = 0; i < 3600 * 1000; ++i) clock.advance(step);
  EXPECT_EQ(clock.nowNanoseconds(), std::int64_t{3600} * 1000000000);
  EXPECT_DOUBLE_EQ(clock.nowSeconds(), 3600.0);
}

TEST(ClockTest, GivenSteadyClockThenTimeNeverGoesBack) {
  const SteadyClock clock;
  double previous = clock.nowSeconds();
  EXPECT_GE(previous, 0.0);
  for (int i = 0; i < 1000; ++i) {
    const double now = clock.nowSeconds();
    ASSERT_GE(now, previous);
    previous = now;
  }
}

TEST(ClockTest, BothAreClocks) {
  SimulationClock simulation;
  simulation.advance(secondsToNanoseconds(2.5));
  const Clock& as_clock = simulation;
  EXPECT_DOUBLE_EQ(as_clock.nowSeconds(), 2.5);
}

}  // namespace
}  // namespace bondline
