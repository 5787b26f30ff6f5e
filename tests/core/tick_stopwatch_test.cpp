#include "bondline/core/tick_stopwatch.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace bondline {
namespace {

TEST(TickStopwatchTest, GivenASleepBetweenTwoStampsThenTheirDifferenceIsItsWallTime) {
  const TickStopwatch stopwatch;
  const auto clock_start = std::chrono::steady_clock::now();
  const std::uint64_t start = stopwatch.stamp();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const std::uint64_t end = stopwatch.stamp();
  const double clock_ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - clock_start).count();
  const auto measured_ns = static_cast<double>(stopwatch.nanoseconds(start, end));
  // The steady_clock interval contains the stamped one, a few reads longer.
  EXPECT_GE(measured_ns, 20e6 * 0.99);
  EXPECT_LE(measured_ns, clock_ns * 1.01 + 1000.0);
}

TEST(TickStopwatchTest, GivenStampsInARowThenTheyNeverGoBack) {
  const TickStopwatch stopwatch;
  std::uint64_t previous = stopwatch.stamp();
  for (int i = 0; i < 10000; ++i) {
    const std::uint64_t now = stopwatch.stamp();
    ASSERT_GE(stopwatch.nanoseconds(previous, now), 0);
    previous = now;
  }
}

}  // namespace
}  // namespace bondline
