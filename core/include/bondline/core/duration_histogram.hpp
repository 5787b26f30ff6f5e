#pragma once
// Wall-clock durations of a repeated step (an agent's control tick), kept as
// a histogram of 1 us bins so that a run of any length costs the same memory:
// percentiles to the microsecond, the maximum exact.
#include <algorithm>
#include <cstdint>
#include <vector>

namespace bondline {

struct DurationSummary {
  std::uint64_t count = 0;
  double p50_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
  double mean_us = 0.0;
};

class DurationHistogram {
 public:
  // Durations past `range_us` share the last bin (the maximum stays exact).
  explicit DurationHistogram(std::uint32_t range_us = 20000);
  // In the header: it runs after every agent tick, and a call was a good
  // part of its cost.
  void add(std::int64_t duration_ns) {
    const std::int64_t clamped = std::max<std::int64_t>(duration_ns, 0);
    const auto bin = std::min<std::size_t>(static_cast<std::size_t>(clamped / 1000), bins_.size() - 1);
    ++bins_[bin];
    ++count_;
    max_ns_ = std::max(max_ns_, clamped);
    sum_ns_ += clamped;
  }
  DurationSummary summary() const;
  std::uint64_t count() const { return count_; }

 private:
  double percentileMicroseconds(double fraction) const;

  std::vector<std::uint64_t> bins_;
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
  // Exact in integers (2^63 ns is 292 years of ticks), and no x87 arithmetic per tick.
  std::int64_t sum_ns_ = 0;
};

}  // namespace bondline
