// The skill executor on the mock hardware (through the agent that owns it):
// validation, pre-emption, cancel and the safe behaviour, the goals'
// equipment options, the status stream, and goals that wait for the first
// odometry.
#include "bondline/agents/skills/skill_executor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "skill_test_rig.hpp"

namespace bondline::skills {
namespace {

using testing::goalOf;
using testing::hoveringAt;
using testing::RigOptions;
using testing::SkillRig;

constexpr double kTick = SkillRig::kDt;
const double kNan = std::numeric_limits<double>::quiet_NaN();

RigOptions vehicle(VehicleType type) {
  RigOptions options;
  options.type = type;
  return options;
}

SkillGoal goTo(const Vector3& target, double speed = 1.0) {
  SkillGoal goal = goalOf(SkillKind::go_to);
  goal.target = target;
  goal.speed = speed;
  return goal;
}

struct Rejection {
  VehicleType vehicle;
  SkillGoal goal;
  std::string reason;  // the whole reason after "rejected: "
};

std::vector<Rejection> rejections() {
  std::vector<Rejection> cases;
  const auto add = [&](VehicleType type, SkillKind kind, const std::function<void(SkillGoal&)>& change,
                       std::string reason) {
    SkillGoal goal = goalOf(kind);
    change(goal);
    cases.push_back(Rejection{type, goal, std::move(reason)});
  };
  const VehicleType manipulator = VehicleType::manipulator;
  const VehicleType sprayer = VehicleType::sprayer;
  add(manipulator, SkillKind::go_to, [](SkillGoal& g) { g.target.y() = kNan; }, "target: must be finite");
  add(manipulator, SkillKind::contact, [](SkillGoal& g) { g.normal = Vector3(kNan, 0.0, 0.0); },
      "normal: must be a finite, non-zero vector");
  add(manipulator, SkillKind::approach, [](SkillGoal& g) { g.normal = Vector3::Zero(); },
      "normal: must be a finite, non-zero vector");
  const std::string non_finite = "force_n, duration_s, speed and yaw: must be finite";
  add(manipulator, SkillKind::contact, [](SkillGoal& g) { g.force_n = kNan; }, non_finite);
  add(manipulator, SkillKind::hover, [](SkillGoal& g) { g.duration_s = std::numeric_limits<double>::infinity(); },
      non_finite);
  add(manipulator, SkillKind::go_to, [](SkillGoal& g) { g.speed = kNan; }, non_finite);
  add(manipulator, SkillKind::go_to, [](SkillGoal& g) { g.yaw = kNan; }, non_finite);
  add(manipulator, SkillKind::hover, [](SkillGoal& g) { g.duration_s = -1.0; }, "duration_s: must be >= 0, got -1.000000");
  add(manipulator, SkillKind::go_to, [](SkillGoal& g) { g.speed = -0.5; }, "speed: must be >= 0, got -0.500000");
  for (const SkillKind kind : {SkillKind::approach, SkillKind::contact, SkillKind::hold, SkillKind::detach}) {
    add(sprayer, kind, [](SkillGoal& g) { g.force_n = 5.0; }, std::string(skillKindName(kind)) + ": the vehicle has no arm");
  }
  add(manipulator, SkillKind::contact, [](SkillGoal&) {}, "force_n: must be > 0 for contact, got 0.000000");
  add(manipulator, SkillKind::hold, [](SkillGoal& g) { g.force_n = -1.0; }, "force_n: must be > 0 for hold, got -1.000000");
  add(manipulator, SkillKind::hold, [](SkillGoal& g) { g.force_n = 5.0; }, "hold: the tool is not in contact");
  add(manipulator, SkillKind::survey, [](SkillGoal& g) { g.camera_on = true; },
      "camera_on: only for go_to and hover (survey streams on its own)");
  add(sprayer, SkillKind::hover, [](SkillGoal& g) { g.camera_on = true; }, "camera_on: the vehicle has no camera");
  add(sprayer, SkillKind::go_to, [](SkillGoal& g) { g.spray_on = true; }, "spray_on: only for hover (spray aims on its own)");
  add(manipulator, SkillKind::hover, [](SkillGoal& g) {
    g.spray_on = true;
    g.duration_s = 2.0;
  }, "spray_on: the vehicle has no nozzle");
  add(sprayer, SkillKind::hover, [](SkillGoal& g) { g.spray_on = true; }, "spray_on: the hover needs a duration_s > 0");
  add(manipulator, SkillKind::hover, [](SkillGoal& g) { g.keep_payload = true; }, "keep_payload: only for detach");
  add(manipulator, SkillKind::spray, [](SkillGoal& g) { g.duration_s = 2.0; }, "spray: the vehicle has no nozzle");
  add(sprayer, SkillKind::spray, [](SkillGoal&) {}, "duration_s: must be > 0 for spray, got 0.000000");
  add(sprayer, SkillKind::survey, [](SkillGoal&) {}, "survey: the vehicle has no camera");
  add(manipulator, SkillKind::none, [](SkillGoal&) {}, "kind: unknown skill");
  return cases;
}

TEST(SkillExecutor, GivenEachInvalidGoalThenItIsRejectedByFieldAndTheRunningGoalFliesOnExactlyAsWithoutIt) {
  for (const Rejection& rejection : rejections()) {
    SCOPED_TRACE(rejection.reason);
    // Two identical vehicles on the same go-to; only one gets the bad goal.
    SkillRig rig(vehicle(rejection.vehicle));
    SkillRig twin(vehicle(rejection.vehicle));
    const std::uint64_t running = rig.submit(goTo(Vector3(3.0, 0.0, 3.0)));
    twin.submit(goTo(Vector3(3.0, 0.0, 3.0)));
    rig.run(1.0);
    twin.run(1.0);
    const std::size_t before = rig.statuses.size();
    const std::uint64_t bad = rig.submit(rejection.goal);
    // Answered at once, with one final status and nothing else.
    EXPECT_EQ(rig.statuses.size(), before + 1);
    rig.step();
    twin.step();
    const std::vector<SkillStatus> answers = rig.statusesOf(bad);
    ASSERT_EQ(answers.size(), 1u);
    EXPECT_EQ(answers[0].state, SkillState::failed);
    EXPECT_EQ(answers[0].failure, SkillFailure::rejected);
    EXPECT_EQ(answers[0].reason, "rejected: " + rejection.reason);
    EXPECT_EQ(answers[0].kind, rejection.goal.kind);
    EXPECT_NEAR(answers[0].agent_time_s, 1.0, 1e-9);
    // Nothing changed: the go-to is still the active goal and flies on tick for tick.
    EXPECT_EQ(rig.agent.executor().activeGoalId(), running);
    for (int i = 0; i < 500; ++i) {
      rig.step();
      twin.step();
      ASSERT_EQ(rig.agent.controlStack().flightSetpoint().translation.position,
                twin.agent.controlStack().flightSetpoint().translation.position);
      ASSERT_EQ(rig.hardware.lastCommand().rotor_speeds, twin.hardware.lastCommand().rotor_speeds);
    }
    for (const SkillStatus& status : rig.statusesOf(running)) EXPECT_NE(status.state, SkillState::cancelled);
  }
}

TEST(SkillExecutor, GivenARunningGoToWhenANewGoalArrivesThenTheOldIsCancelledPreemptedAndTheNewStartsFromHere) {
  SkillRig rig;
  const std::uint64_t first = rig.submit(goTo(Vector3(4.0, 0.0, 3.0)));
  rig.run(2.0);
  const Vector3 here = rig.hardware.state().pose.position;
  const std::uint64_t second = rig.submit(goTo(Vector3(0.0, 2.0, 3.0)));
  const auto old_final = rig.finalStatus(first);
  ASSERT_TRUE(old_final);
  EXPECT_EQ(old_final->state, SkillState::cancelled);
  EXPECT_EQ(old_final->failure, SkillFailure::preempted);
  EXPECT_EQ(old_final->reason, "pre-empted by goal " + std::to_string(second));
  EXPECT_NEAR(old_final->agent_time_s, 2.0, 1e-9);
  ASSERT_FALSE(rig.statusesOf(second).empty());
  EXPECT_EQ(rig.statusesOf(second).front().state, SkillState::accepted);
  rig.step();
  EXPECT_EQ(rig.agent.executor().activeGoalId(), second);
  EXPECT_EQ(rig.agent.executor().activeKind(), SkillKind::go_to);
  // A new segment from where the vehicle was, not from the old target or start.
  EXPECT_LT((rig.agent.controlStack().flightSetpoint().translation.position - here).norm(), 1e-9);
  rig.submit(goalOf(SkillKind::hover));  // pre-empts the second in turn
  ASSERT_TRUE(rig.finalStatus(second));
  EXPECT_EQ(rig.finalStatus(second)->failure, SkillFailure::preempted);
  // The first goal got exactly one final status.
  int finals = 0;
  for (const SkillStatus& status : rig.statusesOf(first)) {
    finals += status.state != SkillState::accepted && status.state != SkillState::running;
  }
  EXPECT_EQ(finals, 1);
}

TEST(SkillExecutor, GivenACancelThenTheGoalIsCancelledAndTheVehicleHoversWhereItIs) {
  SkillRig rig;
  const std::uint64_t id = rig.submit(goTo(Vector3(4.0, 0.0, 3.0)));
  rig.run(2.0);
  const Vector3 here = rig.agent.estimate().pose.position;  // the latest odometry
  SkillGoal cancel;
  cancel.cancel = true;
  rig.submit(cancel);
  const auto final = rig.finalStatus(id);
  ASSERT_TRUE(final);
  EXPECT_EQ(final->state, SkillState::cancelled);
  EXPECT_EQ(final->failure, SkillFailure::cancelled);
  EXPECT_EQ(final->reason, "cancelled");
  rig.run(3.0);
  EXPECT_TRUE(rig.agent.controlStack().flightSetpoint().translation.position.isApprox(here, 1e-12));
  EXPECT_EQ(rig.agent.controlStack().flightSetpoint().translation.velocity, Vector3::Zero());
  EXPECT_TRUE(rig.hardware.lastCommand().armed);
  EXPECT_EQ(rig.agent.executor().activeKind(), SkillKind::none);
  EXPECT_EQ(rig.agent.executor().activeGoalId(), 0u);
  EXPECT_EQ(rig.statusesOf(id).back().state, SkillState::cancelled) << "nothing after the final status";
  for (const SkillStatus& status : rig.statuses) EXPECT_NE(status.goal_id, 0u) << "the cancel has no status of its own";
}

TEST(SkillExecutor, GivenACancelWhileHoldingThenTheToolBacksOffTheSurfaceStillHoldingTheSensor) {
  // Pressed on a spring wall first (as contact_skills_test).
  SkillRig rig;
  testing::SpringWall wall;
  wall.attach(rig);
  rig.hardware.setState(wall.standoffState(rig.setup, rig.skills.contact.standoff_m));
  const Vector3 normal = wall.normal;
  const Vector3 target = wall.point;
  const auto face = [&] { return wall.face(rig); };
  SkillGoal contact = goalOf(SkillKind::contact);
  contact.target = target;
  contact.normal = normal;
  contact.force_n = 5.0;
  ASSERT_EQ(rig.runGoal(contact, 30.0)->state, SkillState::succeeded);
  SkillGoal hold = goalOf(SkillKind::hold);
  hold.force_n = 5.0;
  hold.duration_s = 60.0;
  const std::uint64_t hold_id = rig.submit(hold);
  rig.run(1.0);
  const Vector3 contact_point = rig.agent.executor().contactSession()->contact_point;
  SkillGoal cancel;
  cancel.cancel = true;
  rig.submit(cancel);
  ASSERT_TRUE(rig.finalStatus(hold_id));
  EXPECT_EQ(rig.finalStatus(hold_id)->failure, SkillFailure::cancelled);
  rig.run(0.25);
  EXPECT_NEAR(rig.agent.executor().contactSession()->force_n, 2.5, 0.02) << "the force ramps down";
  EXPECT_TRUE(rig.agent.executor().inContact());
  rig.run(4.0);
  EXPECT_FALSE(rig.agent.executor().inContact());
  EXPECT_NEAR((face() - contact_point).dot(normal), rig.skills.contact.retract_m, 0.01);
  for (const testing::RecordedWrite& write : rig.hardware.writes()) EXPECT_FALSE(write.command.release_payload);
  EXPECT_TRUE(rig.hardware.lastCommand().armed);
}

TEST(SkillExecutor, GivenGoalOptionsThenTheCameraAndTheNozzleRunOnlyWhileTheGoalsSkillRuns) {
  SkillRig manipulator;
  SkillGoal go_to = goTo(Vector3(1.0, 0.0, 3.0));
  go_to.camera_on = true;
  const std::uint64_t id = manipulator.submit(go_to);
  manipulator.step();
  EXPECT_TRUE(manipulator.hardware.lastCommand().camera_enabled);
  std::optional<SkillStatus> final;
  manipulator.runUntil([&] {
    if (!manipulator.finalStatus(id)) {
      EXPECT_TRUE(manipulator.hardware.lastCommand().camera_enabled);
    }
    return (final = manipulator.finalStatus(id)).has_value();
  }, 10.0);
  ASSERT_TRUE(final);
  EXPECT_EQ(final->state, SkillState::succeeded);
  EXPECT_FALSE(manipulator.hardware.lastCommand().camera_enabled) << "off from the tick the go-to succeeded";
  manipulator.run(1.0);
  EXPECT_FALSE(manipulator.hardware.lastCommand().camera_enabled);

  SkillRig sprayer(vehicle(VehicleType::sprayer));
  SkillGoal hover = goalOf(SkillKind::hover);
  hover.duration_s = 1.5;
  hover.spray_on = true;
  const std::uint64_t hover_id = sprayer.submit(hover);
  sprayer.run(3.0);
  double first = -1.0;
  double last = -1.0;
  for (const testing::RecordedWrite& write : sprayer.hardware.writes()) {
    if (!write.command.spray_on) continue;
    if (first < 0.0) first = write.time_s;
    last = write.time_s;
  }
  EXPECT_EQ(first, 0.0);
  EXPECT_NEAR(last, 1.5 - kTick, 1e-9);  // closed from the tick the hover's time is up
  EXPECT_EQ(sprayer.finalStatus(hover_id)->state, SkillState::succeeded);
  EXPECT_FALSE(sprayer.hardware.lastCommand().spray_on);
  EXPECT_TRUE(sprayer.hardware.lastCommand().armed) << "still hovering";
}

TEST(SkillExecutor, GivenAPreemptedGoalWithTheCameraOnThenTheNextGoalWithoutItTurnsItOff) {
  SkillRig rig;
  SkillGoal hover = goalOf(SkillKind::hover);
  hover.camera_on = true;
  rig.submit(hover);
  rig.run(1.0);
  EXPECT_TRUE(rig.hardware.lastCommand().camera_enabled);
  rig.submit(goTo(Vector3(1.0, 0.0, 3.0)));
  rig.step();
  EXPECT_FALSE(rig.hardware.lastCommand().camera_enabled);
}

TEST(SkillExecutor, GivenAGoalThenItsStatusesAreAcceptedRunningAtMostEveryHalfSecondThenOneFinal) {
  SkillRig rig;
  const std::uint64_t id = rig.submit(goTo(Vector3(4.0, 0.0, 3.0)));  // 5 s
  rig.run(8.0);
  const std::vector<SkillStatus> statuses = rig.statusesOf(id);
  ASSERT_GE(statuses.size(), 3u);
  EXPECT_EQ(statuses.front().state, SkillState::accepted);
  EXPECT_EQ(statuses.front().agent_time_s, 0.0);
  EXPECT_EQ(statuses.back().state, SkillState::succeeded);
  EXPECT_EQ(statuses.back().progress, 1.0);
  EXPECT_NEAR(statuses.back().agent_time_s, 5.0, 1.5 * kTick);
  double previous_time = statuses.front().agent_time_s;
  double previous_progress = 0.0;
  for (std::size_t i = 1; i + 1 < statuses.size(); ++i) {
    EXPECT_EQ(statuses[i].state, SkillState::running);
    EXPECT_GE(statuses[i].agent_time_s - previous_time, SkillExecutor::running_report_period_s - 1e-9);
    EXPECT_LT(statuses[i].agent_time_s - previous_time, SkillExecutor::running_report_period_s + 1.5 * kTick);
    EXPECT_GE(statuses[i].progress, previous_progress);
    EXPECT_EQ(statuses[i].vehicle_id, rig.setup.vehicle.id);
    EXPECT_EQ(statuses[i].kind, SkillKind::go_to);
    previous_time = statuses[i].agent_time_s;
    previous_progress = statuses[i].progress;
  }
  EXPECT_EQ(statuses.size(), 2u + 9u);  // running at 0.5 ... 4.5 s
  // The go-to keeps holding its target after it succeeded, silently.
  EXPECT_EQ(rig.agent.executor().activeGoalId(), id);
  EXPECT_TRUE(rig.agent.takeStatusUpdates().empty());
}

TEST(SkillExecutor, GivenAGoalBeforeTheFirstOdometryThenItWaitsDisarmedAndStartsFromWhereTheVehicleTurnsOutToBe) {
  SkillRig rig;
  rig.hardware.stopMirror();  // no odometry yet
  rig.follow = false;
  SkillGoal take_off = goalOf(SkillKind::take_off);
  take_off.target = Vector3(0.0, 0.0, 2.5);
  const std::uint64_t id = rig.submit(take_off);
  ASSERT_EQ(rig.statusesOf(id).size(), 1u);
  EXPECT_EQ(rig.statusesOf(id)[0].state, SkillState::accepted);
  rig.run(1.0);
  EXPECT_EQ(rig.statusesOf(id).size(), 1u) << "nothing runs yet";
  EXPECT_EQ(rig.hardware.writes().size(), 1000u);
  for (const testing::RecordedWrite& write : rig.hardware.writes()) {
    EXPECT_FALSE(write.command.armed);
    for (const double speed : write.command.rotor_speeds) EXPECT_EQ(speed, 0.0);
  }
  EXPECT_FALSE(rig.agent.ready());
  const Vector3 pad(2.0, -3.0, 0.16);
  rig.hardware.startMirror(hoveringAt(pad, 0.0, rig.setup.vehicle.arm->home_pose));
  rig.follow = true;
  rig.step();
  EXPECT_TRUE(rig.hardware.lastCommand().armed);
  const Vector3 setpoint = rig.agent.controlStack().flightSetpoint().translation.position;
  EXPECT_NEAR(setpoint.x(), pad.x(), 1e-12);
  EXPECT_NEAR(setpoint.y(), pad.y(), 1e-12);
  const auto final = [&] {
    std::optional<SkillStatus> status;
    rig.runUntil([&] { return (status = rig.finalStatus(id)).has_value(); }, 10.0);
    return status;
  }();
  ASSERT_TRUE(final);
  EXPECT_EQ(final->state, SkillState::succeeded);
  EXPECT_TRUE(rig.hardware.state().pose.position.isApprox(Vector3(pad.x(), pad.y(), 2.5), 1e-9));
}


// A cancel stops what the vehicle is doing; on the ground there is nothing to
// stop, and "hover where it is" would spin the rotors up on the pad.
SkillGoal cancelGoal() {
  SkillGoal cancel;
  cancel.cancel = true;
  return cancel;
}

void expectDisarmedSince(const SkillRig& rig, double since_s) {
  int checked = 0;
  for (const testing::RecordedWrite& write : rig.hardware.writes()) {
    if (write.time_s < since_s) continue;
    ++checked;
    EXPECT_FALSE(write.command.armed) << "armed at " << write.time_s;
    for (const double speed : write.command.rotor_speeds) EXPECT_EQ(speed, 0.0) << "at " << write.time_s;
  }
  EXPECT_GT(checked, 0);
}

TEST(SkillExecutor, GivenALandedVehicleWhenACancelArrivesThenItStaysDisarmedOnTheGround) {
  SkillRig rig;
  rig.ground_z = 0.16;
  ASSERT_EQ(rig.runGoal(goalOf(SkillKind::land), 10.0)->state, SkillState::succeeded);
  rig.run(0.5);
  const Vector3 landed = rig.hardware.state().pose.position;
  const std::size_t statuses = rig.statuses.size();
  const double cancelled_at = rig.time();
  rig.submit(cancelGoal());
  rig.run(2.0);
  expectDisarmedSince(rig, cancelled_at);
  EXPECT_EQ(rig.statuses.size(), statuses) << "nothing ran: nothing to report";
  EXPECT_TRUE(rig.hardware.state().pose.position.isApprox(landed, 1e-12));
}

TEST(SkillExecutor, GivenAnIdleVehicleOnThePadWhenACancelArrivesThenItStaysDisarmed) {
  RigOptions options;
  options.start = hoveringAt(Vector3(1.0, 1.0, 0.16), 0.0, testing::referenceSetup(VehicleType::manipulator).vehicle.arm->home_pose);
  SkillRig rig(options);
  rig.run(0.5);
  rig.submit(cancelGoal());
  rig.run(2.0);
  expectDisarmedSince(rig, 0.0);
  EXPECT_EQ(rig.agent.executor().activeKind(), SkillKind::none);
}

TEST(SkillExecutor, GivenACancelBeforeTheFirstOdometryThenTheVehicleStaysDisarmedInsteadOfFlyingToTheOrigin) {
  SkillRig rig;
  rig.hardware.stopMirror();
  rig.follow = false;
  rig.submit(cancelGoal());
  rig.run(0.5);
  const Vector3 pad(2.0, -3.0, 0.16);
  rig.hardware.startMirror(hoveringAt(pad, 0.0, rig.setup.vehicle.arm->home_pose));
  rig.follow = true;
  rig.run(2.0);
  expectDisarmedSince(rig, 0.0);
  EXPECT_TRUE(rig.hardware.state().pose.position.isApprox(pad, 1e-12));
  // A goal after it still flies from the pad.
  SkillGoal take_off = goalOf(SkillKind::take_off);
  take_off.target = Vector3(0.0, 0.0, 2.0);
  ASSERT_EQ(rig.runGoal(take_off, 10.0)->state, SkillState::succeeded);
  EXPECT_TRUE(rig.hardware.state().pose.position.isApprox(Vector3(pad.x(), pad.y(), 2.0), 1e-9));
}

TEST(SkillExecutor, GivenACancelOfAGoalStillWaitingForOdometryThenItIsCancelledAndNothingFlies) {
  SkillRig rig;
  rig.hardware.stopMirror();
  rig.follow = false;
  const std::uint64_t id = rig.submit(goalOf(SkillKind::take_off));
  rig.run(0.2);
  rig.submit(cancelGoal());
  ASSERT_TRUE(rig.finalStatus(id));
  EXPECT_EQ(rig.finalStatus(id)->failure, SkillFailure::cancelled);
  rig.hardware.startMirror(hoveringAt(Vector3(2.0, -3.0, 0.16), 0.0, rig.setup.vehicle.arm->home_pose));
  rig.follow = true;
  rig.run(2.0);
  expectDisarmedSince(rig, 0.0);
}


TEST(SkillExecutor, GivenNoContactSoughtYetWhenADetachArrivesThenItIsRejectedAndTheVehicleKeepsHovering) {
  // The contact session has no surface yet (no contact skill ran): backing off
  // from its planned point, the world origin, would fly the vehicle there.
  SkillRig rig;
  const std::uint64_t hover = rig.submit(goalOf(SkillKind::hover));
  rig.run(1.0);
  const std::uint64_t id = rig.submit(goalOf(SkillKind::detach));
  ASSERT_TRUE(rig.finalStatus(id));
  EXPECT_EQ(rig.finalStatus(id)->state, SkillState::failed);
  EXPECT_EQ(rig.finalStatus(id)->failure, SkillFailure::rejected);
  EXPECT_EQ(rig.finalStatus(id)->reason, "rejected: detach: no contact was sought (no surface to back off from)");
  rig.run(2.0);
  EXPECT_EQ(rig.agent.executor().activeGoalId(), hover);
  EXPECT_TRUE(rig.agent.controlStack().flightSetpoint().translation.position.isApprox(Vector3(0.0, 0.0, 3.0), 1e-12));
}

TEST(SkillExecutor, GivenAContactSoughtButNotMadeWhenADetachArrivesThenItBacksOffFromWhereTheApproachStopped) {
  SkillRig rig;
  testing::SpringWall wall;
  wall.present = false;
  wall.attach(rig);
  rig.hardware.setState(wall.standoffState(rig.setup, rig.skills.contact.standoff_m));
  rig.submit(wall.contactGoal(5.0));
  rig.run(4.0);  // settled, zeroed, 0.2 m into the approach
  SkillGoal cancel;
  cancel.cancel = true;
  rig.submit(cancel);
  rig.run(1.0);
  const Vector3 stopped = wall.face(rig);
  const auto final = rig.runGoal(goalOf(SkillKind::detach), 10.0);
  ASSERT_TRUE(final);
  EXPECT_EQ(final->state, SkillState::succeeded) << final->reason;
  EXPECT_NEAR((wall.face(rig) - stopped).dot(wall.normal), rig.skills.contact.retract_m, 0.01);
  EXPECT_NEAR((wall.face(rig) - stopped).cross(wall.normal).norm(), 0.0, 0.01);
}

}  // namespace
}  // namespace bondline::skills
