// The sprayer's skill on the mock hardware: where it aims (facing the
// surface, the droplets' fall corrected, the predicted miss shifted away),
// and that the nozzle opens only once aimed and settled, for the duration.
#include "bondline/agents/skills/spray_skill.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "skill_test_rig.hpp"

namespace bondline::skills {
namespace {

using testing::goalOf;
using testing::hoveringAt;
using testing::RigOptions;
using testing::SkillRig;

constexpr double kTick = SkillRig::kDt;
const Vector3 kTarget(6.0, 0.0, 3.0);  // on a wall facing -x
const Vector3 kStart(3.0, 0.0, 3.0);

RigOptions sprayer() {
  RigOptions options;
  options.type = VehicleType::sprayer;
  options.start = hoveringAt(kStart, 0.2);
  return options;
}

SkillGoal sprayGoal(double duration_s) {
  SkillGoal goal = goalOf(SkillKind::spray);
  goal.target = kTarget;
  goal.normal = Vector3(-1.0, 0.0, 0.0);
  goal.duration_s = duration_s;
  return goal;
}

// The times the hardware was told to spray: first and last write with the nozzle open, and how many.
struct SprayWindow {
  double first_s = -1.0;
  double last_s = -1.0;
  int writes = 0;
};
SprayWindow sprayWindow(const testing::MockVehicleHardware& hardware) {
  SprayWindow window;
  for (const testing::RecordedWrite& write : hardware.writes()) {
    if (!write.command.spray_on) continue;
    if (window.first_s < 0.0) window.first_s = write.time_s;
    window.last_s = write.time_s;
    ++window.writes;
  }
  return window;
}

// The aim the skill's comment describes: nozzle on the normal through the
// target at the vehicle's standoff, raised by the droplets' fall g t^2 / 2.
Vector3 expectedAim(const SprayerPayloadParameters& sprayer) {
  const Vector3 nozzle_now = kStart + sprayer.nozzle_position;  // facing +x, yaw 0
  const double standoff = kTarget.x() - nozzle_now.x();
  const double flight_time = standoff / sprayer.droplet_speed;
  const double fall = 0.5 * 9.81 * flight_time * flight_time;
  return kTarget + Vector3(-standoff, 0.0, fall) - sprayer.nozzle_position;
}

TEST(SpraySkill, GivenAWallAheadThenTheVehicleFacesItAndAimsTheNozzleAboveTheTargetByTheDropletsFall) {
  SkillRig rig(sprayer());
  const std::uint64_t id = rig.submit(sprayGoal(2.0));
  rig.run(1.0);
  // Raised by 0.5 g (2.75 m / 12 m/s)^2 = 0.258 m, turned from yaw 0.2 to face +x.
  const Vector3 aim = expectedAim(*rig.setup.vehicle.sprayer);
  EXPECT_NEAR(aim.z() - kTarget.z(), 0.258 - 0.05, 0.001);
  rig.run(2.0);
  const control::FlightSetpoint& setpoint = rig.agent.controlStack().flightSetpoint();
  EXPECT_TRUE(setpoint.translation.position.isApprox(aim, 1e-9)) << setpoint.translation.position.transpose();
  EXPECT_NEAR(setpoint.yaw, 0.0, 1e-12);
  EXPECT_FALSE(rig.finalStatus(id));
}

TEST(SpraySkill, GivenTheAimFlownThenTheNozzleOpensOnlyAfterOneSecondSettledAndStaysOpenForTheDuration) {
  SkillRig rig(sprayer());
  const std::uint64_t id = rig.submit(sprayGoal(2.0));
  // The aim: 0.208 m up and a 0.2 rad turn at 0.5 m/s^2 and 0.6 rad/s^2, then 1 s still.
  const flight::StraightSegment aim_segment(kStart, 0.2, expectedAim(*rig.setup.vehicle.sprayer), 0.0,
                                            flight::SegmentLimits{0.5, 0.5, 0.6, 0.6});
  std::optional<SkillStatus> done;
  ASSERT_TRUE(rig.runUntil([&] { return (done = rig.finalStatus(id)).has_value(); }, 20.0));
  EXPECT_EQ(done->state, SkillState::succeeded);
  const SprayWindow window = sprayWindow(rig.hardware);
  // The settle stage starts on the tick after the segment has ended.
  const double opens = aim_segment.duration() + 1.0;
  EXPECT_NEAR(window.first_s, opens, 2.5 * kTick);
  EXPECT_NEAR(window.last_s - window.first_s, 2.0, 1.5 * kTick);
  EXPECT_EQ(window.writes, static_cast<int>(std::lround((window.last_s - window.first_s) / kTick)) + 1)
      << "open without a gap";
  EXPECT_NEAR(done->agent_time_s, window.last_s + kTick, 1e-9);
  rig.run(1.0);
  EXPECT_FALSE(rig.hardware.lastCommand().spray_on) << "closed after the duration, still hovering";
  EXPECT_TRUE(rig.hardware.lastCommand().armed);
  EXPECT_EQ(sprayWindow(rig.hardware).writes, window.writes);
}

TEST(SpraySkill, GivenTheVehiclePitchedNoseDownThenTheAimRisesByThePredictedMissAndSettlesAgainBeforeSpraying) {
  SkillRig level(sprayer());
  level.submit(sprayGoal(1.0));
  level.run(12.0);
  SkillRig pitched(sprayer());
  pitched.tilt = Quaternion(Eigen::AngleAxisd(0.01, Vector3::UnitY()));  // 10 mrad nose down
  pitched.submit(sprayGoal(1.0));
  pitched.run(12.0);
  const Vector3 level_aim = level.agent.controlStack().flightSetpoint().translation.position;
  const Vector3 pitched_aim = pitched.agent.controlStack().flightSetpoint().translation.position;
  // The nozzle axis points 10 mrad low: over the 2.75 m standoff the resin
  // would land 2.75 cm low, and the nozzle itself (0.25 m ahead of the body's
  // origin) sits 2.5 mm low; the aim rises by both (one correction; the rest,
  // 0.1 mm, is the fall over the nozzle's slightly shorter standoff).
  EXPECT_NEAR(pitched_aim.z() - level_aim.z(), 2.75 * std::tan(0.01) + 0.25 * std::sin(0.01), 2e-4);
  EXPECT_NEAR(pitched_aim.x(), level_aim.x(), 1e-3);
  EXPECT_NEAR(pitched_aim.y(), level_aim.y(), 1e-9);
  // ... and the settle second starts again.
  EXPECT_NEAR(sprayWindow(pitched.hardware).first_s - sprayWindow(level.hardware).first_s, 1.0, 2.5 * kTick);
}

TEST(SpraySkill, GivenAVehicleThatNeverReachesTheAimThenItFailsNotSettledWithoutSpraying) {
  SkillRig rig(sprayer());
  rig.follow = false;  // stays at the start, 0.21 m below the aim
  const std::uint64_t id = rig.submit(sprayGoal(2.0));
  std::optional<SkillStatus> final;
  ASSERT_TRUE(rig.runUntil([&] { return (final = rig.finalStatus(id)).has_value(); }, 30.0));
  EXPECT_EQ(final->state, SkillState::failed);
  EXPECT_EQ(final->failure, SkillFailure::not_settled);
  const flight::StraightSegment aim_segment(kStart, 0.2, expectedAim(*rig.setup.vehicle.sprayer), 0.0,
                                            flight::SegmentLimits{0.5, 0.5, 0.6, 0.6});
  EXPECT_NEAR(final->agent_time_s, aim_segment.duration() + rig.skills.flight.settle_timeout_s, 2.5 * kTick);
  EXPECT_EQ(sprayWindow(rig.hardware).writes, 0);
}

}  // namespace
}  // namespace bondline::skills
