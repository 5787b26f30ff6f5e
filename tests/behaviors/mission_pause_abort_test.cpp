#include <gtest/gtest.h>

#include <ostream>

#include "bondline/behaviors/sensor_mount_mission.hpp"
#include "mission_test_support.hpp"

namespace bondline::behaviors {
namespace {

using testing::MissionHarness;
using Strings = std::vector<std::string>;

// Drives a fresh mission into `step` and `extra_s` beyond. cure/recover needs a
// loss of contact: one is scripted 5 s into the hold, lasting 3 s.
void driveTo(MissionHarness& harness, MissionStatePath step, double extra_s = 0.0) {
  if (step != MissionState::preflight) {
    if (step == MissionState::cure_recover) {
      ASSERT_TRUE(harness.runUntilState(MissionState::cure_hold));
      harness.fleet.contact_gaps = {{harness.now + 5.05, harness.now + 8.05}};
    }
    ASSERT_TRUE(harness.runUntilState(step)) << step;
  }
  if (extra_s > 0.0) harness.runUntil([] { return false; }, extra_s);
  ASSERT_EQ(harness.mission->statePath(), step);
}

struct AbortCase {
  MissionStatePath step;
  Strings sent_at_abort;  // goals sent by the abort itself
  DutyStage manipulator_duty_after;
  friend void PrintTo(const AbortCase& c, std::ostream* os) { *os << c.step.text(); }
};

class MissionAbortTest : public ::testing::TestWithParam<AbortCase> {};

TEST_P(MissionAbortTest, GivenAnAbortInThisStepThenTheVehiclesAreMadeSafeAndTheOutcomeIsAborted) {
  const AbortCase& c = GetParam();
  MissionHarness harness;
  driveTo(harness, c.step);
  const std::size_t before = harness.dispatcher.goals.size();
  ASSERT_TRUE(harness.mission->command(MissionCommand::abort("operator test")).ok());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::aborted);
  EXPECT_EQ(harness.mission->reason(), "operator test");
  EXPECT_EQ(harness.mission->statePath(), MissionState::aborted);
  EXPECT_EQ(harness.goalsSince(before), c.sent_at_abort);
  const MissionReport report = harness.mission->report();
  for (const PhaseRecord& phase : report.phases) EXPECT_TRUE(phase.end_s.has_value()) << missionPhaseName(phase.phase);
  EXPECT_EQ(report.phases.back().end_s, harness.now);

  // Afterwards every vehicle that flew goes home and lands, whatever it did first.
  ASSERT_TRUE(harness.runUntilVehiclesHome());
  EXPECT_EQ(harness.duty(VehicleType::manipulator), c.manipulator_duty_after);
  const Strings after = harness.goalsSince(before);
  if (c.manipulator_duty_after == DutyStage::landed) {
    ASSERT_GE(after.size(), 2U);
    EXPECT_EQ(after.back(), "manipulator land");
  }
  if (c.step == MissionState::cure_hold || c.step == MissionState::cure_recover || c.step == MissionState::detach) {
    const Strings tail(after.end() - 2, after.end());
    EXPECT_EQ(tail, (Strings{"manipulator go_to", "manipulator land"}));
  }
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::aborted);
}

INSTANTIATE_TEST_SUITE_P(EveryStep, MissionAbortTest,
                         ::testing::Values(AbortCase{MissionState::preflight, {}, DutyStage::idle},
                                           AbortCase{MissionState::spray_transit, {"sprayer go_to"}, DutyStage::idle},
                                           AbortCase{MissionState::spray_spraying, {"sprayer go_to"}, DutyStage::idle},
                                           AbortCase{MissionState::spray_clear, {"sprayer go_to"}, DutyStage::idle},
                                           AbortCase{MissionState::detect_transit, {"manipulator go_to"}, DutyStage::landed},
                                           AbortCase{MissionState::detect_search, {"manipulator go_to"}, DutyStage::landed},
                                           AbortCase{MissionState::detect_lock, {"manipulator go_to"}, DutyStage::landed},
                                           AbortCase{MissionState::approach, {"manipulator go_to"}, DutyStage::landed},
                                           AbortCase{MissionState::contact, {"manipulator go_to"}, DutyStage::landed},
                                           AbortCase{MissionState::cure_hold, {"manipulator detach"}, DutyStage::landed},
                                           AbortCase{MissionState::cure_recover, {"manipulator detach"}, DutyStage::landed},
                                           AbortCase{MissionState::detach, {}, DutyStage::landed}),
                         [](const ::testing::TestParamInfo<AbortCase>& info) {
                           std::string name = info.param.step.text();
                           for (char& c : name) c = c == '/' ? '_' : c;
                           return name;
                         });

TEST(MissionAbortTest, GivenTheSensorTouchesTheSurfaceDuringContactThenAnAbortDetachesFirst) {
  MissionHarness harness;
  ASSERT_TRUE(harness.runUntilState(MissionState::contact));
  ASSERT_TRUE(harness.runUntil([&] { return harness.mission->report().results.contact_start_s.has_value(); }));
  ASSERT_EQ(harness.mission->statePath(), MissionState::contact);
  const std::size_t before = harness.dispatcher.goals.size();
  ASSERT_TRUE(harness.mission->command(MissionCommand::abort("")).ok());
  EXPECT_EQ(harness.mission->reason(), "aborted by the operator");
  EXPECT_EQ(harness.goalsSince(before), (Strings{"manipulator detach"}));
}

TEST(MissionAbortTest, GivenAPausedCureThenAnAbortDetachesAndLands) {
  MissionHarness harness;
  driveTo(harness, MissionState::cure_hold, 3.0);
  ASSERT_TRUE(harness.mission->command(MissionCommand::pause()).ok());
  harness.runUntil([] { return false; }, 2.0);
  const std::size_t before = harness.dispatcher.goals.size();
  ASSERT_TRUE(harness.mission->command(MissionCommand::abort("weather")).ok());
  EXPECT_EQ(harness.goalsSince(before), (Strings{"manipulator detach"}));
  ASSERT_TRUE(harness.runUntilVehiclesHome());
  EXPECT_EQ(harness.goalsSince(before), (Strings{"manipulator detach", "manipulator go_to", "manipulator land"}));
  const MissionReport report = harness.mission->report();
  ASSERT_EQ(report.pauses.size(), 1U);
  EXPECT_TRUE(report.pauses[0].end_s.has_value());
  EXPECT_EQ(report.outcome, MissionOutcome::aborted);
}

struct PauseCase {
  MissionStatePath step;
  double extra_s;  // how far into the step the pause comes
  Strings sent_at_pause;
  Strings sent_at_resume;
  std::optional<MissionStatePath> state_after_resume;  // none: the step itself
  friend void PrintTo(const PauseCase& c, std::ostream* os) { *os << c.step.text(); }
};

class MissionPauseTest : public ::testing::TestWithParam<PauseCase> {};

TEST_P(MissionPauseTest, GivenAPauseInThisStepThenResumeReturnsToItAndTheMissionCompletes) {
  const PauseCase& c = GetParam();
  MissionHarness harness;
  driveTo(harness, c.step, c.extra_s);
  const std::size_t before_pause = harness.dispatcher.goals.size();
  const std::uint64_t running_goal = before_pause > 0 ? harness.dispatcher.goals.back().goal_id : 0;
  ASSERT_TRUE(harness.mission->command(MissionCommand::pause()).ok());
  EXPECT_TRUE(harness.mission->paused());
  EXPECT_EQ(harness.mission->statePath(), MissionState::paused);
  EXPECT_EQ(harness.mission->report().paused_in, c.step);
  EXPECT_EQ(harness.goalsSince(before_pause), c.sent_at_pause);
  if (!c.sent_at_pause.empty()) {
    EXPECT_EQ(harness.dispatcher.goals.back().goal_id, running_goal) << "the cancel names the running goal";
  }

  const std::size_t after_pause = harness.dispatcher.goals.size();
  harness.runUntil([] { return false; }, 3.0);
  EXPECT_EQ(harness.mission->statePath(), MissionState::paused);
  const std::size_t before_resume = harness.dispatcher.goals.size();
  EXPECT_EQ(before_resume, after_pause) << "nothing is sent while paused";
  ASSERT_TRUE(harness.mission->command(MissionCommand::resume()).ok());
  EXPECT_EQ(harness.mission->statePath(), c.state_after_resume.value_or(c.step));
  EXPECT_EQ(harness.goalsSince(before_resume), c.sent_at_resume);
  for (std::size_t i = before_resume; i < harness.dispatcher.goals.size(); ++i) {
    EXPECT_GT(harness.dispatcher.goals[i].goal_id, running_goal) << "a resumed step uses a new goal id";
  }

  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::completed) << harness.mission->reason();
  const MissionReport report = harness.mission->report();
  ASSERT_EQ(report.pauses.size(), 1U);
  EXPECT_EQ(report.pauses[0].state, c.step);
  EXPECT_NEAR(*report.pauses[0].end_s - report.pauses[0].start_s, 3.0, 1e-9);
  Strings phase_names;
  for (const PhaseRecord& phase : report.phases) phase_names.push_back(missionPhaseName(phase.phase));
  EXPECT_EQ(phase_names, (Strings{"preflight", "spray", "detect", "approach", "contact", "cure", "detach"}))
      << "a pause does not split a phase";
}

INSTANTIATE_TEST_SUITE_P(EveryStep, MissionPauseTest,
                         ::testing::Values(
                             // Preflight re-checks on resume, finds fresh states and moves on at once.
                             PauseCase{MissionState::preflight, 0.0, {}, {"sprayer take_off"}, MissionState::spray_transit},
                             // The cancelled take-off left the vehicle armed: transit goes on with go_to.
                             PauseCase{MissionState::spray_transit, 0.0, {"sprayer cancel take_off"}, {"sprayer go_to"}, {}},
                             PauseCase{MissionState::spray_spraying, 1.0, {"sprayer cancel spray"}, {"sprayer spray"}, {}},
                             PauseCase{MissionState::spray_clear, 1.0, {"sprayer cancel go_to"}, {"sprayer go_to"}, {}},
                             PauseCase{
                                 MissionState::detect_transit, 0.0, {"manipulator cancel take_off"}, {"manipulator go_to"}, {}},
                             PauseCase{MissionState::detect_search, 1.0, {"manipulator cancel survey"}, {"manipulator survey"}, {}},
                             PauseCase{MissionState::detect_lock, 0.0, {"manipulator cancel survey"}, {"manipulator survey"}, {}},
                             PauseCase{MissionState::approach, 2.0, {"manipulator cancel approach"}, {"manipulator approach"}, {}},
                             // Contact and cure keep the force: nothing is sent either way.
                             PauseCase{MissionState::contact, 1.0, {}, {}, {}}, PauseCase{MissionState::cure_hold, 5.0, {}, {}, {}},
                             PauseCase{MissionState::cure_recover, 0.0, {}, {}, {}},
                             PauseCase{MissionState::detach, 1.0, {"manipulator cancel detach"}, {"manipulator detach"}, {}}),
                         [](const ::testing::TestParamInfo<PauseCase>& info) {
                           std::string name = info.param.step.text();
                           for (char& c : name) c = c == '/' ? '_' : c;
                           return name;
                         });

TEST(MissionPauseTest, GivenAPausedSprayThenResumeSpraysOnlyTheTimeThatWasLeft) {
  MissionHarness harness;
  driveTo(harness, MissionState::spray_spraying, 1.5);
  const double spray_start = *harness.mission->report().results.spray_start_s;
  ASSERT_TRUE(harness.mission->command(MissionCommand::pause()).ok());
  const SkillGoal first_spray = harness.dispatcher.goals[harness.dispatcher.goals.size() - 2];
  ASSERT_EQ(first_spray.kind, SkillKind::spray);
  harness.runUntil([] { return false; }, 2.0);
  ASSERT_TRUE(harness.mission->command(MissionCommand::resume()).ok());
  const SkillGoal& resumed = harness.dispatcher.goals.back();
  ASSERT_EQ(resumed.kind, SkillKind::spray);
  // The agent last reported 4 - 1.4 s to go (one step behind the mission).
  EXPECT_NEAR(resumed.duration_s, 2.6, 1e-9);
  // The worklife still counts from the first spray.
  EXPECT_EQ(*harness.mission->report().results.spray_start_s, spray_start);
  EXPECT_EQ(*harness.mission->report().results.worklife_deadline_s, spray_start + harness.mission->spec().worklife_s);
}

TEST(MissionPauseTest, GivenTheHoldFinishesDuringAPauseThenResumeGoesStraightOnToDetach) {
  MissionHarness harness;
  driveTo(harness, MissionState::cure_hold, 2.0);
  const double cure_start = *harness.mission->report().cure.start_s;
  ASSERT_TRUE(harness.mission->command(MissionCommand::pause()).ok());
  // Longer than the cure and its margin: the deadline must have stopped.
  harness.runUntil([] { return false; }, 100.0);
  EXPECT_EQ(harness.mission->statePath(), MissionState::paused);
  const MissionReport paused = harness.mission->report();
  ASSERT_TRUE(paused.cure.end_s.has_value());
  EXPECT_NEAR(*paused.cure.end_s - cure_start, 30.1, 1e-6);  // the agent's 30 s, started one step later
  EXPECT_EQ(paused.cure.remaining_s, 0.0);
  const std::size_t before = harness.dispatcher.goals.size();
  ASSERT_TRUE(harness.mission->command(MissionCommand::resume()).ok());
  EXPECT_EQ(harness.mission->statePath(), MissionState::detach);
  EXPECT_EQ(harness.goalsSince(before), (Strings{"manipulator detach"}));
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::completed);
}

TEST(MissionPauseTest, GivenContactIsLostDuringAPausedCureThenResumeRecoversIt) {
  MissionHarness harness;
  driveTo(harness, MissionState::cure_hold, 2.0);
  harness.fleet.contact_gaps = {{harness.now + 1.05, harness.now + 3.05}};
  ASSERT_TRUE(harness.mission->command(MissionCommand::pause()).ok());
  harness.runUntil([] { return false; }, 4.0);
  const std::size_t before = harness.dispatcher.goals.size();
  ASSERT_TRUE(harness.mission->command(MissionCommand::resume()).ok());
  EXPECT_EQ(harness.mission->statePath(), MissionState::cure_recover);
  EXPECT_EQ(harness.goalsSince(before), (Strings{"manipulator contact"}));
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::completed) << harness.mission->reason();
  EXPECT_EQ(harness.mission->report().cure.contact_lost_count, 1);
}

TEST(MissionPauseTest, GivenALongPauseBeforeContactThenTheWorklifeStillExpires) {
  MissionHarness harness;
  driveTo(harness, MissionState::approach, 1.0);
  ASSERT_TRUE(harness.mission->command(MissionCommand::pause()).ok());
  ASSERT_TRUE(harness.runToEnd(400.0));
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::failed);
  EXPECT_EQ(harness.mission->reason().rfind("worklife expired", 0), 0U) << harness.mission->reason();
  EXPECT_NEAR(harness.now, *harness.mission->report().results.worklife_deadline_s, 1e-9);
}

TEST(MissionPauseTest, GivenAVehicleLostWhilePausedThenTheMissionFails) {
  MissionHarness harness;
  driveTo(harness, MissionState::approach, 1.0);
  ASSERT_TRUE(harness.mission->command(MissionCommand::pause()).ok());
  harness.mission->onVehicleLost("manipulator");
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::failed);
  EXPECT_EQ(harness.mission->reason(), "vehicle manipulator lost");
  EXPECT_FALSE(harness.mission->paused());
  EXPECT_EQ(harness.mission->command(MissionCommand::resume()).message(), "mission already failed");
}

}  // namespace
}  // namespace bondline::behaviors
