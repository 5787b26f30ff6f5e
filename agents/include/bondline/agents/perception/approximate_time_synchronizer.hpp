#pragma once
// Pairs two time-stamped streams (colour and depth of one RGB-D camera) like
// ROS message_filters' ApproximateTime policy, specialised to two streams:
// each message is used at most once, messages of a stream go out in stamp
// order, and a pair goes out only when no message still to come could form a
// closer one. Queues are bounded: the oldest message is dropped when full.
//
// Rule, applied while both queues hold a message: let `a` be the earlier of
// the two fronts and `b` the other front. Every later message of b's stream
// is later still, so b is a's closest partner. If the two are further apart
// than max_interval, a can never be paired: it is dropped (stale). If a's
// stream already holds a later message closer to b, a is dropped
// (superseded). If it holds a later message that is not closer, (a, b) is the
// pair. If it holds none yet, the pair waits for it, unless the stream's
// minimum frame period proves that no later message can be closer.
#include <cmath>
#include <concepts>
#include <cstdint>
#include <deque>
#include <limits>
#include <optional>
#include <utility>

#include "bondline/agents/perception/perception_parameters.hpp"
#include "bondline/agents/perception/perception_status.hpp"

namespace bondline::perception {

template <class Message>
concept Stamped = requires(const Message& message) {
  { message.stamp_s } -> std::convertible_to<double>;
};

struct SynchronizerCounters {
  std::uint64_t pairs = 0;           // pairs formed
  std::uint64_t dropped_first = 0;   // first-stream messages never paired (stale, superseded, overflow)
  std::uint64_t dropped_second = 0;
  std::uint64_t dropped_pairs = 0;   // ready pairs pushed out unread by newer ones
};

template <Stamped First, Stamped Second>
struct SynchronizedPair {
  First first;
  Second second;
  double spread_s() const { return std::abs(static_cast<double>(first.stamp_s) - second.stamp_s); }
};

template <Stamped First, Stamped Second>
class ApproximateTimeSynchronizer {
 public:
  using Pair = SynchronizedPair<First, Second>;

  explicit ApproximateTimeSynchronizer(const SynchronizerParameters& parameters)
      : max_interval_s_(parameters.max_interval_s),
        min_frame_period_s_(parameters.min_frame_period_s),
        queue_size_(parameters.queue_size < 1 ? 1 : static_cast<std::size_t>(parameters.queue_size)) {}

  // Stamps must be finite and strictly increasing within a stream; a rejected
  // message changes nothing.
  Status<PerceptionCode> pushFirst(First message) {
    return push(first_, last_first_stamp_, counters_.dropped_first, std::move(message));
  }
  Status<PerceptionCode> pushSecond(Second message) {
    return push(second_, last_second_stamp_, counters_.dropped_second, std::move(message));
  }

  // The oldest pair formed and not yet taken.
  std::optional<Pair> takePair() {
    if (ready_.empty()) return std::nullopt;
    Pair pair = std::move(ready_.front());
    ready_.pop_front();
    return pair;
  }

  std::size_t queuedFirst() const { return first_.size(); }
  std::size_t queuedSecond() const { return second_.size(); }
  const SynchronizerCounters& counters() const { return counters_; }

  void reset() {
    first_.clear();
    second_.clear();
    ready_.clear();
    last_first_stamp_ = last_second_stamp_ = -std::numeric_limits<double>::infinity();
    counters_ = {};
  }

 private:
  template <class Message>
  Status<PerceptionCode> push(std::deque<Message>& queue, double& last_stamp, std::uint64_t& dropped,
                              Message message) {
    const double stamp = message.stamp_s;
    if (!std::isfinite(stamp)) return failure(PerceptionCode::invalid_input, "non-finite stamp");
    if (stamp <= last_stamp) return failure(PerceptionCode::out_of_order);
    last_stamp = stamp;
    if (queue.size() >= queue_size_) {
      queue.pop_front();
      ++dropped;
    }
    queue.push_back(std::move(message));
    match();
    return {};
  }

  enum class Decision { pair, drop_earlier, wait };

  // `earlier` holds the earlier front; `other_stamp` is the other front's stamp.
  template <class Message>
  Decision decide(const std::deque<Message>& earlier, double other_stamp) const {
    const double front_stamp = earlier.front().stamp_s;
    const double gap = other_stamp - front_stamp;
    if (gap > max_interval_s_) return Decision::drop_earlier;
    if (earlier.size() >= 2) {
      return std::abs(static_cast<double>(earlier[1].stamp_s) - other_stamp) < gap ? Decision::drop_earlier
                                                                                   : Decision::pair;
    }
    // The next message comes at front + min period or later; it is closer
    // only if it comes before other_stamp + gap.
    return front_stamp + min_frame_period_s_ >= other_stamp + gap ? Decision::pair : Decision::wait;
  }

  void match() {
    while (!first_.empty() && !second_.empty()) {
      const double first_stamp = first_.front().stamp_s;
      const double second_stamp = second_.front().stamp_s;
      const bool first_is_earlier = first_stamp <= second_stamp;
      const Decision decision =
          first_is_earlier ? decide(first_, second_stamp) : decide(second_, first_stamp);
      if (decision == Decision::wait) return;
      if (decision == Decision::drop_earlier) {
        if (first_is_earlier) {
          first_.pop_front();
          ++counters_.dropped_first;
        } else {
          second_.pop_front();
          ++counters_.dropped_second;
        }
        continue;
      }
      if (ready_.size() >= queue_size_) {
        ready_.pop_front();
        ++counters_.dropped_pairs;
      }
      ready_.push_back(Pair{std::move(first_.front()), std::move(second_.front())});
      first_.pop_front();
      second_.pop_front();
      ++counters_.pairs;
    }
  }

  double max_interval_s_;
  double min_frame_period_s_;
  std::size_t queue_size_;
  std::deque<First> first_;
  std::deque<Second> second_;
  std::deque<Pair> ready_;
  double last_first_stamp_ = -std::numeric_limits<double>::infinity();
  double last_second_stamp_ = -std::numeric_limits<double>::infinity();
  SynchronizerCounters counters_;
};

}  // namespace bondline::perception
