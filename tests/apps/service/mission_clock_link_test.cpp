// The link that stamps mission time on the links below and reads the agents' clock.
#include "bondline/service/mission_clock_link.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace bondline::testing {
namespace {

// A link below that records the times it was stamped with and serves given states.
class RecordingLink final : public VehicleLink {
 public:
  void send(const SkillGoal& goal) override { sent.push_back(goal); }
  LinkInbox poll() override {
    LinkInbox inbox;
    inbox.states = std::move(next_states);
    next_states.clear();
    return inbox;
  }
  std::vector<SkillGoal> sent;
  std::vector<VehicleStateMessage> next_states;
};

VehicleStateMessage stateAt(const std::string& id, double time_s) {
  VehicleStateMessage state;
  state.vehicle_id = id;
  state.time_s = time_s;
  return state;
}

TEST(MissionClockLinkTest, GivenAMissionTimeThenEveryPollAndSendIsStampedWithIt) {
  RecordingLink inner;
  std::vector<double> stamps;
  service::MissionClockLink link(inner, [&](double now_s) { stamps.push_back(now_s); });
  link.setMissionTime(12.5);
  link.poll();
  SkillGoal goal;
  goal.vehicle_id = "sprayer";
  goal.goal_id = 3;
  link.setMissionTime(13.0);
  link.send(goal);
  ASSERT_EQ(stamps.size(), 2u);
  EXPECT_DOUBLE_EQ(stamps[0], 12.5);
  EXPECT_DOUBLE_EQ(stamps[1], 13.0);
  ASSERT_EQ(inner.sent.size(), 1u);
  EXPECT_EQ(inner.sent[0].goal_id, 3u);
}

TEST(MissionClockLinkTest, GivenStatesThenTheNewestStampOfTheLatestPollIsTheAgentClock) {
  RecordingLink inner;
  service::MissionClockLink link(inner, {});
  EXPECT_FALSE(link.latestAgentTime().has_value());
  inner.next_states = {stateAt("sprayer", 4.0), stateAt("manipulator", 4.05), stateAt("sprayer", NAN)};
  EXPECT_EQ(link.poll().states.size(), 3u) << "passed on untouched";
  EXPECT_DOUBLE_EQ(*link.latestAgentTime(), 4.05);
  link.poll();  // nothing new: the reading stays
  EXPECT_DOUBLE_EQ(*link.latestAgentTime(), 4.05);
  inner.next_states = {stateAt("sprayer", 0.2)};  // the sim restarted
  link.poll();
  EXPECT_DOUBLE_EQ(*link.latestAgentTime(), 0.2);
}

}  // namespace
}  // namespace bondline::testing
