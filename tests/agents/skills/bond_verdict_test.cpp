// The agent's own verdict on the bond, on the mock hardware: the hold counts,
// at its tick rate, the time its filtered wrist force is outside the resin's
// window (or the glued face off the locked blob), and the detach refuses to
// let go of a sensor whose face is not on the blob. The surface is the
// SpringWall of skill_test_rig.hpp (x = 6 m, facing -x); the reference sensor
// (accelerometer) glues a 40 mm x 40 mm face.
#include <gtest/gtest.h>

#include <cmath>

#include "bondline/agents/contact/blob_overlap.hpp"
#include "bondline/agents/skills/contact_skills.hpp"
#include "skill_test_rig.hpp"

namespace bondline::skills {
namespace {

using testing::goalOf;
using testing::RigOptions;
using testing::SkillRig;

constexpr double kTick = SkillRig::kDt;
constexpr double kPi = 3.14159265358979323846;
const Vector3 kTarget(6.0, 0.0, 3.0);
const Vector3 kNormal(-1.0, 0.0, 0.0);

testing::SpringWall wall() {
  testing::SpringWall wall;
  wall.point = kTarget;
  wall.normal = kNormal;
  wall.bias_tool = Vector3(0.8, 0.05, -0.1);
  return wall;
}

RigOptions options(const testing::SpringWall& surface) {
  RigOptions options;
  options.start = surface.standoffState(testing::referenceSetup(VehicleType::manipulator), ContactSkillParameters{}.standoff_m);
  options.mirror.odometry_period_s = 0.004;
  options.mirror.imu_period_s = 0.002;
  options.mirror.joints_period_s = 0.002;
  return options;
}

// The rig pressed on the wall at 5 N, settled.
class PressedRig {
 public:
  PressedRig() : surface(wall()), rig(options(surface)) {
    surface.attach(rig);
    const auto pressed = rig.runGoal(surface.contactGoal(5.0), 30.0);
    pressed_ = pressed && pressed->state == SkillState::succeeded;
  }
  PressedRig(const PressedRig&) = delete;
  PressedRig& operator=(const PressedRig&) = delete;

  bool pressed() const { return pressed_; }
  // From now on the wrist sensor reads `force_n(t)` along the normal (with
  // the tool's weight and the bias, as the wall's reading), not the wall.
  void scriptForce(std::function<double(double)> force_n) {
    rig.before_update = [this, force_n = std::move(force_n)](double time_s) {
      if (std::lround(time_s / kTick) % 2 != 0) return;  // 500 Hz
      const testing::KinematicState& state = rig.hardware.state();
      const ArmKinematics& kinematics = rig.agent.executor().contactSession()->motion.kinematics();
      const Quaternion tool = state.pose.orientation * kinematics.endEffectorInBody(state.joint_positions).orientation;
      const ArmParameters& arm = *rig.setup.vehicle.arm;
      const Vector3 weight(0.0, 0.0, (arm.tool_mass + arm.sensor.mass_kg) * 9.81);
      ForceTorqueSample sample;
      sample.time_s = time_s;
      sample.force_world = force_n(time_s) * -kNormal + weight;
      sample.force_tool = tool.conjugate() * sample.force_world + surface.bias_tool;
      rig.hardware.next().force_torque = sample;
    };
  }
  // Where the agent estimates the glued face (its estimate and the arm kinematics).
  Vector3 estimatedFace() {
    const control::VehicleEstimate& estimate = rig.agent.estimate();
    return rig.agent.executor().contactSession()->motion.kinematics()
        .endEffectorInWorld(estimate.pose, estimate.joint_positions)
        .position;
  }
  SkillGoal hold(double duration_s, const Vector3& blob_centre, double blob_radius_m) const {
    SkillGoal goal = goalOf(SkillKind::hold);
    goal.force_n = 5.0;
    goal.duration_s = duration_s;
    goal.window_min_n = 3.0;
    goal.window_max_n = 25.0;
    goal.target = blob_centre;
    goal.normal = kNormal;
    goal.blob_radius_m = blob_radius_m;
    goal.required_overlap = blob_radius_m > 0.0 ? 0.5 : 0.0;
    return goal;
  }
  static SkillGoal detach(const Vector3& blob_centre) {
    SkillGoal goal = goalOf(SkillKind::detach);
    goal.target = blob_centre;
    goal.normal = kNormal;
    goal.blob_radius_m = 0.02;
    goal.required_overlap = 0.5;
    return goal;
  }

  testing::SpringWall surface;
  SkillRig rig;

 private:
  bool pressed_ = false;
};

// GIVEN a 40 mm square face and 20 mm-radius blobs WHEN the face is on the
// centre, 30 mm off it, tilted, or the blob has no radius THEN the overlap is
// the disk's share of the square (pi/4), a sliver, the projected share, 0.
TEST(BlobOverlap, GivenASquareFaceOnADiskThenTheOverlapIsTheCoveredShareOfTheFace) {
  const Pose facing{Vector3(6.0, 0.0, 3.0), Quaternion::Identity()};  // tool y, z span the face x = 6 m
  const contact::GluedFace face{facing, 0.04, 0.04};
  const contact::LockedBlob centred{Vector3(6.0, 0.0, 3.0), kNormal, 0.02};
  EXPECT_NEAR(contact::faceOverlapWithBlob(face, centred), kPi / 4.0, 0.01);
  const contact::LockedBlob off{Vector3(6.0, 0.03, 3.0), kNormal, 0.02};
  // The disk reaches 10 mm into the face's far strip: ~0.15 of it.
  EXPECT_GT(contact::faceOverlapWithBlob(face, off), 0.05);
  EXPECT_LT(contact::faceOverlapWithBlob(face, off), 0.25);
  EXPECT_NEAR(contact::inPlaneOffset(face.face.position, off), 0.03, 1e-12);
  const contact::LockedBlob far{Vector3(6.0, 0.08, 3.0), kNormal, 0.02};
  EXPECT_EQ(contact::faceOverlapWithBlob(face, far), 0.0);
  const contact::LockedBlob none{Vector3(6.0, 0.0, 3.0), kNormal, 0.0};
  EXPECT_EQ(contact::faceOverlapWithBlob(face, none), 0.0);
  // A big blob covers the face whole; the face 5 mm proud of the blob's
  // plane (a press's depth) projects onto it unchanged.
  const contact::LockedBlob big{Vector3(6.005, 0.0, 3.0), kNormal, 0.05};
  EXPECT_EQ(contact::faceOverlapWithBlob(face, big), 1.0);
}

// GIVEN a hold on the resin's 3-25 N window at 5 N WHEN the wrist sensor
// reads 1 N for 0.4 s (a sag, scripted at 500 Hz, the agent ticking at
// 1 kHz) THEN the hold reports 0.4 s outside the window, within one tick: the
// filter chain delays both edges of the sag alike.
TEST(HoldBondAccount, GivenASagOfFourTenthsOfASecondThenTheHoldCountsItWithinOneTick) {
  PressedRig pressed;
  ASSERT_TRUE(pressed.pressed());
  const double sag_from = pressed.rig.time() + 1.0;
  pressed.scriptForce([sag_from](double t) { return t >= sag_from - 1e-9 && t < sag_from + 0.4 - 1e-9 ? 1.0 : 5.0; });
  const auto final = pressed.rig.runGoal(pressed.hold(3.0, kTarget, 0.0), 5.0);
  ASSERT_TRUE(final);
  ASSERT_EQ(final->state, SkillState::succeeded) << final->reason;
  EXPECT_NEAR(final->outside_window_s, 0.4, kTick + 1e-9);
  EXPECT_EQ(final->face_overlap, -1.0) << "no blob given, no placement judged";
}

// GIVEN the same hold with no sag THEN nothing is counted (the 5 N press
// stays inside 3-25 N, the face on the blob's centre).
TEST(HoldBondAccount, GivenAPressInsideTheWindowOnTheBlobThenNothingIsCounted) {
  PressedRig pressed;
  ASSERT_TRUE(pressed.pressed());
  const auto final = pressed.rig.runGoal(pressed.hold(2.0, pressed.estimatedFace(), 0.02), 5.0);
  ASSERT_TRUE(final);
  ASSERT_EQ(final->state, SkillState::succeeded) << final->reason;
  EXPECT_EQ(final->outside_window_s, 0.0);
  EXPECT_NEAR(final->face_overlap, kPi / 4.0, 0.02);
}

// GIVEN a hold whose blob lies 30 mm beside the face (radius 20 mm: under a
// fifth of the face over it) WHEN the force stays in the window THEN every
// tick counts: the face is off the resin the whole 2 s.
TEST(HoldBondAccount, GivenTheFaceOffTheBlobThenTheWholeHoldCountsAsOutside) {
  PressedRig pressed;
  ASSERT_TRUE(pressed.pressed());
  const Vector3 beside = pressed.estimatedFace() + Vector3(0.0, 0.03, 0.0);
  const auto final = pressed.rig.runGoal(pressed.hold(2.0, beside, 0.02), 5.0);
  ASSERT_TRUE(final);
  ASSERT_EQ(final->state, SkillState::succeeded) << final->reason;
  EXPECT_NEAR(final->outside_window_s, 2.0, 2.0 * kTick);
  EXPECT_LT(final->face_overlap, 0.5);
}

// GIVEN a held press WHEN the detach is told the blob is 30 mm beside the
// face (radius 20 mm) THEN it never opens the grip, backs off with the
// sensor and fails off_resin saying how much of the face was over it.
TEST(DetachBondVerdict, GivenTheFaceThirtyMillimetresOffATwentyMillimetreBlobThenItKeepsTheSensorAndFailsOffResin) {
  PressedRig pressed;
  ASSERT_TRUE(pressed.pressed());
  const Vector3 beside = pressed.estimatedFace() + Vector3(0.0, 0.0, 0.03);
  const auto final = pressed.rig.runGoal(PressedRig::detach(beside), 10.0);
  ASSERT_TRUE(final);
  EXPECT_EQ(final->state, SkillState::failed);
  EXPECT_EQ(final->failure, SkillFailure::off_resin);
  EXPECT_NE(final->reason.find("not released, the sensor kept"), std::string::npos) << final->reason;
  EXPECT_NE(final->reason.find("30.0 mm from its centre"), std::string::npos) << final->reason;
  EXPECT_LT(final->face_overlap, 0.5);
  for (const testing::RecordedWrite& write : pressed.rig.hardware.writes()) EXPECT_FALSE(write.command.release_payload);
  EXPECT_EQ(pressed.surface.force(pressed.rig), 0.0) << "backed off the surface";
}

// GIVEN the same press WHEN the blob is centred on the face THEN the detach
// lets go at its first tick and succeeds, reporting the overlap (pi/4).
TEST(DetachBondVerdict, GivenTheFaceOnTheBlobsCentreThenItReleases) {
  PressedRig pressed;
  ASSERT_TRUE(pressed.pressed());
  const std::size_t writes_before = pressed.rig.hardware.writes().size();
  const auto final = pressed.rig.runGoal(PressedRig::detach(pressed.estimatedFace()), 10.0);
  ASSERT_TRUE(final);
  EXPECT_EQ(final->state, SkillState::succeeded) << final->reason;
  EXPECT_NEAR(final->face_overlap, kPi / 4.0, 0.02);
  ASSERT_GT(pressed.rig.hardware.writes().size(), writes_before);
  EXPECT_TRUE(pressed.rig.hardware.writes().back().command.release_payload);
}

// GIVEN a detach goal with a blob of no radius but an overlap asked, or an
// overlap above 1, or a window on a detach THEN the agent rejects it naming the field.
TEST(DetachBondVerdict, GivenABadBlobOrWindowThenTheGoalIsRejectedNamingTheField) {
  PressedRig pressed;
  ASSERT_TRUE(pressed.pressed());
  SkillGoal no_radius = PressedRig::detach(kTarget);
  no_radius.blob_radius_m = 0.0;
  auto final = pressed.rig.runGoal(no_radius, 1.0);
  ASSERT_TRUE(final);
  EXPECT_EQ(final->failure, SkillFailure::rejected);
  EXPECT_NE(final->reason.find("blob_radius_m"), std::string::npos) << final->reason;
  SkillGoal too_much = PressedRig::detach(kTarget);
  too_much.required_overlap = 1.5;
  final = pressed.rig.runGoal(too_much, 1.0);
  ASSERT_TRUE(final);
  EXPECT_NE(final->reason.find("required_overlap"), std::string::npos) << final->reason;
  SkillGoal window = PressedRig::detach(kTarget);
  window.window_max_n = 25.0;
  final = pressed.rig.runGoal(window, 1.0);
  ASSERT_TRUE(final);
  EXPECT_NE(final->reason.find("window_min_n, window_max_n: only for hold"), std::string::npos) << final->reason;
}

}  // namespace
}  // namespace bondline::skills
