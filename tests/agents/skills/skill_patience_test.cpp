// The agent's bounded patience (SkillExecutor's failsafe) on the mock
// hardware pressed on a spring wall: with no orchestrator, a completed hold is
// followed by a detach the agent starts on its own exactly
// `contact.unattended_margin_s` after the hold ended, releasing the sensor; a
// bare contact is followed by one that keeps it; it never cuts a running
// hold short, never acts while an orchestrator is there, and a detach goal
// that arrives afterwards takes the agent's own detach over.
#include <gtest/gtest.h>

#include "skill_test_rig.hpp"

namespace bondline::skills {
namespace {

using testing::goalOf;
using testing::SkillRig;

constexpr double kMargin_s = 4.0;
constexpr double kHold_s = 3.0;
// The executor checks once per control tick (1 ms here): the detach starts
// within a tick of the deadline.
constexpr double kTickSlack_s = 2.0 * SkillRig::kDt;

testing::RigOptions withMargin() {
  testing::RigOptions options;
  options.skills.contact.unattended_margin_s = kMargin_s;
  return options;
}

class SkillPatienceTest : public ::testing::Test {
 protected:
  SkillPatienceTest() : rig(withMargin()) {
    wall.attach(rig);
    rig.hardware.setState(wall.standoffState(rig.setup, rig.skills.contact.standoff_m));
  }

  std::uint64_t pressOn() {
    SkillGoal contact = goalOf(SkillKind::contact);
    contact.target = wall.point;
    contact.normal = wall.normal;
    contact.force_n = 5.0;
    const auto done = rig.runGoal(contact, 30.0);
    EXPECT_TRUE(done && done->state == SkillState::succeeded);
    return done ? done->goal_id : 0;
  }
  std::optional<SkillStatus> holdFor(double duration_s) {
    SkillGoal hold = goalOf(SkillKind::hold);
    hold.force_n = 5.0;
    hold.duration_s = duration_s;
    return rig.runGoal(hold, duration_s + 5.0);
  }
  bool released() const {
    for (const testing::RecordedWrite& write : rig.hardware.writes()) {
      if (write.command.release_payload) return true;
    }
    return false;
  }

  SkillRig rig;
  testing::SpringWall wall;
};

TEST_F(SkillPatienceTest, GivenNoOrchestratorAfterACompletedHoldThenTheAgentDetachesOnItsOwnAtTheMarginLeavingTheSensor) {
  pressOn();
  const std::optional<SkillStatus> hold = holdFor(kHold_s);
  ASSERT_TRUE(hold && hold->state == SkillState::succeeded);
  const double hold_end_s = hold->agent_time_s;
  rig.agent.setSupervised(false);
  // Until the margin has passed it keeps pressing, and says nothing.
  rig.run(kMargin_s - 0.1);
  EXPECT_TRUE(rig.agent.executor().inContact());
  EXPECT_FALSE(rig.agent.executor().unattended());
  EXPECT_FALSE(released());
  ASSERT_TRUE(rig.runUntil([&] { return rig.agent.executor().unattended().has_value(); }, 1.0));
  const UnattendedDetach account = *rig.agent.executor().unattended();
  EXPECT_EQ(account.after_goal_id, hold->goal_id);
  EXPECT_EQ(account.after_kind, SkillKind::hold);
  EXPECT_DOUBLE_EQ(account.goal_end_s, hold_end_s);
  EXPECT_NEAR(account.start_s - hold_end_s, kMargin_s, kTickSlack_s);
  EXPECT_TRUE(account.released_payload);
  EXPECT_FALSE(account.end_s) << "still backing off";
  // Backed off by retract_m, hovering armed, the sensor left on the wall.
  ASSERT_TRUE(rig.runUntil([&] { return rig.agent.executor().unattended()->end_s.has_value(); }, 10.0));
  EXPECT_FALSE(rig.agent.executor().inContact());
  EXPECT_TRUE(released());
  EXPECT_FALSE(rig.agent.sensorOnRod());
  EXPECT_TRUE(rig.hardware.lastCommand().armed);
  const Vector3 backed_off = rig.hardware.state().pose.position;
  rig.run(2.0);
  EXPECT_LT((rig.hardware.state().pose.position - backed_off).norm(), 0.01) << "it hovers where it backed off";
  // The state carries the account for an orchestrator that comes back.
  const VehicleStateMessage state = rig.agent.state(rig.time());
  ASSERT_TRUE(state.unattended);
  EXPECT_EQ(state.unattended->after_goal_id, hold->goal_id);
  EXPECT_FALSE(state.in_contact);
  EXPECT_EQ(state.active_goal_id, hold->goal_id) << "the last goal it was given, for the re-attach";
}

TEST_F(SkillPatienceTest, GivenNoOrchestratorDuringTheHoldThenTheCureIsHeldInFullFirst) {
  pressOn();
  rig.agent.setSupervised(false);  // gone before the hold even ends
  const std::optional<SkillStatus> hold = holdFor(kMargin_s + kHold_s);
  ASSERT_TRUE(hold);
  EXPECT_EQ(hold->state, SkillState::succeeded) << "the failsafe defers while the hold runs";
  EXPECT_FALSE(rig.agent.executor().unattended());
  ASSERT_TRUE(rig.runUntil([&] { return rig.agent.executor().unattended().has_value(); }, kMargin_s + 1.0));
  EXPECT_NEAR(rig.agent.executor().unattended()->start_s - hold->agent_time_s, kMargin_s, kTickSlack_s);
}

TEST_F(SkillPatienceTest, GivenAnOrchestratorThereThenACompletedHoldKeepsPressingUntilItsNextGoal) {
  pressOn();
  ASSERT_TRUE(holdFor(kHold_s));
  rig.run(3.0 * kMargin_s);  // supervised: a paused mission keeps the press
  EXPECT_TRUE(rig.agent.executor().inContact());
  EXPECT_FALSE(rig.agent.executor().unattended());
  EXPECT_FALSE(released());
}

TEST_F(SkillPatienceTest, GivenNoOrchestratorAfterABareContactThenTheAgentDetachesKeepingTheSensor) {
  const std::uint64_t contact_id = pressOn();
  rig.agent.setSupervised(false);
  ASSERT_TRUE(rig.runUntil([&] { return rig.agent.executor().unattended().has_value(); }, kMargin_s + 1.0));
  EXPECT_EQ(rig.agent.executor().unattended()->after_goal_id, contact_id);
  EXPECT_EQ(rig.agent.executor().unattended()->after_kind, SkillKind::contact);
  EXPECT_FALSE(rig.agent.executor().unattended()->released_payload) << "nothing was bonded";
  ASSERT_TRUE(rig.runUntil([&] { return rig.agent.executor().unattended()->end_s.has_value(); }, 10.0));
  EXPECT_FALSE(rig.agent.executor().inContact());
  EXPECT_FALSE(released());
  EXPECT_TRUE(rig.agent.sensorOnRod());
}

TEST_F(SkillPatienceTest, GivenTheOrchestratorBackWithADetachThenTheGoalTakesTheAgentsDetachOverWithoutTouchingAgain) {
  pressOn();
  ASSERT_TRUE(holdFor(kHold_s));
  rig.agent.setSupervised(false);
  ASSERT_TRUE(rig.runUntil([&] { return rig.agent.executor().unattended().has_value(); }, kMargin_s + 1.0));
  ASSERT_TRUE(rig.runUntil([&] { return rig.agent.executor().unattended()->end_s.has_value(); }, 10.0));
  const Vector3 backed_off = rig.hardware.state().pose.position;
  rig.agent.setSupervised(true);
  SkillGoal detach = goalOf(SkillKind::detach);
  const std::optional<SkillStatus> done = rig.runGoal(detach, 1.0);
  ASSERT_TRUE(done);
  EXPECT_EQ(done->state, SkillState::succeeded);
  EXPECT_LT(done->agent_time_s - rig.statusesOf(done->goal_id).front().agent_time_s, 0.01) << "at once";
  EXPECT_LT((rig.hardware.state().pose.position - backed_off).norm(), 0.01) << "no second detach from the wall";
  EXPECT_FALSE(rig.agent.executor().inContact());
  EXPECT_TRUE(rig.agent.executor().unattended()) << "kept for the mission to read until another goal";
  // The next goal (the flight home): the account has been read.
  SkillGoal hover = goalOf(SkillKind::hover);
  hover.duration_s = 0.5;
  rig.submit(hover);
  EXPECT_FALSE(rig.agent.executor().unattended());
}

}  // namespace
}  // namespace bondline::skills
