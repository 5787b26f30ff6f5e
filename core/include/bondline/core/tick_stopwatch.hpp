#pragma once
// Stamps for timing short steps, such as an agent's control tick (about a
// microsecond), cheaper than a steady_clock read. On x86-64 with an invariant
// time-stamp counter a stamp is the counter itself (about 11 ns a read on the
// reference VM, against 25 ns for steady_clock over kvm-clock: at three reads
// per physics step that was 2 % of a scripted run). The counter's rate is
// measured once per process against steady_clock (about 0.2 ms) and turns a
// difference of stamps into nanoseconds. Elsewhere a stamp is steady_clock's
// nanoseconds. Only differences of stamps mean anything. The counter read is
// not serialising: a stamp may move by some tens of cycles against the work
// around it, far below the 1 us bins of the tick histogram.
#include <chrono>
#include <cstdint>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <x86intrin.h>
#define BONDLINE_TICK_COUNTER 1
#endif

namespace bondline {

class TickStopwatch {
 public:
  TickStopwatch();  // the first in a process measures the counter's rate

  std::uint64_t stamp() const {
#ifdef BONDLINE_TICK_COUNTER
    if (uses_counter_) return __rdtsc();
#endif
    return static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
            .count());
  }
  // Nanoseconds from one stamp to a later one (0 if `to` is the earlier: the
  // counters of two cores may differ by a little after a migration).
  std::int64_t nanoseconds(std::uint64_t from, std::uint64_t to) const {
    return to > from ? static_cast<std::int64_t>(static_cast<double>(to - from) * nanoseconds_per_count_) : 0;
  }
 private:
  bool uses_counter_;
  double nanoseconds_per_count_;
};

}  // namespace bondline
