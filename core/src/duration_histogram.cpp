#include "bondline/core/duration_histogram.hpp"

#include <algorithm>

namespace bondline {

DurationHistogram::DurationHistogram(std::uint32_t range_us) : bins_(std::max<std::uint32_t>(range_us, 1) + 1, 0) {}

double DurationHistogram::percentileMicroseconds(double fraction) const {
  if (count_ == 0) return 0.0;
  // The smallest bin whose cumulative count reaches the fraction; a bin of
  // [k, k + 1) us reports its upper edge, so the figure is never optimistic.
  const auto wanted = static_cast<std::uint64_t>(fraction * static_cast<double>(count_) + 0.5);
  std::uint64_t cumulative = 0;
  for (std::size_t bin = 0; bin < bins_.size(); ++bin) {
    cumulative += bins_[bin];
    if (cumulative >= std::max<std::uint64_t>(wanted, 1)) {
      return bin + 1 == bins_.size() ? static_cast<double>(max_ns_) / 1000.0 : static_cast<double>(bin + 1);
    }
  }
  return static_cast<double>(max_ns_) / 1000.0;
}

DurationSummary DurationHistogram::summary() const {
  DurationSummary summary;
  summary.count = count_;
  if (count_ == 0) return summary;
  summary.p50_us = percentileMicroseconds(0.50);
  summary.p99_us = percentileMicroseconds(0.99);
  summary.max_us = static_cast<double>(max_ns_) / 1000.0;
  summary.mean_us = static_cast<double>(sum_ns_) / static_cast<double>(count_) / 1000.0;
  return summary;
}

}  // namespace bondline
