#pragma once
// Wall-clock durations of a repeated step (an agent's control tick), kept as
// a histogram of 1 us bins so that a run of any length costs the same memory:
// percentiles to the microsecond, the maximum exact.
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
  void add(std::int64_t duration_ns);
  DurationSummary summary() const;
  std::uint64_t count() const { return count_; }

 private:
  double percentileMicroseconds(double fraction) const;

  std::vector<std::uint64_t> bins_;
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
  long double sum_ns_ = 0.0L;
};

}  // namespace bondline
