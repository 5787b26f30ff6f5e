// The manipulator's survey pass on the mock hardware: the corners it flies
// (left of the hint, right, back to the middle, at the clamped standoff),
// facing the surface, with the camera on throughout and after.
#include "bondline/agents/skills/survey_skill.hpp"

#include <gtest/gtest.h>

#include "skill_test_rig.hpp"

namespace bondline::skills {
namespace {

using testing::goalOf;
using testing::hoveringAt;
using testing::RigOptions;
using testing::SkillRig;

constexpr double kTick = SkillRig::kDt;
const Vector3 kHint(6.0, 0.0, 3.0);  // on a wall facing -x

SkillGoal surveyGoal() {
  SkillGoal goal = goalOf(SkillKind::survey);
  goal.target = kHint;
  goal.normal = Vector3(-1.0, 0.0, 0.0);
  return goal;
}

RigOptions at(const Vector3& position) {
  RigOptions options;
  options.start = hoveringAt(position, 0.0, testing::referenceSetup(VehicleType::manipulator).vehicle.arm->home_pose);
  return options;
}

struct Pass {
  std::vector<Vector3> positions;  // the setpoint at each tick
  std::vector<Vector3> velocities;
  std::optional<SkillStatus> final;
};

Pass fly(SkillRig& rig, double limit_s) {
  Pass pass;
  const std::uint64_t id = rig.submit(surveyGoal());
  rig.runUntil(
      [&] {
        pass.positions.push_back(rig.agent.controlStack().flightSetpoint().translation.position);
        pass.velocities.push_back(rig.agent.controlStack().flightSetpoint().translation.velocity);
        EXPECT_TRUE(rig.hardware.lastCommand().camera_enabled) << "camera off at " << rig.time();
        EXPECT_NEAR(rig.agent.controlStack().flightSetpoint().yaw, 0.0, 1e-12) << "facing the wall";
        return (pass.final = rig.finalStatus(id)).has_value();
      },
      limit_s);
  return pass;
}

// Where the setpoint stops (at rest between legs), in order.
std::vector<Vector3> corners(const Pass& pass) {
  std::vector<Vector3> stops;
  for (std::size_t i = 1; i < pass.positions.size(); ++i) {
    const bool at_rest = pass.velocities[i].norm() < 1e-12 && pass.velocities[i - 1].norm() > 0.0;
    if (at_rest) stops.push_back(pass.positions[i]);
  }
  return stops;
}

TEST(SurveySkill, GivenAHintTwoMetresAheadThenThePassRunsLeftRightAndBackToTheMiddleAtThatStandoffWithTheCameraOn) {
  const Vector3 start(4.0, 0.3, 3.2);
  SkillRig rig(at(start));
  const Pass pass = fly(rig, 30.0);
  ASSERT_TRUE(pass.final);
  EXPECT_EQ(pass.final->state, SkillState::succeeded);
  // Along the wall's horizontal tangent (+y), 0.4 m (half_width_m) each side of
  // the point 2 m in front of the hint, at the vehicle's height.
  const std::vector<Vector3> stops = corners(pass);
  ASSERT_EQ(stops.size(), 3u);
  EXPECT_TRUE(stops[0].isApprox(Vector3(4.0, -0.4, 3.2), 1e-9)) << stops[0].transpose();
  EXPECT_TRUE(stops[1].isApprox(Vector3(4.0, 0.4, 3.2), 1e-9)) << stops[1].transpose();
  EXPECT_TRUE(stops[2].isApprox(Vector3(4.0, 0.0, 3.2), 1e-9)) << stops[2].transpose();
  double peak_speed = 0.0;
  for (const Vector3& velocity : pass.velocities) peak_speed = std::max(peak_speed, velocity.norm());
  EXPECT_NEAR(peak_speed, rig.skills.survey.speed, 1e-9);
  // 0.7 m, 0.8 m and 0.4 m at 0.25 m/s with 0.3 m/s^2 ramps.
  const auto leg = [](double length) { return length / 0.25 + 0.25 / 0.3; };
  EXPECT_NEAR(pass.final->agent_time_s, leg(0.7) + leg(0.8) + leg(0.4), 3.5 * kTick);
  // Done, it holds the middle with the camera still on (the orchestrator waits for a lock).
  rig.run(2.0);
  EXPECT_TRUE(rig.hardware.lastCommand().camera_enabled);
  EXPECT_TRUE(rig.agent.controlStack().flightSetpoint().translation.position.isApprox(Vector3(4.0, 0.0, 3.2), 1e-12));
}

TEST(SurveySkill, GivenAVehicleCloserThanTheMinimumStandoffThenThePassKeepsTheCameraThatFarOff) {
  SkillRig rig(at(Vector3(5.5, 0.0, 3.0)));  // 0.5 m off the wall
  const Pass pass = fly(rig, 30.0);
  ASSERT_TRUE(pass.final);
  EXPECT_EQ(pass.final->state, SkillState::succeeded);
  for (const Vector3& stop : corners(pass)) EXPECT_NEAR(stop.x(), kHint.x() - rig.skills.survey.min_standoff_m, 1e-9);
}

TEST(SurveySkill, GivenAVehicleFartherThanTheMaximumStandoffThenThePassComesInToIt) {
  SkillRig rig(at(Vector3(1.0, 0.0, 3.0)));  // 5 m off
  const Pass pass = fly(rig, 60.0);
  ASSERT_TRUE(pass.final);
  EXPECT_EQ(pass.final->state, SkillState::succeeded);
  for (const Vector3& stop : corners(pass)) EXPECT_NEAR(stop.x(), kHint.x() - rig.skills.survey.max_standoff_m, 1e-9);
}

TEST(SurveySkill, GivenTheCameraStreamingForTheSurveyWhenTheSurveyIsReplacedThenTheCameraGoesOff) {
  SkillRig rig(at(Vector3(4.0, 0.0, 3.0)));
  rig.submit(surveyGoal());
  rig.run(1.0);
  EXPECT_TRUE(rig.hardware.lastCommand().camera_enabled);
  rig.submit(goalOf(SkillKind::hover));
  rig.step();
  EXPECT_FALSE(rig.hardware.lastCommand().camera_enabled);
}

}  // namespace
}  // namespace bondline::skills
