// The two ends of the mission bus as the orchestrator and an agent's host use
// them (bus/bus_vehicle_link.hpp, bus/agent_bus_link.hpp), in one process on
// this process's own loopback-only domain: goals out to the one vehicle they
// name, statuses, detections and new states back, health from liveliness.
// Every wait is bounded (5 s) and every message counted.
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bondline/bus/agent_bus_link.hpp"
#include "bondline/bus/bus_participant.hpp"
#include "bondline/bus/bus_vehicle_link.hpp"
#include "bus/bus_test_support.hpp"

namespace {

using namespace bondline;
using namespace bondline::bus;
using bondline::bus::testing::pollUntil;
using bondline::bus::testing::testDomainId;

constexpr double kTimeout_s = 5.0;

VehicleStateMessage stateOf(const std::string& vehicle_id, double time_s) {
  VehicleStateMessage state;
  state.vehicle_id = vehicle_id;
  state.time_s = time_s;
  state.pose.position = Vector3(time_s, -1.0, 2.0);
  state.armed = true;
  return state;
}

SkillGoal goalFor(const std::string& vehicle_id, std::uint64_t goal_id) {
  SkillGoal goal;
  goal.vehicle_id = vehicle_id;
  goal.goal_id = goal_id;
  goal.kind = SkillKind::go_to;
  goal.target = Vector3(6.0, -1.5, 4.0);
  goal.yaw = 0.5;
  return goal;
}

class BusVehicleLinkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(pollUntil([&] { return manipulator_->connected() && link_.matchedAgents() == 1; }, kTimeout_s))
        << "the agent's end and the orchestrator's did not match within " << kTimeout_s << " s";
  }

  // Goals the manipulator's end received until `count` arrived or the timeout passed.
  std::vector<SkillGoal> goalsAtManipulator(std::size_t count) {
    std::vector<SkillGoal> goals;
    pollUntil(
        [&] {
          for (SkillGoal& goal : manipulator_->takeGoals()) goals.push_back(std::move(goal));
          return goals.size() >= count;
        },
        kTimeout_s);
    return goals;
  }

  // Polls the link (mission time advancing 10 ms a poll) until `done` holds
  // on everything polled so far; the agent republishes its state each poll
  // when `state_time_s` is set (states are best effort).
  bool pollLinkUntil(const std::function<bool(const LinkInbox&)>& done, std::optional<double> state_time_s = {}) {
    return pollUntil(
        [&] {
          if (state_time_s) EXPECT_TRUE(manipulator_->publish(stateOf("manipulator", *state_time_s)).ok());
          now_s_ += 0.01;
          link_.setTime(now_s_);
          LinkInbox inbox = link_.poll();
          for (auto& status : inbox.statuses) polled_.statuses.push_back(std::move(status));
          for (auto& state : inbox.states) polled_.states.push_back(std::move(state));
          for (auto& detection : inbox.detections) polled_.detections.push_back(std::move(detection));
          for (auto& id : inbox.alive_vehicles) polled_.alive_vehicles.push_back(std::move(id));
          for (auto& id : inbox.lost_vehicles) polled_.lost_vehicles.push_back(std::move(id));
          return done(polled_);
        },
        kTimeout_s, std::chrono::milliseconds(10));
  }

  BusDomain domain_{testDomainId()};
  BusParticipant orchestrator_{domain_, {"orchestrator"}};
  BusVehicleLink link_{orchestrator_};
  std::unique_ptr<AgentBusLink> manipulator_ = std::make_unique<AgentBusLink>(domain_, "manipulator");
  double now_s_ = 50.0;
  LinkInbox polled_;
};

TEST_F(BusVehicleLinkTest, GivenAGoalSentThenTheNamedAgentGetsItWithItsFieldsAndNothingIsRejected) {
  link_.send(goalFor("manipulator", 7));
  const std::vector<SkillGoal> goals = goalsAtManipulator(1);
  ASSERT_EQ(goals.size(), 1u);
  EXPECT_EQ(goals[0].goal_id, 7u);
  EXPECT_EQ(goals[0].kind, SkillKind::go_to);
  EXPECT_EQ(goals[0].target, Vector3(6.0, -1.5, 4.0));
  EXPECT_EQ(goals[0].yaw, 0.5);
  EXPECT_EQ(link_.rejectedGoals(), 0);
}

TEST_F(BusVehicleLinkTest, GivenGoalsForTwoVehiclesThenEachAgentGetsOnlyItsOwn) {
  AgentBusLink sprayer(domain_, "sprayer");
  ASSERT_TRUE(pollUntil([&] { return sprayer.connected() && link_.matchedAgents() == 2; }, kTimeout_s));
  link_.send(goalFor("sprayer", 1));
  link_.send(goalFor("manipulator", 2));
  link_.send(goalFor("sprayer", 3));
  // The manipulator's goal was sent after the sprayer's first: once it has
  // arrived, a sprayer goal that leaked through the filter would have too.
  const std::vector<SkillGoal> manipulator_goals = goalsAtManipulator(1);
  ASSERT_EQ(manipulator_goals.size(), 1u);
  EXPECT_EQ(manipulator_goals[0].goal_id, 2u);
  // The goal topic keeps the latest goal per vehicle (a newer goal replaces
  // one not yet taken), so the sprayer sees goal 3, and goal 1 only if it
  // polled in between; never the manipulator's.
  std::vector<SkillGoal> sprayer_goals;
  ASSERT_TRUE(pollUntil(
      [&] {
        for (SkillGoal& goal : sprayer.takeGoals()) sprayer_goals.push_back(std::move(goal));
        return !sprayer_goals.empty() && sprayer_goals.back().goal_id == 3u;
      },
      kTimeout_s));
  for (const SkillGoal& goal : sprayer_goals) {
    EXPECT_EQ(goal.vehicle_id, "sprayer");
    EXPECT_NE(goal.goal_id, 2u);
  }
  EXPECT_TRUE(manipulator_->takeGoals().empty());
}

TEST_F(BusVehicleLinkTest, GivenAnInvalidGoalThenItIsCountedRejectedAndNeverDelivered) {
  SkillGoal invalid = goalFor("manipulator", 1);
  invalid.target.z() = std::numeric_limits<double>::quiet_NaN();
  link_.send(invalid);
  EXPECT_EQ(link_.rejectedGoals(), 1);
  // Goals from one writer arrive in order: the valid one after it proves the
  // invalid one was not on its way.
  link_.send(goalFor("manipulator", 2));
  const std::vector<SkillGoal> goals = goalsAtManipulator(1);
  ASSERT_EQ(goals.size(), 1u);
  EXPECT_EQ(goals[0].goal_id, 2u);
  EXPECT_EQ(link_.rejectedGoals(), 1);
}

TEST_F(BusVehicleLinkTest, GivenStatusesAndADetectionFromTheAgentThenThePollsReturnThemInOrder) {
  for (const SkillState state : {SkillState::accepted, SkillState::running, SkillState::succeeded}) {
    SkillStatus status;
    status.vehicle_id = "manipulator";
    status.goal_id = 4;
    status.kind = SkillKind::hold;
    status.state = state;
    status.remaining_s = 12.5;
    ASSERT_TRUE(manipulator_->publish(status).ok());
  }
  DetectionMessage detection;
  detection.vehicle_id = "manipulator";
  detection.time_s = 3.0;
  detection.position = Vector3(6.5, -1.0, 3.0);
  detection.radius_m = 0.04;
  detection.locked = true;
  ASSERT_TRUE(manipulator_->publish(detection).ok());
  ASSERT_TRUE(pollLinkUntil([](const LinkInbox& inbox) { return inbox.statuses.size() >= 3 && !inbox.detections.empty(); }));
  ASSERT_EQ(polled_.statuses.size(), 3u);
  EXPECT_EQ(polled_.statuses[0].state, SkillState::accepted);
  EXPECT_EQ(polled_.statuses[1].state, SkillState::running);
  EXPECT_EQ(polled_.statuses[2].state, SkillState::succeeded);
  EXPECT_EQ(polled_.statuses[2].remaining_s, 12.5);
  ASSERT_EQ(polled_.detections.size(), 1u);
  EXPECT_EQ(polled_.detections[0].position, Vector3(6.5, -1.0, 3.0));
  EXPECT_EQ(polled_.detections[0].radius_m, 0.04);
  EXPECT_TRUE(polled_.detections[0].locked);
}

TEST_F(BusVehicleLinkTest, GivenTheAgentsStateThenItIsAliveAndEachStateIsPassedOnOnce) {
  ASSERT_TRUE(pollLinkUntil([](const LinkInbox& inbox) { return !inbox.states.empty(); }, 1.0));
  ASSERT_EQ(polled_.alive_vehicles, std::vector<std::string>{"manipulator"});
  // Republished with the same stamp, poll after poll: passed on once only.
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(manipulator_->publish(stateOf("manipulator", 1.0)).ok());
    link_.setTime(now_s_ += 0.01);
    EXPECT_TRUE(link_.poll().states.empty()) << "poll " << i;
  }
  ASSERT_TRUE(pollLinkUntil([](const LinkInbox& inbox) { return inbox.states.size() >= 2; }, 2.0));
  ASSERT_EQ(polled_.states.size(), 2u);
  EXPECT_EQ(polled_.states[0].time_s, 1.0);
  EXPECT_EQ(polled_.states[1].time_s, 2.0);
  EXPECT_EQ(polled_.states[1].pose.position, Vector3(2.0, -1.0, 2.0));
  EXPECT_TRUE(polled_.lost_vehicles.empty());
}

TEST_F(BusVehicleLinkTest, GivenANonFiniteTimeThenThePollIsCountedRefusedAndTheStateWaitsForAGoodOne) {
  ASSERT_TRUE(manipulator_->publish(stateOf("manipulator", 1.0)).ok());
  link_.setTime(std::numeric_limits<double>::quiet_NaN());
  const LinkInbox refused = link_.poll();
  EXPECT_TRUE(refused.states.empty());
  EXPECT_TRUE(refused.alive_vehicles.empty());
  EXPECT_EQ(link_.refusedHealthUpdates(), 1);
  ASSERT_TRUE(pollLinkUntil([](const LinkInbox& inbox) { return !inbox.states.empty(); }, 1.0));
  EXPECT_EQ(polled_.states[0].time_s, 1.0);
  EXPECT_EQ(link_.refusedHealthUpdates(), 1);
}

TEST_F(BusVehicleLinkTest, GivenTheAgentsEndClosedThenThePollReportsTheVehicleLost) {
  ASSERT_TRUE(pollLinkUntil([](const LinkInbox& inbox) { return !inbox.alive_vehicles.empty(); }, 1.0));
  manipulator_.reset();  // a clean exit: its state writer is deleted
  ASSERT_TRUE(pollLinkUntil([](const LinkInbox& inbox) { return !inbox.lost_vehicles.empty(); }))
      << "no loss reported within " << kTimeout_s << " s";
  EXPECT_EQ(polled_.lost_vehicles, std::vector<std::string>{"manipulator"});
  EXPECT_TRUE(pollUntil([&] { return link_.matchedAgents() == 0; }, kTimeout_s));
}

}  // namespace
