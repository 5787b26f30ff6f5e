#include "bondline/core/tick_stopwatch.hpp"

#include <chrono>

#ifdef BONDLINE_TICK_COUNTER
#include <cpuid.h>
#endif

namespace bondline {
namespace {

struct CounterRate {
  bool usable = false;
  double nanoseconds_per_count = 1.0;
};

#ifdef BONDLINE_TICK_COUNTER
// Invariant: the counter runs at one rate whatever the core's frequency and
// power state (CPUID 0x80000007, EDX bit 8); without it stamps are steady_clock's.
bool counterIsInvariant() {
  unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
  if (__get_cpuid_max(0x80000000, nullptr) < 0x80000007) return false;
  __get_cpuid(0x80000007, &eax, &ebx, &ecx, &edx);
  return (edx & (1u << 8)) != 0;
}

// The counter's rate over 0.2 ms of steady_clock: each end is a clock read
// between two counter reads, taken at their midpoint, so the error is a few
// tens of nanoseconds in 0.2 ms (1e-4), far below the 1 us bins it feeds.
CounterRate measureRate() {
  using Steady = std::chrono::steady_clock;
  const auto pair = [](Steady::time_point& clock) {
    const std::uint64_t before = __rdtsc();
    clock = Steady::now();
    const std::uint64_t after = __rdtsc();
    return before / 2 + after / 2;
  };
  Steady::time_point clock_start;
  Steady::time_point clock_end;
  const std::uint64_t count_start = pair(clock_start);
  while (Steady::now() - clock_start < std::chrono::microseconds(200)) {
  }
  const std::uint64_t count_end = pair(clock_end);
  const double nanoseconds = std::chrono::duration<double, std::nano>(clock_end - clock_start).count();
  if (count_end <= count_start || !(nanoseconds > 0.0)) return {};
  return {true, nanoseconds / static_cast<double>(count_end - count_start)};
}
#endif

CounterRate counterRate() {
#ifdef BONDLINE_TICK_COUNTER
  static const CounterRate rate = counterIsInvariant() ? measureRate() : CounterRate{};
  return rate;
#else
  return {};
#endif
}

}  // namespace

TickStopwatch::TickStopwatch() {
  const CounterRate rate = counterRate();
  uses_counter_ = rate.usable;
  nanoseconds_per_count_ = rate.usable ? rate.nanoseconds_per_count : 1.0;
}

}  // namespace bondline
