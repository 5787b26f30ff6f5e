#pragma once
// Mean, standard deviation and range of a signal smoothed by a moving mean of
// `window` samples, evaluated at every sample (once `window` have arrived).
//
// The contact statistics smooth the 1 kHz pressing force over 10 ms. Means over
// disjoint 10 ms blocks would make the figure depend on where the blocks fall
// against the agent's 100 Hz force loop, whose commands hold for 10 ms: blocks
// aligned with its ticks see each tick's force whole, blocks half a tick off
// average two of them. Which it is depends on the millisecond of the first
// touch: on contact_wall the hold's force std went from 0.076 to 0.081 N between
// the least and the most favourable alignment, more than the seeds' spread
// (docs/BENCHMARKS.md, issue 13). The moving mean at every sample sees every
// alignment: its std is the blocks' averaged over them.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace bondline::runner {

struct MovingMeanSummary {
  std::size_t count = 0;  // smoothed samples
  double mean = 0.0;
  double std = 0.0;
  double min = 0.0;
  double max = 0.0;
};

class MovingMeanStatistics {
 public:
  explicit MovingMeanStatistics(std::size_t window) : recent_(std::max<std::size_t>(1, window), 0.0) {}

  // Takes a sample into the moving mean; counts the mean in the statistics
  // when `counted` (the window of interest) and the mean is complete.
  void add(double value, bool counted) {
    recent_[next_] = value;
    next_ = (next_ + 1) % recent_.size();
    filled_ = std::min(filled_ + 1, recent_.size());
    if (!counted || filled_ < recent_.size()) return;
    double sum = 0.0;  // summed afresh: a running sum would drift over a long hold
    for (const double sample : recent_) sum += sample;
    const double smoothed = sum / static_cast<double>(recent_.size());
    sum_ += smoothed;
    squares_ += smoothed * smoothed;
    min_ = std::min(min_, smoothed);
    max_ = std::max(max_, smoothed);
    ++count_;
  }

  MovingMeanSummary summary() const {
    MovingMeanSummary summary;
    summary.count = count_;
    if (count_ == 0) return summary;
    const double n = static_cast<double>(count_);
    summary.mean = sum_ / n;
    summary.std = std::sqrt(std::max(0.0, squares_ / n - summary.mean * summary.mean));
    summary.min = min_;
    summary.max = max_;
    return summary;
  }

 private:
  std::vector<double> recent_;
  std::size_t next_ = 0;
  std::size_t filled_ = 0;
  std::size_t count_ = 0;
  double sum_ = 0.0;
  double squares_ = 0.0;
  double min_ = std::numeric_limits<double>::infinity();
  double max_ = -std::numeric_limits<double>::infinity();
};

}  // namespace bondline::runner
