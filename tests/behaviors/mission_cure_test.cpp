#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "bondline/behaviors/sensor_mount_mission.hpp"
#include "mission_test_support.hpp"

namespace bondline::behaviors {
namespace {

using testing::MissionHarness;
using testing::testPolicy;
using testing::testSpec;
using Strings = std::vector<std::string>;
using States = std::vector<MissionStatePath>;

std::vector<SkillGoal> goalsOfKind(const MissionHarness& harness, SkillKind kind) {
  std::vector<SkillGoal> found;
  for (const SkillGoal& goal : harness.dispatcher.goals) {
    if (goal.kind == kind && !goal.cancel) found.push_back(goal);
  }
  return found;
}

// The first step time at or after `time` (steps are k * 0.1 s).
double firstStepAtOrAfter(double time) {
  return std::ceil(time / MissionHarness::kStep - 1e-9) * MissionHarness::kStep;
}

TEST(MissionCureTest, GivenContactLostDuringTheCureThenItRecoversAndHoldsExactlyTheTimeStillOwed) {
  MissionHarness harness;
  ASSERT_TRUE(harness.runUntilState(MissionState::cure_hold));
  const double hold_started_on_agent = harness.now + MissionHarness::kStep;  // the agent starts it next step
  const double gap_start = harness.now + 10.05;
  harness.fleet.contact_gaps = {{gap_start, gap_start + 1.0}};
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::completed) << harness.mission->reason();
  const States tail(harness.visited.end() - 5, harness.visited.end());
  EXPECT_EQ(tail, (States{MissionState::cure_hold, MissionState::cure_recover, MissionState::cure_hold,
                          MissionState::detach, MissionState::completed}));

  const std::vector<SkillGoal> holds = goalsOfKind(harness, SkillKind::hold);
  ASSERT_EQ(holds.size(), 2U);
  EXPECT_EQ(holds[0].duration_s, 30.0);
  // The agent pressed from its start until the first step inside the gap; the
  // rest is owed, although its hold kept counting until it reported the loss.
  const double pressed = firstStepAtOrAfter(gap_start) - hold_started_on_agent;
  EXPECT_NEAR(holds[1].duration_s, 30.0 - pressed, 1e-9);
  EXPECT_EQ(holds[1].force_n, 5.0);
  // The re-seek is a contact at the same blob and force.
  const std::vector<SkillGoal> contacts = goalsOfKind(harness, SkillKind::contact);
  ASSERT_EQ(contacts.size(), 2U);
  EXPECT_TRUE(contacts[1].target.isApprox(contacts[0].target));
  EXPECT_EQ(contacts[1].force_n, 5.0);

  const CureProgress cure = harness.mission->report().cure;
  EXPECT_EQ(cure.contact_lost_count, 1);
  EXPECT_GT(cure.out_of_contact_s, 1.0);
  EXPECT_LT(cure.out_of_contact_s, 6.0);
  EXPECT_NEAR(*cure.deadline_s, *cure.start_s + 30.0 + 30.0 + cure.out_of_contact_s, 1e-9);
  EXPECT_EQ(cure.remaining_s, 0.0);
}

TEST(MissionCureTest, GivenTheAgentKeepsHoldingThroughALossThenTheDebounceOnStatesStartsTheRecovery) {
  MissionHarness harness;
  harness.fleet.hold_fails_on_contact_loss = false;
  ASSERT_TRUE(harness.runUntilState(MissionState::cure_hold));
  const double gap_start = harness.now + 8.05;
  harness.fleet.contact_gaps = {{gap_start, gap_start + 1.5}};
  ASSERT_TRUE(harness.runUntilState(MissionState::cure_recover));
  // First state without contact one step into the gap, then the 0.5 s debounce.
  EXPECT_NEAR(harness.now, firstStepAtOrAfter(gap_start) + MissionHarness::kStep + 0.5, 1e-9);
  EXPECT_EQ(harness.dispatcher.goals.back().kind, SkillKind::contact);
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::completed) << harness.mission->reason();
  EXPECT_EQ(harness.mission->report().cure.contact_lost_count, 1);
}

TEST(MissionCureTest, GivenABlipShorterThanTheDebounceThenTheCureGoesOnUntouched) {
  MissionHarness harness;
  harness.fleet.hold_fails_on_contact_loss = false;
  ASSERT_TRUE(harness.runUntilState(MissionState::cure_hold));
  harness.fleet.contact_gaps = {{harness.now + 8.05, harness.now + 8.25}};
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::completed);
  EXPECT_EQ(harness.mission->report().cure.contact_lost_count, 0);
  EXPECT_EQ(goalsOfKind(harness, SkillKind::hold).size(), 1U);
}

TEST(MissionCureTest, GivenMoreLossesThanRecoveriesAllowedThenTheMissionFailsCountingThem) {
  MissionSpec spec = testing::testSpec();
  spec.cure_s = 60.0;
  MissionPolicy policy = testing::testPolicy();
  policy.max_recoveries = 2;
  MissionHarness harness(spec, policy);
  ASSERT_TRUE(harness.runUntilState(MissionState::cure_hold));
  const double t = harness.now;
  harness.fleet.contact_gaps = {{t + 5.05, t + 6.05}, {t + 15.05, t + 16.05}, {t + 25.05, t + 26.05}};
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::failed);
  EXPECT_EQ(harness.mission->reason(), "cure: contact lost 3 times, more than the 2 recoveries allowed");
  EXPECT_EQ(harness.mission->report().cure.contact_lost_count, 2);
  EXPECT_EQ(harness.dispatcher.goals.back().kind, SkillKind::detach) << "failed in contact: detach first";
}

TEST(MissionCureTest, GivenContactCannotBeRegainedThenTheOutOfContactBudgetFailsTheMission) {
  MissionHarness harness;
  ASSERT_TRUE(harness.runUntilState(MissionState::cure_hold));
  const double gap_start = harness.now + 5.05;
  harness.fleet.contact_gaps = {{gap_start, gap_start + 500.0}};
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::failed);
  EXPECT_EQ(harness.mission->reason(), "cure: out of contact for more than 30 s in total");
  // 30 s after the first state that showed the loss.
  EXPECT_NEAR(harness.now, firstStepAtOrAfter(gap_start) + MissionHarness::kStep + 30.0, 1e-9);
}

TEST(MissionCureTest, GivenAHoldThatNeverReportsSuccessThenTheCureDeadlineFailsTheMission) {
  MissionHarness harness;
  harness.fleet.stuck.insert(SkillKind::hold);
  ASSERT_TRUE(harness.runUntilState(MissionState::cure_hold));
  const double cure_start = harness.now;
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::failed);
  EXPECT_EQ(harness.mission->reason().rfind("cure: the hold did not complete by its deadline", 0), 0U);
  EXPECT_NEAR(harness.now, cure_start + 30.0 + 30.0, 1e-9);
}

TEST(MissionCureTest, GivenAHoldFailingForAnotherReasonThenTheMissionFailsWithoutRecovering) {
  MissionHarness harness;
  harness.fleet.failures[SkillKind::hold] = "arm servo overheated";
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->reason(), "cure/hold: hold on manipulator failed: arm servo overheated");
  EXPECT_EQ(harness.mission->report().cure.contact_lost_count, 0);
}

// The resin's window (MissionPolicy::resin, from world.bond): 3-25 N, 5 s of
// interruption allowed in all.
MissionPolicy withResin() {
  MissionPolicy policy = testPolicy();
  policy.resin = {3.0, 25.0, 5.0};
  return policy;
}

TEST(MissionCureTest, GivenAPressThatSagsOutOfTheResinsWindowThenTheCureIsSpoiledOnceItsAllowanceIsSpentAndTheSensorComesHome) {
  MissionHarness harness(testSpec(), withResin());
  ASSERT_TRUE(harness.runUntilState(MissionState::cure_hold));
  const double sag_from = harness.now + 4.0;
  // The wrist sensor reads 1.2 N (the resin needs 3 N) from then on, in contact.
  harness.fleet.pressing_n = [sag_from](double now) { return now >= sag_from ? 1.2 : 5.0; };
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::failed);
  EXPECT_NE(harness.mission->reason().find("outside the resin's 3.0-25.0 N"), std::string::npos) << harness.mission->reason();
  const MissionReport report = harness.mission->report();
  // Each state stands for the 0.1 s since the one before: the allowance is
  // spent one step past 5 s of sag.
  EXPECT_NEAR(report.cure.outside_resin_window_s, 5.1, 1e-6);
  const PhaseRecord& last = report.phases.back();
  EXPECT_NEAR(last.end_s.value_or(harness.now), sag_from + 5.1, 0.15);
  // No bond to leave it on: the detach keeps the sensor.
  const std::vector<SkillGoal> detaches = goalsOfKind(harness, SkillKind::detach);
  ASSERT_EQ(detaches.size(), 1U);
  EXPECT_TRUE(detaches[0].keep_payload);
}

TEST(MissionCureTest, GivenAPauseDuringASagThenThePausedPressStillCountsAndTheResumeEndsTheSpoiledCure) {
  MissionHarness harness(testSpec(), withResin());
  ASSERT_TRUE(harness.runUntilState(MissionState::cure_hold));
  const double sag_from = harness.now + 1.0;
  harness.fleet.pressing_n = [sag_from](double now) { return now >= sag_from ? 1.2 : 5.0; };
  harness.runUntil([&] { return harness.now >= sag_from + 2.0; });
  ASSERT_TRUE(harness.mission->command(MissionCommand::pause()).ok());
  // Paused, the agent keeps pressing (and sagging): the resin's clock runs on.
  harness.runUntil([&] { return harness.now >= sag_from + 8.0; });
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::in_progress) << "a paused mission waits for its operator";
  EXPECT_GT(harness.mission->report().cure.outside_resin_window_s, 7.5);
  ASSERT_TRUE(harness.mission->command(MissionCommand::resume()).ok());
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::failed);
  EXPECT_NE(harness.mission->reason().find("the bond is spoiled"), std::string::npos) << harness.mission->reason();
}

TEST(MissionCureTest, GivenAPressInsideTheResinsWindowAndOneShortSagThenTheCureCompletesCountingTheSag) {
  MissionHarness harness(testSpec(), withResin());
  ASSERT_TRUE(harness.runUntilState(MissionState::cure_hold));
  const double sag_from = harness.now + 4.0;
  harness.fleet.pressing_n = [sag_from](double now) { return now >= sag_from && now < sag_from + 2.0 ? 30.0 : 5.0; };
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::completed) << harness.mission->reason();
  EXPECT_NEAR(harness.mission->report().cure.outside_resin_window_s, 2.0, 0.11) << "the 2 s above 25 N";
  const std::vector<SkillGoal> detaches = goalsOfKind(harness, SkillKind::detach);
  ASSERT_EQ(detaches.size(), 1U);
  EXPECT_FALSE(detaches[0].keep_payload) << "a completed cure releases the sensor";
}

TEST(MissionCureTest, GivenContactBeginsWhilePausedThenItCountsForTheWorklife) {
  MissionHarness harness;
  ASSERT_TRUE(harness.runUntilState(MissionState::contact));
  ASSERT_TRUE(harness.mission->command(MissionCommand::pause()).ok());
  harness.runUntil([&] { return harness.mission->report().results.contact_start_s.has_value(); }, 10.0);
  EXPECT_TRUE(harness.mission->paused());
  ASSERT_TRUE(harness.mission->report().results.contact_start_s.has_value());
  ASSERT_TRUE(harness.mission->command(MissionCommand::resume()).ok());
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::completed);
}

// A snapshot taken in this step, restored into a fresh mission: from then on
// both see the same messages and must send the same goals and end the same.
class MissionSnapshotTest : public ::testing::TestWithParam<MissionStatePath> {};

TEST_P(MissionSnapshotTest, GivenASnapshotInThisStepThenTheRestoredMissionBehavesIdentically) {
  // Runs are deterministic: a probe tells when the hold begins.
  MissionHarness probe;
  ASSERT_TRUE(probe.runUntilState(MissionState::cure_hold));
  const double hold_entered = probe.now;
  // A contact loss scripted for both, after the snapshot in the cure cases.
  MissionHarness harness;
  harness.fleet.contact_gaps = {{hold_entered + 12.05, hold_entered + 13.05}};
  const MissionStatePath step = GetParam();
  if (step == MissionState::paused) {
    ASSERT_TRUE(harness.runUntilState(MissionState::cure_hold));
    harness.runUntil([] { return false; }, 4.0);
    ASSERT_TRUE(harness.mission->command(MissionCommand::pause()).ok());
    harness.runUntil([] { return false; }, 2.0);
  } else {
    ASSERT_TRUE(harness.runUntilState(step));
    harness.runUntil([] { return false; }, step == MissionState::cure_hold ? 6.0 : 0.5);
    ASSERT_EQ(harness.mission->statePath(), step);
  }
  auto restored = MissionHarness::restoredFrom(harness);
  EXPECT_EQ(restored->mission->statePath(), harness.mission->statePath());
  EXPECT_EQ(restored->mission->snapshot(), harness.mission->snapshot());
  EXPECT_EQ(toJson(restored->mission->report()), toJson(harness.mission->report()));
  if (step == MissionState::paused) {
    ASSERT_TRUE(harness.mission->command(MissionCommand::resume()).ok());
    ASSERT_TRUE(restored->mission->command(MissionCommand::resume()).ok());
  }
  const std::size_t split = harness.dispatcher.goals.size();
  for (int i = 0; i < 3000 && !(harness.mission->finished() && restored->mission->finished()); ++i) {
    harness.step();
    restored->step();
    ASSERT_EQ(restored->mission->statePath(), harness.mission->statePath()) << "t = " << harness.now;
  }
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::completed) << harness.mission->reason();
  EXPECT_GT(harness.dispatcher.goals.size(), split) << "the run after the split did something";
  ASSERT_EQ(restored->dispatcher.goals.size(), harness.dispatcher.goals.size());
  for (std::size_t i = split; i < harness.dispatcher.goals.size(); ++i) {
    const SkillGoal& a = harness.dispatcher.goals[i];
    const SkillGoal& b = restored->dispatcher.goals[i];
    EXPECT_EQ(testing::describe(a), testing::describe(b));
    EXPECT_EQ(a.goal_id, b.goal_id);
    EXPECT_EQ(a.duration_s, b.duration_s);
    EXPECT_EQ(a.target, b.target);
  }
  EXPECT_EQ(toJson(restored->mission->report()), toJson(harness.mission->report()));
  EXPECT_EQ(restored->mission->snapshot(), harness.mission->snapshot());
  EXPECT_EQ(restored->visited, harness.visited);
}

INSTANTIATE_TEST_SUITE_P(Steps, MissionSnapshotTest,
                         ::testing::Values(MissionStatePath(MissionState::spray_spraying),
                                           MissionStatePath(MissionState::detect_lock),
                                           MissionStatePath(MissionState::approach),
                                           MissionStatePath(MissionState::cure_hold),
                                           MissionStatePath(MissionState::cure_recover),
                                           MissionStatePath(MissionState::paused)),
                         [](const ::testing::TestParamInfo<MissionStatePath>& info) {
                           std::string name = info.param.text();
                           for (char& c : name) c = c == '/' ? '_' : c;
                           return name;
                         });

TEST(MissionSnapshotTest, GivenABrokenSnapshotThenRestoreRefusesItSayingWhy) {
  MissionHarness harness;
  ASSERT_TRUE(harness.runUntilState(MissionState::cure_hold));
  const nlohmann::json good = harness.mission->snapshot();
  testing::RecordingDispatcher dispatcher;
  const auto refuse = [&](nlohmann::json snapshot, const std::string& expected) {
    const auto restored = SensorMountMission::restore(snapshot, dispatcher);
    ASSERT_FALSE(restored.ok());
    EXPECT_NE(restored.message().find(expected), std::string::npos) << restored.message();
  };
  nlohmann::json broken = good;
  broken["format"] = "something else";
  refuse(broken, "format");
  broken = good;
  broken["spec"]["force_n"] = 500.0;
  refuse(broken, "spec.force_n: must be within");
  broken = good;
  broken["policy"]["lock_detections"] = "three";
  refuse(broken, "policy.lock_detections: must be an integer");
  broken = good;
  broken["machine"]["active"] = "mission/active/cure/glue";
  refuse(broken, "unknown state mission/active/cure/glue");
  broken = good;
  broken["machine"]["context"]["manipulator"]["duty"] = "napping";
  refuse(broken, "context.manipulator.duty: unknown duty stage napping");
  broken = good;
  broken["machine"]["context"]["cure"]["remaining_s"] = "soon";
  refuse(broken, "context.cure.remaining_s: must be a finite number");
  broken = good;
  broken["machine"]["context"]["surprise"] = 1;
  refuse(broken, "context.surprise: unknown field");
  broken = good;
  broken["machine"]["context"]["sprayer"]["id"] = "other";
  refuse(broken, "vehicle ids differ");
  EXPECT_TRUE(dispatcher.goals.empty());
  EXPECT_TRUE(SensorMountMission::restore(good, dispatcher).ok());
}

}  // namespace
}  // namespace bondline::behaviors

namespace bondline::behaviors {
namespace {

// The manipulator's agent ended the cure on its own with no orchestrator
// there (a re-attached mission hears it from the agent's state, its hold's
// own status gone): the mission moves to its detach, takes the agent's times
// and says so; a state with an account for another goal changes nothing.
TEST(MissionCureTest, GivenTheAgentsAccountOfADetachOnItsOwnAfterTheHoldThenTheMissionDetachesWithThatReason) {
  testing::MissionHarness harness;
  ASSERT_TRUE(harness.runUntilState(MissionState::cure_hold));
  const std::vector<SkillGoal> holds = goalsOfKind(harness, SkillKind::hold);
  ASSERT_EQ(holds.size(), 1U);
  VehicleStateMessage state;
  state.vehicle_id = harness.mission->spec().manipulator_id;
  state.time_s = harness.now;
  state.pose.position = Vector3(5.0, 0.0, 3.0);
  state.armed = true;
  state.in_contact = false;
  state.active_goal_id = holds[0].goal_id;
  UnattendedDetach account;
  account.after_goal_id = holds[0].goal_id + 1000;  // not this mission's hold
  account.after_kind = SkillKind::hold;
  account.goal_end_s = harness.now + 0.01;
  account.start_s = harness.now + 0.02;
  account.released_payload = true;
  state.unattended = account;
  harness.mission->onVehicleState(state);
  EXPECT_EQ(harness.mission->statePath(), MissionState::cure_hold) << "another goal's account";

  account.after_goal_id = holds[0].goal_id;
  state.unattended = account;
  const std::size_t goals_before = harness.dispatcher.goals.size();
  harness.mission->onVehicleState(state);
  EXPECT_EQ(harness.mission->statePath(), MissionState::detach);
  const CureProgress cure = harness.mission->report().cure;
  ASSERT_TRUE(cure.end_s);
  EXPECT_DOUBLE_EQ(*cure.end_s, account.goal_end_s) << "the cure ended when the agent's hold did";
  EXPECT_DOUBLE_EQ(cure.remaining_s, 0.0);
  EXPECT_EQ(cure.contact_lost_count, 0) << "leaving the surface after the cure is no loss";
  EXPECT_NE(harness.mission->reason().find("detached on its own"), std::string::npos) << harness.mission->reason();
  ASSERT_GT(harness.dispatcher.goals.size(), goals_before);
  EXPECT_EQ(harness.dispatcher.goals.back().kind, SkillKind::detach) << "the goal that takes the agent's detach over";
}

}  // namespace
}  // namespace bondline::behaviors
