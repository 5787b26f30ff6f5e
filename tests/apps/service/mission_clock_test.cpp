// The mission clock: from the agents' clock, never backwards, continuing the journal's time.
#include "bondline/service/mission_clock.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "bondline/core/random.hpp"

namespace bondline::service {
namespace {

TEST(MissionClockTest, GivenAFreshJournalThenMissionTimeIsTheAgentClock) {
  MissionClock clock(0.0);
  EXPECT_DOUBLE_EQ(clock.now(), 0.0);
  EXPECT_DOUBLE_EQ(clock.onAgentTime(0.01), 0.01);
  EXPECT_DOUBLE_EQ(clock.onAgentTime(12.5), 12.5);
  EXPECT_DOUBLE_EQ(*clock.offset(), 0.0);
}

TEST(MissionClockTest, GivenANewWorldAfterARestartThenTimeContinuesFromTheJournal) {
  MissionClock clock(340.0);  // the journal's last mission time
  EXPECT_DOUBLE_EQ(clock.onAgentTime(0.01), 340.0);
  EXPECT_DOUBLE_EQ(clock.onAgentTime(10.01), 350.0);
}

TEST(MissionClockTest, GivenAgentsThatKeptRunningThenTheirClockIsUsedAsItIs) {
  MissionClock clock(340.0);  // the sim went on while the service was down
  EXPECT_DOUBLE_EQ(clock.onAgentTime(352.0), 352.0);
  EXPECT_DOUBLE_EQ(*clock.offset(), 0.0);
}

TEST(MissionClockTest, GivenTheSimRestartedThenANewOffsetKeepsTimeGoingForward) {
  MissionClock clock(0.0);
  clock.onAgentTime(100.0);
  EXPECT_DOUBLE_EQ(clock.onAgentTime(0.5), 100.0) << "the new clock starts where the old one was";
  EXPECT_DOUBLE_EQ(clock.onAgentTime(2.5), 102.0);
}

TEST(MissionClockTest, GivenNonFiniteOrSlightlyEarlierReadingsThenTimeNeverGoesBack) {
  MissionClock clock(5.0);
  EXPECT_DOUBLE_EQ(clock.onAgentTime(NAN), 5.0);
  EXPECT_FALSE(clock.offset().has_value());
  clock.onAgentTime(10.0);
  EXPECT_DOUBLE_EQ(clock.onAgentTime(9.9), 10.0) << "a late sample from another vehicle";
  EXPECT_DOUBLE_EQ(clock.onAgentTime(10.2), 10.2);
}

TEST(MissionClockTest, GivenRandomReadingsThenMissionTimeIsMonotonic) {
  RandomStream random(7, "mission_clock");
  MissionClock clock(random.uniform(0.0, 100.0));
  double previous = clock.now();
  double agent = 0.0;
  for (int i = 0; i < 10000; ++i) {
    agent = random.uniform(0.0, 1.0) < 0.01 ? random.uniform(0.0, 5.0) : agent + random.uniform(-0.05, 0.2);
    const double now = clock.onAgentTime(agent);
    ASSERT_GE(now, previous);
    previous = now;
  }
}

}  // namespace
}  // namespace bondline::service
