// The scripted dispatcher on an agent over the mock hardware: goals in order,
// each once the one before it succeeded and not before its own time; a
// failure ends the list and the recovery runs once the tool is off the
// surface; the phase names a run's telemetry shows.
#include "bondline/agents/skills/goal_sequence.hpp"

#include <gtest/gtest.h>

#include "skill_test_rig.hpp"

namespace bondline::skills {
namespace {

using testing::goalOf;
using testing::hoveringAt;
using testing::RigOptions;
using testing::SkillRig;

constexpr double kTick = SkillRig::kDt;
constexpr double kPadZ = 0.16;

ScriptedGoal scripted(SkillKind kind, double not_before_s = 0.0) {
  ScriptedGoal goal;
  goal.goal.kind = kind;
  goal.not_before_s = not_before_s;
  return goal;
}

ScriptedGoal takeOff(double altitude, double not_before_s = 0.0) {
  ScriptedGoal goal = scripted(SkillKind::take_off, not_before_s);
  goal.goal.target = Vector3(0.0, 0.0, altitude);
  return goal;
}

ScriptedGoal goTo(const Vector3& target, double not_before_s = 0.0) {
  ScriptedGoal goal = scripted(SkillKind::go_to, not_before_s);
  goal.goal.target = target;
  goal.goal.speed = 1.0;
  return goal;
}

ScriptedGoal hover(double duration_s) {
  ScriptedGoal goal = scripted(SkillKind::hover);
  goal.goal.duration_s = duration_s;
  return goal;
}

// The sequence updated before each agent tick (as the simulated fleet does);
// the sequence takes the agent's statuses, the test watches the executor.
class SequenceRig {
 public:
  SequenceRig(std::vector<ScriptedGoal> goals, std::vector<ScriptedGoal> recovery, RigOptions options = onThePad())
      : rig(options), sequence(std::move(goals), std::move(recovery)) {
    rig.collect_statuses = false;
    rig.ground_z = kPadZ;
    rig.before_update = [this](double time_s) {
      if (extra_before_update) extra_before_update(time_s);
      sequence.update(rig.agent, time_s);
      const std::uint64_t active = rig.agent.executor().activeGoalId();
      if (active != 0 && (submitted.empty() || submitted.back().goal_id != active)) {
        submitted.push_back(Submitted{active, rig.agent.executor().activeKind(), time_s});
      }
    };
  }

  static RigOptions onThePad() {
    RigOptions options;
    options.start = hoveringAt(Vector3(0.0, 0.0, kPadZ), 0.0,
                               testing::referenceSetup(VehicleType::manipulator).vehicle.arm->home_pose);
    return options;
  }

  // Runs until the sequence has finished (or the limit), noting the phase names in order.
  bool runToEnd(double limit_s) {
    return rig.runUntil(
        [&] {
          const std::string phase = sequence.phaseName();
          if (phases.empty() || phases.back() != phase) phases.push_back(phase);
          return sequence.finished();
        },
        limit_s);
  }

  struct Submitted {
    std::uint64_t goal_id = 0;
    SkillKind kind = SkillKind::none;
    double time_s = 0.0;
  };
  SkillRig rig;
  GoalSequence sequence;
  std::function<void(double)> extra_before_update;
  std::vector<Submitted> submitted;
  std::vector<std::string> phases;
};

TEST(GoalSequence, GivenGoalsThenEachIsSubmittedInOrderOnceTheOneBeforeHasSucceeded) {
  SequenceRig run({takeOff(2.0), goTo(Vector3(2.0, 0.0, 2.0)), hover(1.0), scripted(SkillKind::land)},
                  {scripted(SkillKind::land)});
  EXPECT_EQ(run.sequence.phaseName(), "waiting");
  ASSERT_TRUE(run.runToEnd(30.0));
  ASSERT_EQ(run.submitted.size(), 4u);
  const SkillKind kinds[] = {SkillKind::take_off, SkillKind::go_to, SkillKind::hover, SkillKind::land};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(run.submitted[i].goal_id, i + 1);
    EXPECT_EQ(run.submitted[i].kind, kinds[i]);
  }
  // Each goal goes out on the tick after the one before succeeded (its status
  // comes out of that tick's update): 1.84 m up at 0.8 m/s with 1 m/s^2 ramps
  // (3.1 s), 2 m across at 1 m/s (3 s), the 1 s hover.
  EXPECT_NEAR(run.submitted[0].time_s, 0.0, 1e-12);
  EXPECT_NEAR(run.submitted[1].time_s, 3.1 + kTick, 1.5 * kTick);
  EXPECT_NEAR(run.submitted[2].time_s - run.submitted[1].time_s, 3.0 + kTick, 1.5 * kTick);
  EXPECT_NEAR(run.submitted[3].time_s - run.submitted[2].time_s, 1.0 + kTick, 1.5 * kTick);
  EXPECT_FALSE(run.sequence.failed());
  EXPECT_FALSE(run.sequence.failure());
  const std::vector<std::string> expected{"take_off", "go_to", "hover", "land", "landed"};
  EXPECT_EQ(run.phases, expected);
  EXPECT_FALSE(run.rig.hardware.lastCommand().armed);
}

TEST(GoalSequence, GivenNotBeforeTimesThenNoGoalIsSubmittedEarlierAndThePreviousSkillHoldsMeanwhile) {
  SequenceRig run({takeOff(2.0, 1.5), goTo(Vector3(1.0, 0.0, 2.0), 8.0)}, {});
  run.rig.run(1.0);
  EXPECT_EQ(run.sequence.phaseName(), "waiting");
  EXPECT_EQ(run.rig.agent.executor().activeKind(), SkillKind::none);
  EXPECT_FALSE(run.rig.hardware.lastCommand().armed);
  ASSERT_TRUE(run.runToEnd(20.0));
  ASSERT_EQ(run.submitted.size(), 2u);
  EXPECT_NEAR(run.submitted[0].time_s, 1.5, 0.5 * kTick);
  // The take-off is done at 4.6 s; the go-to waits for 8 s, the vehicle holding the top.
  EXPECT_NEAR(run.submitted[1].time_s, 8.0, 0.5 * kTick);
  const std::vector<std::string> expected{"waiting", "take_off", "go_to", "finished"};
  EXPECT_EQ(run.phases, expected) << "between goals the phase is the skill still holding";
  EXPECT_TRUE(run.rig.hardware.lastCommand().armed) << "not a landing: it hovers at the end";
}

TEST(GoalSequence, GivenAFailingGoalThenTheListStopsAndTheRecoveryRunsOnce) {
  // The approach fails planning (a target a billion metres off) after the 0.5 s latency.
  ScriptedGoal unreachable = scripted(SkillKind::approach);
  unreachable.goal.target = Vector3(1e9, 0.0, 3.0);
  ScriptedGoal never = scripted(SkillKind::contact);
  never.goal.force_n = 5.0;
  SequenceRig run({takeOff(2.0), unreachable, never}, {goTo(Vector3(0.0, 0.0, 1.0)), scripted(SkillKind::land)});
  ASSERT_TRUE(run.runToEnd(30.0));
  EXPECT_TRUE(run.sequence.failed());
  ASSERT_TRUE(run.sequence.failure());
  EXPECT_EQ(run.sequence.failure()->goal_id, 2u);
  EXPECT_EQ(run.sequence.failure()->kind, SkillKind::approach);
  EXPECT_EQ(run.sequence.failure()->failure, SkillFailure::planning);
  ASSERT_EQ(run.submitted.size(), 4u) << "the contact never went out";
  EXPECT_EQ(run.submitted[2].kind, SkillKind::go_to);
  EXPECT_EQ(run.submitted[2].goal_id, 3u);
  EXPECT_EQ(run.submitted[3].kind, SkillKind::land);
  // Off no surface, the recovery goes out on the tick after the failure.
  EXPECT_NEAR(run.submitted[2].time_s - run.submitted[1].time_s, 0.5 + kTick, 1.5 * kTick);
  const std::vector<std::string> expected{"take_off", "approach", "go_to", "land", "failed"};
  EXPECT_EQ(run.phases, expected);
  EXPECT_FALSE(run.rig.hardware.lastCommand().armed) << "a failed run still ends on the ground";
  run.rig.run(2.0);
  EXPECT_EQ(run.submitted.size(), 4u) << "the recovery runs once";
}

TEST(GoalSequence, GivenAFailureOnTheSurfaceThenTheRecoveryWaitsUntilTheToolIsOffIt) {
  // Pressed on the wall; the hold is cancelled from outside (it counts as a
  // failure); the executor backs the tool off, and only then the recovery flies.
  testing::SpringWall wall;
  RigOptions options;
  options.start = wall.standoffState(testing::referenceSetup(VehicleType::manipulator), SkillParameters{}.contact.standoff_m);
  ScriptedGoal contact;
  contact.goal = wall.contactGoal(5.0);
  ScriptedGoal hold = scripted(SkillKind::hold);
  hold.goal.force_n = 5.0;
  hold.goal.duration_s = 60.0;
  SequenceRig run({contact, hold}, {goTo(Vector3(4.0, 0.0, 3.0)), scripted(SkillKind::land)}, options);
  double cancelled_at = -1.0;
  double off_surface_at = -1.0;
  run.extra_before_update = [&](double time_s) {
    wall.sense(run.rig, time_s);
    const auto& executor = run.rig.agent.executor();
    if (cancelled_at < 0.0 && executor.activeKind() == SkillKind::hold && time_s >= run.submitted.back().time_s + 2.0) {
      SkillGoal cancel;
      cancel.cancel = true;
      run.rig.agent.submit(cancel, time_s);
      cancelled_at = time_s;
    }
    if (cancelled_at >= 0.0 && off_surface_at < 0.0 && !executor.inContact()) off_surface_at = time_s;
  };
  ASSERT_TRUE(run.runToEnd(60.0));
  ASSERT_GT(cancelled_at, 0.0);
  ASSERT_TRUE(run.sequence.failure());
  EXPECT_EQ(run.sequence.failure()->failure, SkillFailure::cancelled);
  ASSERT_EQ(run.submitted.size(), 4u);
  EXPECT_EQ(run.submitted[2].kind, SkillKind::go_to);
  // The force ramps down over force_ramp_s (0.5 s) before the tool counts as off.
  EXPECT_NEAR(off_surface_at - cancelled_at, 0.5 + kTick, 1.5 * kTick);
  EXPECT_GE(run.submitted[2].time_s, off_surface_at);
  EXPECT_LE(run.submitted[2].time_s, off_surface_at + kTick);
  // While the tool backs off, the phase stays the failed goal's: the recovery
  // has not started (it read "land", the recovery's last goal, before).
  const std::vector<std::string> expected{"contact", "hold", "go_to", "land", "failed"};
  EXPECT_EQ(run.phases, expected);
}

TEST(GoalSequence, GivenARecoveryThatFailsThenTheSequenceFinishesFailedWithoutTryingMore) {
  ScriptedGoal unreachable = scripted(SkillKind::approach);
  unreachable.goal.target = Vector3(1e9, 0.0, 3.0);
  SequenceRig run({takeOff(2.0), unreachable}, {unreachable, scripted(SkillKind::land)});
  ASSERT_TRUE(run.runToEnd(30.0));
  EXPECT_TRUE(run.sequence.failed());
  EXPECT_EQ(run.sequence.failure()->goal_id, 2u) << "the first failure is the one reported";
  EXPECT_EQ(run.sequence.phaseName(), "failed");
  ASSERT_EQ(run.submitted.size(), 3u) << "the landing after the failed recovery never went out";
  run.rig.run(2.0);
  EXPECT_EQ(run.submitted.size(), 3u);
}

TEST(GoalSequence, GivenNoGoalsThenItIsFinishedAtOnce) {
  SequenceRig run({}, {});
  EXPECT_TRUE(run.sequence.finished());
  EXPECT_EQ(run.sequence.phaseName(), "finished");
  run.rig.run(0.5);
  EXPECT_TRUE(run.submitted.empty());
}


TEST(GoalSequence, GivenAGoalRejectedWhileOnTheSurfaceThenTheToolIsBackedOffAndTheRecoveryRuns) {
  // A rejection changes nothing in the executor: the contact skill before it
  // would keep pressing, and a recovery waiting for the tool to come off the
  // surface would wait for ever.
  testing::SpringWall wall;
  RigOptions options;
  options.start = wall.standoffState(testing::referenceSetup(VehicleType::manipulator), SkillParameters{}.contact.standoff_m);
  ScriptedGoal contact;
  contact.goal = wall.contactGoal(5.0);
  ScriptedGoal bad_hold = scripted(SkillKind::hold);  // no force: rejected
  SequenceRig run({contact, bad_hold}, {goTo(Vector3(4.0, 0.0, 3.0)), scripted(SkillKind::land)}, options);
  run.extra_before_update = [&](double time_s) { wall.sense(run.rig, time_s); };
  ASSERT_TRUE(run.runToEnd(60.0)) << "phase " << run.sequence.phaseName();
  ASSERT_TRUE(run.sequence.failure());
  EXPECT_EQ(run.sequence.failure()->failure, SkillFailure::rejected);
  EXPECT_EQ(run.sequence.failure()->kind, SkillKind::hold);
  EXPECT_FALSE(run.rig.agent.executor().inContact());
  EXPECT_LT(wall.penetration(run.rig), -0.5) << "backed off and flown home";
  for (const testing::RecordedWrite& write : run.rig.hardware.writes()) EXPECT_FALSE(write.command.release_payload);
  EXPECT_FALSE(run.rig.hardware.lastCommand().armed) << "landed";
}

}  // namespace
}  // namespace bondline::skills
