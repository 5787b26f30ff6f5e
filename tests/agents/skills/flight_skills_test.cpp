// The flying skills (take-off, go-to, hover, land) on the mock hardware: the
// setpoints they give the stack, and when they succeed or fail.
#include "bondline/agents/skills/flight_skills.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "skill_test_rig.hpp"

namespace bondline::skills {
namespace {

using testing::goalOf;
using testing::hoveringAt;
using testing::RigOptions;
using testing::SkillRig;
using testing::yawOf;

constexpr double kTick = SkillRig::kDt;

struct Sample {
  double time_s = 0.0;
  control::FlightSetpoint setpoint;
  flight::FlightCommand command;
};

// Runs the goal to its final status (or the limit), recording every tick's setpoint.
std::optional<SkillStatus> record(SkillRig& rig, const SkillGoal& goal, double limit_s, std::vector<Sample>& samples) {
  const std::uint64_t id = rig.submit(goal);
  std::optional<SkillStatus> final;
  rig.runUntil(
      [&] {
        samples.push_back(Sample{rig.time() - kTick, rig.agent.controlStack().flightSetpoint(), rig.agent.lastTick().command});
        return (final = rig.finalStatus(id)).has_value();
      },
      limit_s);
  return final;
}

RigOptions onThePad(const Vector3& pad, double yaw) {
  RigOptions options;
  options.start = hoveringAt(pad, yaw, testing::referenceSetup(VehicleType::manipulator).vehicle.arm->home_pose);
  return options;
}

TEST(FlightSkills, GivenTheVehicleOnThePadWhenTakingOffThenTheSetpointClimbsStraightUpUntrackedAndSucceedsAtTheTop) {
  const Vector3 pad(1.0, -2.0, 0.16);
  SkillRig rig(onThePad(pad, 0.3));
  rig.ground_z = pad.z();
  SkillGoal take_off = goalOf(SkillKind::take_off);
  take_off.target = Vector3(7.0, 7.0, 2.5);  // only the altitude counts: straight up
  std::vector<Sample> samples;
  const auto final = record(rig, take_off, 10.0, samples);
  ASSERT_TRUE(final);
  EXPECT_EQ(final->state, SkillState::succeeded);
  // 2.34 m at 0.8 m/s (vertical_speed) with 1 m/s^2 ramps: 3.725 s.
  EXPECT_NEAR(final->agent_time_s, 3.725, 1.5 * kTick);
  double previous_z = pad.z();
  double peak_climb = 0.0;
  for (const Sample& sample : samples) {
    EXPECT_NEAR(sample.setpoint.translation.position.x(), pad.x(), 1e-12);
    EXPECT_NEAR(sample.setpoint.translation.position.y(), pad.y(), 1e-12);
    EXPECT_NEAR(sample.setpoint.yaw, 0.3, 1e-12);
    EXPECT_GE(sample.setpoint.translation.position.z(), previous_z - 1e-12);
    previous_z = sample.setpoint.translation.position.z();
    peak_climb = std::max(peak_climb, sample.setpoint.translation.velocity.z());
    EXPECT_TRUE(sample.command.armed);
    EXPECT_FALSE(sample.command.tracking) << "the climb is not a tracked reference, at " << sample.time_s;
  }
  EXPECT_NEAR(peak_climb, rig.skills.flight.vertical_speed, 1e-9);
  EXPECT_NEAR(samples.back().setpoint.translation.position.z(), 2.5, 1e-12);
  // Half way up the ramp is over: the setpoint climbs at the vertical speed.
  EXPECT_NEAR(samples[1500].setpoint.translation.velocity.z(), 0.8, 1e-9);
}

TEST(FlightSkills, GivenATakeOffWithoutAnAltitudeThenItClimbsTheConfiguredAltitudeAboveTheStart) {
  const Vector3 pad(0.0, 0.0, 0.16);
  SkillRig rig(onThePad(pad, 0.0));
  const auto final = rig.runGoal(goalOf(SkillKind::take_off), 10.0);
  ASSERT_TRUE(final);
  EXPECT_EQ(final->state, SkillState::succeeded);
  EXPECT_NEAR(rig.agent.controlStack().flightSetpoint().translation.position.z(), pad.z() + 2.0, 1e-12);
}

TEST(FlightSkills, GivenAGoToWhenFlownThenOneRestToRestSegmentAtTheGoalSpeedAndSuccessWhenItEnds) {
  SkillRig rig;
  SkillGoal go_to = goalOf(SkillKind::go_to);
  go_to.target = Vector3(4.0, 0.0, 3.0);
  go_to.speed = 1.0;
  go_to.yaw = 0.5;
  std::vector<Sample> samples;
  const auto final = record(rig, go_to, 10.0, samples);
  ASSERT_TRUE(final);
  EXPECT_EQ(final->state, SkillState::succeeded);
  // 4 m at 1 m/s with the cruise acceleration (1 m/s^2): 5 s, then settled at once.
  EXPECT_NEAR(final->agent_time_s, 5.0, 1.5 * kTick);
  double peak_speed = 0.0;
  for (const Sample& sample : samples) {
    peak_speed = std::max(peak_speed, sample.setpoint.translation.velocity.norm());
    EXPECT_NEAR(sample.setpoint.translation.position.y(), 0.0, 1e-12);
    EXPECT_NEAR(sample.setpoint.translation.position.z(), 3.0, 1e-12);
    EXPECT_TRUE(sample.command.tracking);
  }
  EXPECT_NEAR(peak_speed, 1.0, 1e-9);
  EXPECT_EQ(samples.front().setpoint.translation.velocity, Vector3::Zero());  // from rest
  EXPECT_NEAR(samples[1].setpoint.translation.acceleration.x(), 1.0, 1e-9);
  EXPECT_NEAR(samples[2500].setpoint.translation.velocity.x(), 1.0, 1e-9);  // cruising
  EXPECT_TRUE(samples.back().setpoint.translation.position.isApprox(go_to.target, 1e-12));
  EXPECT_EQ(samples.back().setpoint.translation.velocity, Vector3::Zero());  // to rest
  EXPECT_NEAR(samples.back().setpoint.yaw, 0.5, 1e-12);
}

TEST(FlightSkills, GivenAGoToWhoseSegmentHasEndedThenItSucceedsOnlyInsideTheSettleRadiusAndBelowTheSettleSpeed) {
  SkillRig rig;
  SkillGoal go_to = goalOf(SkillKind::go_to);
  go_to.target = Vector3(2.0, 0.0, 3.0);
  go_to.speed = 1.0;
  const std::uint64_t id = rig.submit(go_to);
  rig.run(2.5);  // 2 m at 1 m/s with 1 m/s^2 ramps: 3 s
  rig.follow = false;
  const Vector3 target = go_to.target;
  rig.place(target + Vector3(0.16, 0.0, 0.0));  // just outside settle_radius (0.15 m), at rest
  rig.run(2.0);
  EXPECT_FALSE(rig.finalStatus(id)) << "outside the settle radius";
  rig.place(target + Vector3(0.14, 0.0, 0.0), Vector3(0.0, 0.21, 0.0));  // inside, but faster than settle_speed (0.2)
  rig.run(1.0);
  EXPECT_FALSE(rig.finalStatus(id)) << "moving faster than the settle speed";
  // The setpoint waits at the target meanwhile.
  EXPECT_TRUE(rig.agent.controlStack().flightSetpoint().translation.position.isApprox(target, 1e-12));
  rig.place(target + Vector3(0.14, 0.0, 0.0), Vector3(0.0, 0.19, 0.0));
  const double settled_at = rig.time();
  rig.step();
  const auto final = rig.finalStatus(id);
  ASSERT_TRUE(final);
  EXPECT_EQ(final->state, SkillState::succeeded);
  EXPECT_DOUBLE_EQ(final->agent_time_s, settled_at);
}

TEST(FlightSkills, GivenAGoToThatNeverSettlesThenItFailsNotSettledAfterTheSettleTimeoutAndHoversWhereItIs) {
  SkillRig rig;
  SkillGoal go_to = goalOf(SkillKind::go_to);
  go_to.target = Vector3(2.0, 0.0, 3.0);
  go_to.speed = 1.0;
  const std::uint64_t id = rig.submit(go_to);
  rig.run(3.0);
  rig.follow = false;
  const Vector3 short_of = go_to.target - Vector3(0.3, 0.0, 0.0);
  rig.place(short_of);
  std::optional<SkillStatus> final;
  ASSERT_TRUE(rig.runUntil([&] { return (final = rig.finalStatus(id)).has_value(); }, 15.0));
  EXPECT_EQ(final->state, SkillState::failed);
  EXPECT_EQ(final->failure, SkillFailure::not_settled);
  // The segment ends at 3 s, the timeout (settle_timeout_s = 10 s) after it.
  EXPECT_NEAR(final->agent_time_s, 3.0 + rig.skills.flight.settle_timeout_s, 1.5 * kTick);
  rig.step();
  // The executor's safe behaviour: hover where the vehicle is, still armed.
  EXPECT_TRUE(rig.agent.controlStack().flightSetpoint().translation.position.isApprox(short_of, 1e-12));
  EXPECT_TRUE(rig.agent.lastTick().command.armed);
}

TEST(FlightSkills, GivenAHoverWithADurationThenItHoldsThePositionForThatLongThenSucceedsAndKeepsHovering) {
  const Vector3 here(1.0, 2.0, 3.0);
  RigOptions options;
  options.start = hoveringAt(here, 1.2);
  SkillRig rig(options);
  rig.step();  // the estimate is valid before the goal
  SkillGoal hover = goalOf(SkillKind::hover);
  hover.duration_s = 2.0;
  const double start = rig.time();
  std::vector<Sample> samples;
  const auto final = record(rig, hover, 5.0, samples);
  ASSERT_TRUE(final);
  EXPECT_EQ(final->state, SkillState::succeeded);
  EXPECT_NEAR(final->agent_time_s - start, 2.0, 1.5 * kTick);
  for (const Sample& sample : samples) {
    EXPECT_TRUE(sample.setpoint.translation.position.isApprox(here, 1e-12));
    EXPECT_NEAR(sample.setpoint.yaw, 1.2, 1e-12);
    EXPECT_TRUE(sample.command.armed);
  }
  // Running statuses count the hover down.
  double last_remaining = 1e9;
  int running = 0;
  for (const SkillStatus& status : rig.statuses) {
    if (status.state != SkillState::running) continue;
    EXPECT_LT(status.remaining_s, last_remaining);
    EXPECT_NEAR(status.remaining_s, 2.0 - (status.agent_time_s - start), 1e-9);
    last_remaining = status.remaining_s;
    ++running;
  }
  EXPECT_EQ(running, 3);  // at 0.5, 1.0 and 1.5 s after the acceptance
  rig.run(1.0);
  EXPECT_TRUE(rig.agent.controlStack().flightSetpoint().translation.position.isApprox(here, 1e-12));
  EXPECT_TRUE(rig.hardware.lastCommand().armed);
}

TEST(FlightSkills, GivenAHoverWithoutADurationThenItNeverSucceeds) {
  SkillRig rig;
  const std::uint64_t id = rig.submit(goalOf(SkillKind::hover));
  rig.run(30.0);
  EXPECT_FALSE(rig.finalStatus(id));
  EXPECT_EQ(rig.agent.executor().activeKind(), SkillKind::hover);
}

TEST(FlightSkills, GivenALandingThenTheSetpointDescendsAtTheVerticalSpeedAndTheVehicleDisarmsOnceStillOnTheGround) {
  const Vector3 start(1.0, -1.0, 3.0);
  RigOptions options;
  options.start = hoveringAt(start, 0.4);
  SkillRig rig(options);
  rig.ground_z = 0.16;
  std::vector<Sample> samples;
  const auto final = record(rig, goalOf(SkillKind::land), 10.0, samples);
  ASSERT_TRUE(final);
  EXPECT_EQ(final->state, SkillState::succeeded);
  // 2.84 m at 0.8 m/s, then 0.25 s until the reference leads the stopped
  // vehicle by 0.2 m, then 1 s still.
  EXPECT_NEAR(final->agent_time_s, 2.84 / 0.8 + 0.25 + 1.0, 0.003);
  const Sample& descending = samples[1000];
  EXPECT_NEAR(descending.setpoint.translation.position.z(), 3.0 - 0.8 * descending.time_s, 2 * kTick * 0.8);
  EXPECT_NEAR(descending.setpoint.translation.velocity.z(), -0.8, 1e-12);
  EXPECT_NEAR(descending.setpoint.translation.position.x(), 1.0, 1e-12);
  EXPECT_NEAR(descending.setpoint.translation.position.y(), -1.0, 1e-12);
  EXPECT_NEAR(descending.setpoint.yaw, 0.4, 1e-12);
  EXPECT_FALSE(descending.command.tracking);
  EXPECT_TRUE(descending.command.armed);
  // On the ground the reference never runs more than 0.3 m below the vehicle.
  for (const Sample& sample : samples) {
    if (sample.command.armed) {
      EXPECT_GE(sample.setpoint.translation.position.z(), 0.16 - 0.3 - 1e-9);
    }
  }
  rig.step();
  EXPECT_FALSE(rig.agent.lastTick().command.armed);
  EXPECT_FALSE(rig.hardware.lastCommand().armed);
  for (const double speed : rig.hardware.lastCommand().rotor_speeds) EXPECT_EQ(speed, 0.0);
}

TEST(FlightSkills, GivenALandingWhileTheVehicleStillSinksThenItStaysArmed) {
  SkillRig rig;
  const std::uint64_t id = rig.submit(goalOf(SkillKind::land));
  rig.run(0.5);
  rig.follow = false;
  // Sinking at 6 cm/s (the reference then leads it by 0.3 m): not still.
  const double z = rig.hardware.state().pose.position.z();
  for (int i = 0; i < 3000; ++i) {
    rig.place(Vector3(0.0, 0.0, z - 0.06 * i * kTick), Vector3(0.0, 0.0, -0.06));
    rig.step();
  }
  EXPECT_FALSE(rig.finalStatus(id));
  EXPECT_TRUE(rig.hardware.lastCommand().armed);
}

}  // namespace
}  // namespace bondline::skills
