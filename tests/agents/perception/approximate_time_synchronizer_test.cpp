#include "bondline/agents/perception/approximate_time_synchronizer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "bondline/core/random.hpp"

namespace bondline::perception {
namespace {

struct Message {
  double stamp_s = 0.0;
  int id = 0;
};

using Synchronizer = ApproximateTimeSynchronizer<Message, Message>;
using Pair = Synchronizer::Pair;

SynchronizerParameters parameters(double max_interval_s = 0.015, int queue_size = 5, double min_period_s = 0.0) {
  SynchronizerParameters p;
  p.max_interval_s = max_interval_s;
  p.queue_size = queue_size;
  p.min_frame_period_s = min_period_s;
  return p;
}

std::vector<Pair> drain(Synchronizer& synchronizer) {
  std::vector<Pair> pairs;
  while (auto pair = synchronizer.takePair()) pairs.push_back(*pair);
  return pairs;
}

TEST(ApproximateTimeSynchronizerTest, GivenDepthThreeMillisecondsAfterColourThenFramesPairByIndex) {
  Synchronizer synchronizer(parameters());
  std::vector<Pair> pairs;
  for (int k = 0; k < 10; ++k) {
    const double t = k / 30.0;
    ASSERT_TRUE(synchronizer.pushFirst(Message{t, k}).ok());
    ASSERT_TRUE(synchronizer.pushSecond(Message{t + 0.003, k}).ok());
    for (const Pair& pair : drain(synchronizer)) pairs.push_back(pair);
  }
  // Without a known frame period the last pair waits for the next colour frame.
  ASSERT_EQ(pairs.size(), 9u);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    EXPECT_EQ(pairs[i].first.id, static_cast<int>(i));
    EXPECT_EQ(pairs[i].second.id, static_cast<int>(i));
    EXPECT_NEAR(pairs[i].spread_s(), 0.003, 1e-12);
  }
  EXPECT_EQ(synchronizer.counters().dropped_first, 0u);
  EXPECT_EQ(synchronizer.counters().dropped_second, 0u);
}

TEST(ApproximateTimeSynchronizerTest, GivenAMinimumFramePeriodThenAPairGoesOutAtOnce) {
  Synchronizer synchronizer(parameters(0.015, 5, 0.025));
  ASSERT_TRUE(synchronizer.pushFirst(Message{1.0, 7}).ok());
  EXPECT_FALSE(synchronizer.takePair().has_value());
  ASSERT_TRUE(synchronizer.pushSecond(Message{1.004, 7}).ok());
  const auto pair = synchronizer.takePair();
  ASSERT_TRUE(pair.has_value());
  EXPECT_EQ(pair->first.id, 7);
  EXPECT_EQ(pair->second.id, 7);
}

TEST(ApproximateTimeSynchronizerTest, GivenALostDepthFrameThenItsColourFrameIsDroppedAsStale) {
  Synchronizer synchronizer(parameters());
  std::vector<Pair> pairs;
  for (int k = 0; k < 6; ++k) {
    const double t = k / 30.0;
    ASSERT_TRUE(synchronizer.pushFirst(Message{t, k}).ok());
    if (k != 2) {
      ASSERT_TRUE(synchronizer.pushSecond(Message{t + 0.002, k}).ok());
    }
    for (const Pair& pair : drain(synchronizer)) pairs.push_back(pair);
  }
  ASSERT_EQ(pairs.size(), 4u);  // 0, 1, 3, 4; 5 waits
  const int expected[] = {0, 1, 3, 4};
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    EXPECT_EQ(pairs[i].first.id, expected[i]);
    EXPECT_EQ(pairs[i].second.id, expected[i]);
  }
  EXPECT_EQ(synchronizer.counters().dropped_first, 1u);
  EXPECT_EQ(synchronizer.counters().dropped_second, 0u);
}

TEST(ApproximateTimeSynchronizerTest, GivenTwoDepthFramesNearOneColourFrameThenTheCloserIsPaired) {
  Synchronizer synchronizer(parameters(0.015));
  ASSERT_TRUE(synchronizer.pushSecond(Message{0.990, 1}).ok());  // 10 ms early
  ASSERT_TRUE(synchronizer.pushFirst(Message{1.000, 1}).ok());
  ASSERT_TRUE(synchronizer.pushSecond(Message{1.002, 2}).ok());  // 2 ms late: closer
  ASSERT_TRUE(synchronizer.pushFirst(Message{1.033, 2}).ok());
  const auto pair = synchronizer.takePair();
  ASSERT_TRUE(pair.has_value());
  EXPECT_EQ(pair->first.id, 1);
  EXPECT_EQ(pair->second.id, 2);
  EXPECT_EQ(synchronizer.counters().dropped_second, 1u);  // the early one, superseded
}

TEST(ApproximateTimeSynchronizerTest, GivenFramesFartherApartThanTheIntervalThenNothingIsPaired) {
  Synchronizer synchronizer(parameters(0.010));
  for (int k = 0; k < 5; ++k) {
    ASSERT_TRUE(synchronizer.pushFirst(Message{k * 0.1, k}).ok());
    ASSERT_TRUE(synchronizer.pushSecond(Message{k * 0.1 + 0.05, k}).ok());
  }
  EXPECT_FALSE(synchronizer.takePair().has_value());
  EXPECT_EQ(synchronizer.counters().pairs, 0u);
  EXPECT_GE(synchronizer.counters().dropped_first + synchronizer.counters().dropped_second, 8u);
}

TEST(ApproximateTimeSynchronizerTest, GivenOnlyColourFramesThenTheQueueStaysBoundedAndCountsDrops) {
  Synchronizer synchronizer(parameters(0.015, 3));
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(synchronizer.pushFirst(Message{k / 30.0, k}).ok());
  EXPECT_EQ(synchronizer.queuedFirst(), 3u);
  EXPECT_EQ(synchronizer.counters().dropped_first, 7u);
}

TEST(ApproximateTimeSynchronizerTest, GivenOutOfOrderOrNonFiniteStampsThenTheyAreRejectedAndNothingChanges) {
  Synchronizer synchronizer(parameters());
  EXPECT_EQ(synchronizer.pushFirst(Message{1.0, 1}).code(), PerceptionCode::ok);
  EXPECT_EQ(synchronizer.pushFirst(Message{0.9, 2}).code(), PerceptionCode::out_of_order);
  EXPECT_EQ(synchronizer.pushFirst(Message{1.0, 3}).code(), PerceptionCode::out_of_order);
  EXPECT_EQ(synchronizer.pushSecond(Message{std::numeric_limits<double>::quiet_NaN(), 4}).code(),
            PerceptionCode::invalid_input);
  EXPECT_EQ(synchronizer.queuedFirst(), 1u);
  EXPECT_EQ(synchronizer.queuedSecond(), 0u);
}

// Seeded jittered streams with random losses: every pair within the interval,
// each message used at most once, pairs in order, and every message pushed is
// paired, dropped or still queued.
TEST(ApproximateTimeSynchronizerTest, GivenRandomJitterAndLossesThenThePairingInvariantsHold) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    RandomStream random(seed, "synchronizer-test");
    Synchronizer synchronizer(parameters(0.012, 4));
    std::vector<Pair> pairs;
    int pushed_first = 0, pushed_second = 0;
    for (int k = 0; k < 300; ++k) {
      const double t = k / 30.0 + random.uniform(0.0, 0.004);
      const double depth_t = t + random.uniform(-0.006, 0.006);
      const bool color_first = random.uniform(0.0, 1.0) < 0.5;
      const bool lose_color = random.uniform(0.0, 1.0) < 0.1;
      const bool lose_depth = random.uniform(0.0, 1.0) < 0.1;
      if (color_first && !lose_color) pushed_first += synchronizer.pushFirst(Message{t, k}).ok();
      if (!lose_depth) pushed_second += synchronizer.pushSecond(Message{depth_t, k}).ok();
      if (!color_first && !lose_color) pushed_first += synchronizer.pushFirst(Message{t, k}).ok();
      for (const Pair& pair : drain(synchronizer)) pairs.push_back(pair);
    }
    ASSERT_GT(pairs.size(), 200u) << "seed " << seed;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      EXPECT_LE(pairs[i].spread_s(), 0.012 + 1e-12) << "seed " << seed;
      // Frames of one exposure are 6 ms apart at most, the next exposure ~27 ms: always the same index.
      EXPECT_EQ(pairs[i].first.id, pairs[i].second.id) << "seed " << seed;
      if (i > 0) {
        EXPECT_GT(pairs[i].first.stamp_s, pairs[i - 1].first.stamp_s);
        EXPECT_GT(pairs[i].second.stamp_s, pairs[i - 1].second.stamp_s);
      }
    }
    const SynchronizerCounters& counters = synchronizer.counters();
    EXPECT_EQ(counters.pairs, pairs.size());
    EXPECT_EQ(pairs.size() + counters.dropped_first + synchronizer.queuedFirst(), static_cast<std::size_t>(pushed_first));
    EXPECT_EQ(pairs.size() + counters.dropped_second + synchronizer.queuedSecond(),
              static_cast<std::size_t>(pushed_second));
  }
}

}  // namespace
}  // namespace bondline::perception
