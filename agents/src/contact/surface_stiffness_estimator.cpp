#include "bondline/agents/contact/surface_stiffness_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bondline::contact {
namespace {

constexpr double kConfidenceSigmas = 2.0;  // ~95 %: the interval and the "resolved" test
constexpr double kCreepSigmas = 3.0;       // a creep warning is a false alarm in ~0.3 % of settled holds

}  // namespace

SurfaceStiffnessEstimator::SurfaceStiffnessEstimator(const SurfaceStiffnessEstimatorParameters& parameters)
    : parameters_(parameters) {}

void SurfaceStiffnessEstimator::reset() {
  approach_count_ = approach_next_ = 0;
  touch_.reset();
  onset_streak_ = 0;
  block_count_ = block_next_ = 0;
}

void SurfaceStiffnessEstimator::addApproachDepth(double time_s, double depth_m) {
  if (touch_ || !std::isfinite(time_s) || !std::isfinite(depth_m)) return;
  approach_time_[static_cast<std::size_t>(approach_next_)] = time_s;
  approach_depth_[static_cast<std::size_t>(approach_next_)] = depth_m;
  approach_next_ = (approach_next_ + 1) % kApproachCapacity;
  approach_count_ = std::min(approach_count_ + 1, kApproachCapacity);
}

void SurfaceStiffnessEstimator::addApproachForce(double time_s, double normal_force_n) {
  if (touch_ || !std::isfinite(time_s)) return;
  if (!(normal_force_n >= parameters_.onset_force_n)) {
    onset_streak_ = 0;
    return;
  }
  if (onset_streak_++ == 0) onset_start_s_ = time_s;
  if (onset_streak_ >= parameters_.onset_samples) fitTouch(onset_start_s_);
}

void SurfaceStiffnessEstimator::fitTouch(double touch_time_s) {
  // Least-squares line through the approach's last samples, in time relative
  // to the touch so that the intercept is the depth at the touch.
  int count = 0;
  double time_sum = 0.0, depth_sum = 0.0;
  const auto inWindow = [&](int i) {
    const double t = approach_time_[static_cast<std::size_t>(i)];
    return t <= touch_time_s && t >= touch_time_s - parameters_.approach_window_s;
  };
  for (int i = 0; i < approach_count_; ++i) {
    if (!inWindow(i)) continue;
    time_sum += approach_time_[static_cast<std::size_t>(i)] - touch_time_s;
    depth_sum += approach_depth_[static_cast<std::size_t>(i)];
    ++count;
  }
  if (count < 3) return;  // the next force sample tries again
  const double time_mean = time_sum / count;
  const double depth_mean = depth_sum / count;
  double time_spread = 0.0, covariance = 0.0;
  for (int i = 0; i < approach_count_; ++i) {
    if (!inWindow(i)) continue;
    const double t = approach_time_[static_cast<std::size_t>(i)] - touch_time_s - time_mean;
    time_spread += t * t;
    covariance += t * (approach_depth_[static_cast<std::size_t>(i)] - depth_mean);
  }
  if (!(time_spread > 0.0)) return;
  const double slope = covariance / time_spread;
  const double intercept = depth_mean - slope * time_mean;
  double residual_sum = 0.0;
  for (int i = 0; i < approach_count_; ++i) {
    if (!inWindow(i)) continue;
    const double t = approach_time_[static_cast<std::size_t>(i)] - touch_time_s;
    const double residual = approach_depth_[static_cast<std::size_t>(i)] - (intercept + slope * t);
    residual_sum += residual * residual;
  }
  const double residual_variance = residual_sum / (count - 2);
  touch_ = Touch{touch_time_s, intercept,
                 residual_variance * (1.0 / count + time_mean * time_mean / time_spread) +
                     parameters_.touch_line_error_m * parameters_.touch_line_error_m};
}

SurfaceStiffnessEstimator::Block& SurfaceStiffnessEstimator::holdBlock(double time_s) {
  const int newest = (block_next_ + kBlockCapacity - 1) % kBlockCapacity;
  if (block_count_ > 0 && time_s < blocks_[static_cast<std::size_t>(newest)].start_s + parameters_.block_s) {
    return blocks_[static_cast<std::size_t>(newest)];
  }
  // Blocks tile the hold from its first sample on, so a gap leaves empty ones out.
  const double start = block_count_ == 0
                           ? time_s
                           : blocks_[static_cast<std::size_t>(newest)].start_s +
                                 parameters_.block_s *
                                     std::floor((time_s - blocks_[static_cast<std::size_t>(newest)].start_s) /
                                                parameters_.block_s);
  Block& block = blocks_[static_cast<std::size_t>(block_next_)];
  block = Block{};
  block.start_s = start;
  block_next_ = (block_next_ + 1) % kBlockCapacity;
  block_count_ = std::min(block_count_ + 1, kBlockCapacity);
  return block;
}

void SurfaceStiffnessEstimator::addHoldDepth(double time_s, double depth_m) {
  if (!touch_ || !std::isfinite(time_s) || !std::isfinite(depth_m)) return;
  Block& block = holdBlock(time_s);
  const double travel = depth_m - touch_->depth_m;  // small numbers: the variance keeps its digits
  ++block.depth_count;
  block.depth_sum += travel;
  block.depth_square_sum += travel * travel;
}

void SurfaceStiffnessEstimator::addHoldForce(double time_s, double normal_force_n) {
  if (!touch_ || !std::isfinite(time_s) || !std::isfinite(normal_force_n)) return;
  Block& block = holdBlock(time_s);
  ++block.force_count;
  block.force_sum += normal_force_n;
}

std::optional<SurfaceStiffnessEstimate> SurfaceStiffnessEstimator::estimate() const {
  if (!touch_) return std::nullopt;
  // Complete blocks only (the newest may still be filling), the latest of them.
  const int complete = block_count_ - 1;
  const int wanted = std::max(1, static_cast<int>(std::lround(parameters_.end_window_s / parameters_.block_s)));
  const int used = std::min(complete, wanted);
  if (used < 1) return std::nullopt;
  const auto blockAt = [&](int age) -> const Block& {  // age 1 = the newest complete block
    return blocks_[static_cast<std::size_t>((block_next_ - 1 - age + 2 * kBlockCapacity) % kBlockCapacity)];
  };
  int depth_count = 0, force_count = 0;
  double depth_sum = 0.0, depth_square_sum = 0.0, force_sum = 0.0;
  for (int age = 1; age <= used; ++age) {
    const Block& block = blockAt(age);
    depth_count += block.depth_count;
    depth_sum += block.depth_sum;
    depth_square_sum += block.depth_square_sum;
    force_count += block.force_count;
    force_sum += block.force_sum;
  }
  if (depth_count < 2 || force_count < 1) return std::nullopt;
  const double force = force_sum / force_count;
  if (!(force >= parameters_.minimum_force_n)) return std::nullopt;
  const double travel = depth_sum / depth_count;
  // The scatter about the window's mean includes any creep: that only widens the interval.
  const double sample_variance =
      std::max(0.0, (depth_square_sum - depth_count * travel * travel) / (depth_count - 1));
  const double travel_variance = touch_->depth_variance + sample_variance / depth_count;

  SurfaceStiffnessEstimate result;
  result.travel_m = travel;
  result.travel_std_m = std::sqrt(travel_variance);
  result.force_n = force;
  const double pressed = force - parameters_.onset_force_n;
  result.compliance_m_per_n = travel / pressed;
  result.compliance_std_m_per_n = std::sqrt(travel_variance) / pressed;
  const double margin = kConfidenceSigmas * result.compliance_std_m_per_n;
  result.resolved = result.compliance_m_per_n > margin;
  result.lower_bound_n_per_m = 1.0 / (std::max(result.compliance_m_per_n, 0.0) + margin);
  result.upper_bound_n_per_m =
      result.resolved ? 1.0 / (result.compliance_m_per_n - margin) : std::numeric_limits<double>::infinity();
  result.stiffness_n_per_m = result.resolved ? 1.0 / result.compliance_m_per_n : result.lower_bound_n_per_m;
  // Creep: the oldest and newest blocks of the window against each other.
  if (used >= 2) {
    const Block& oldest = blockAt(used);
    const Block& newest = blockAt(1);
    if (oldest.depth_count > 0 && newest.depth_count > 0) {
      const double moved = newest.depth_sum / newest.depth_count - oldest.depth_sum / oldest.depth_count;
      const double noise = std::sqrt(sample_variance / oldest.depth_count + sample_variance / newest.depth_count);
      result.settled = std::abs(moved) <= std::max(parameters_.settled_fraction * std::abs(travel),
                                                   kCreepSigmas * noise);
    }
  }
  return result;
}

}  // namespace bondline::contact
