// The skills on the surface on the mock hardware: contact, hold, detach and
// the stiffness measurement they feed. The surface is the test's SpringWall
// (skill_test_rig.hpp): a wall at x = 6 m facing -x that pushes back k times
// the contact face's depth in it (F = k * penetration along the normal), read
// by a wrist sensor at 500 Hz that also carries the tool's weight and a bias
// (the zero removes both).
#include "bondline/agents/skills/contact_skills.hpp"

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
const Vector3 kTarget(6.0, 0.0, 3.0);
const Vector3 kNormal(-1.0, 0.0, 0.0);

// The wall of the file's header comment, with a 0.8 N bias along the rod
// (above the contact threshold: only the zero keeps it from reading as contact).
testing::SpringWall referenceWall() {
  testing::SpringWall wall;
  wall.point = kTarget;
  wall.normal = kNormal;
  wall.bias_tool = Vector3(0.8, 0.05, -0.1);
  return wall;
}

class ContactRig {
 public:
  explicit ContactRig(testing::SpringWall wall_in = referenceWall(), const SkillParameters& skills = {})
      : wall(wall_in), rig(options(wall, skills)) {
    wall.attach(rig);
  }
  ContactRig(const ContactRig&) = delete;
  ContactRig& operator=(const ContactRig&) = delete;

  static RigOptions options(const testing::SpringWall& wall, const SkillParameters& skills = {}) {
    RigOptions options;
    options.skills = skills;
    options.start = wall.standoffState(testing::referenceSetup(VehicleType::manipulator), SkillParameters{}.contact.standoff_m);
    // The reference sensor rates: odometry 250 Hz, IMU and encoders 500 Hz.
    options.mirror.odometry_period_s = 0.004;
    options.mirror.imu_period_s = 0.002;
    options.mirror.joints_period_s = 0.002;
    return options;
  }

  Vector3 face() const { return wall.face(rig); }
  double penetration() const { return wall.penetration(rig); }
  double trueForce() const { return wall.force(rig); }
  SkillGoal contactGoal(double force_n = 5.0) const { return wall.contactGoal(force_n); }
  double filteredNormalForce() const { return rig.agent.executor().filteredForce().dot(-kNormal); }
  const ContactSession& session() const { return *rig.agent.executor().contactSession(); }

  testing::SpringWall wall;
  SkillRig rig;
};

// What the tests look at, each tick.
struct ContactTick {
  double time_s = 0.0;
  Vector3 planned = Vector3::Zero();  // the skill's end-effector point x_e
  Vector3 face = Vector3::Zero();     // where the contact face is (the mock's state)
  double filtered_n = 0.0;            // the agent's filtered normal force
  double true_n = 0.0;                // the wall's push
  double reference_n = 0.0;           // the session's force reference
  bool established = false;
  StiffnessWindow window = StiffnessWindow::none;
  bool release = false;               // written to the hardware
};

std::optional<SkillStatus> record(ContactRig& contact, std::uint64_t id, double limit_s, std::vector<ContactTick>& ticks) {
  std::optional<SkillStatus> final;
  contact.rig.runUntil(
      [&] {
        const ContactSession& session = contact.session();
        ticks.push_back(ContactTick{contact.rig.time() - kTick, session.motion.plannedEndEffector(), contact.face(),
                                    contact.filteredNormalForce(), contact.trueForce(), session.force_n,
                                    session.established, session.window,
                                    contact.rig.hardware.lastCommand().release_payload});
        return (final = contact.rig.finalStatus(id)).has_value();
      },
      limit_s);
  return final;
}

// The first tick at or after `time_s`.
const ContactTick& at(const std::vector<ContactTick>& ticks, double time_s) {
  for (const ContactTick& tick : ticks) {
    if (tick.time_s >= time_s - 0.5 * kTick) return tick;
  }
  return ticks.back();
}

std::size_t firstEstablished(const std::vector<ContactTick>& ticks) {
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    if (ticks[i].established) return i;
  }
  return ticks.size();
}

// Contact made and settled at `force_n`; the test goes on from there.
void pressOn(ContactRig& contact, double force_n = 5.0) {
  const auto final = contact.rig.runGoal(contact.contactGoal(force_n), 30.0);
  ASSERT_TRUE(final);
  ASSERT_EQ(final->state, SkillState::succeeded) << final->reason;
}

SkillGoal holdGoal(double duration_s, double force_n = 5.0) {
  SkillGoal goal = goalOf(SkillKind::hold);
  goal.force_n = force_n;
  goal.duration_s = duration_s;
  return goal;
}

TEST(ContactSkill, GivenTheStandoffThenItSettlesForSettleSThenZeroesTheSensorAndApproachesFastThenSlow) {
  ContactRig contact;
  const std::uint64_t id = contact.rig.submit(contact.contactGoal());
  std::vector<ContactTick> ticks;
  record(contact, id, 8.0, ticks);
  const ContactSkillParameters& parameters = contact.rig.skills.contact;
  const Vector3 standoff = kTarget + parameters.standoff_m * kNormal;
  // Settling: x_e stays at the standoff; the sensor still reads its bias
  // (0.8 N along the rod, the normal here) and nothing counts as contact.
  for (const ContactTick& tick : ticks) {
    if (tick.time_s >= parameters.settle_s - 0.5 * kTick) break;
    EXPECT_TRUE(tick.planned.isApprox(standoff, 1e-12));
    EXPECT_FALSE(tick.established);
    EXPECT_EQ(tick.window, StiffnessWindow::none);
  }
  EXPECT_NEAR(at(ticks, 1.9).filtered_n, 0.8, 1e-3);
  // The zero at 2 s: from then on the bias and the tool's weight read nothing.
  EXPECT_NEAR(at(ticks, 2.0).filtered_n, 0.0, 1e-6);
  EXPECT_NEAR(at(ticks, 3.0).filtered_n, 0.0, 1e-6);
  EXPECT_EQ(at(ticks, 2.0).window, StiffnessWindow::approach);
  // x_e along the inward normal at approach_speed (0.1 m/s) for the first
  // 0.45 m, then at slow_factor (a quarter) for the last slow_distance_m (5 cm).
  const auto planned_speed = [&](double from, double to) {
    return (at(ticks, to).planned - at(ticks, from).planned).dot(-kNormal) / (to - from);
  };
  EXPECT_NEAR(planned_speed(2.5, 6.5), 0.1, 1e-9);
  EXPECT_NEAR(planned_speed(6.6, 7.9), 0.025, 1e-9);
  EXPECT_NEAR((at(ticks, 6.5).planned - standoff).dot(-kNormal), 0.45, 1e-9);
  EXPECT_NEAR(at(ticks, 5.0).planned.y(), 0.0, 1e-12);
  EXPECT_NEAR(at(ticks, 5.0).planned.z(), kTarget.z(), 1e-12);
  // The tool follows it (the impedance's transient from the settle's bias has gone by then).
  const auto face_speed = [&](double from, double to) {
    return (at(ticks, to).face - at(ticks, from).face).dot(-kNormal) / (to - from);
  };
  EXPECT_NEAR(face_speed(4.0, 6.0), 0.1, 0.002);
  EXPECT_NEAR(face_speed(7.0, 7.9), 0.025, 0.001);
  EXPECT_FALSE(ticks.back().established);
}

TEST(ContactSkill, GivenAHoverFirstThenTheForceChainIsIdleAndTheContactWithoutSettleZeroesOnceItsWindowsAreFull) {
  SkillParameters skills;
  skills.contact.settle_s = 0.0;
  ContactRig contact(referenceWall(), skills);
  SkillGoal hover = goalOf(SkillKind::hover);
  hover.duration_s = 0.5;
  ASSERT_EQ(contact.rig.runGoal(hover, 2.0)->state, SkillState::succeeded);
  contact.rig.run(0.3);  // hovering on after the goal
  // A flight skill does not use the sensor: the chain is idle, and the force
  // the agent shows is the latest reading as it came, in the world frame
  // (no zero yet: the tool's weight and the bias), not a stale filter output.
  const skills::SkillExecutor& executor = contact.rig.agent.executor();
  EXPECT_FALSE(executor.forceFiltering());
  const testing::KinematicState& state = contact.rig.hardware.state();
  const ArmKinematics kinematics(*contact.rig.setup.vehicle.arm);
  const Quaternion tool = state.pose.orientation * kinematics.endEffectorInBody(state.joint_positions).orientation;
  const ArmParameters& arm = *contact.rig.setup.vehicle.arm;
  const Vector3 weight(0.0, 0.0, (arm.tool_mass + arm.sensor.mass_kg) * 9.81);
  const Vector3 expected = weight + tool * contact.wall.bias_tool;
  EXPECT_LT((executor.filteredForce() - expected).norm(), 1e-12);

  // The contact starts the chain afresh. Without a settle the zero waits for
  // the median (21 samples) and the average (10) windows: 21 samples at
  // 500 Hz, i.e. 40-42 ms, not the first tick, where one sample would be
  // taken for the zero.
  const double start = contact.rig.time();
  const std::uint64_t id = contact.rig.submit(contact.contactGoal());
  std::vector<ContactTick> ticks;
  record(contact, id, 0.2, ticks);
  EXPECT_TRUE(executor.forceFiltering());
  double zeroed_at = -1.0;
  for (const ContactTick& tick : ticks) {
    if (tick.window == StiffnessWindow::approach) {
      zeroed_at = tick.time_s;
      break;
    }
  }
  ASSERT_GE(zeroed_at, 0.0) << "the zero never came";
  EXPECT_NEAR(zeroed_at - start, 0.041, 0.0025);
  EXPECT_NEAR(at(ticks, zeroed_at).filtered_n, 0.0, 1e-6);
  EXPECT_NEAR(at(ticks, zeroed_at + 0.1).filtered_n, 0.0, 1e-6) << "the zero took the bias and the weight";
}

TEST(ContactSkill, GivenTheWallThenContactIsTheFilteredForceCrossingTheThresholdAndTheForceRampsAndSettles) {
  ContactRig contact;
  const std::uint64_t id = contact.rig.submit(contact.contactGoal(5.0));
  std::vector<ContactTick> ticks;
  const auto final = record(contact, id, 30.0, ticks);
  ASSERT_TRUE(final);
  ASSERT_EQ(final->state, SkillState::succeeded) << final->reason;
  const ContactSkillParameters& parameters = contact.rig.skills.contact;
  const std::size_t touch = firstEstablished(ticks);
  ASSERT_LT(touch, ticks.size());
  ASSERT_GT(touch, 0u);
  // Contact: the first tick whose filtered normal force exceeds the threshold (0.5 N) ...
  EXPECT_GT(ticks[touch].filtered_n, parameters.contact_threshold_n);
  EXPECT_LE(ticks[touch - 1].filtered_n, parameters.contact_threshold_n);
  // ... which lags the wall's push (the filter chain's ~80 ms): 2 N by then.
  EXPECT_NEAR(ticks[touch].true_n, 2.0, 0.1);
  // The wall is 0.5 m ahead: 0.45 m fast, then 2 s over the last 5 cm; the face
  // touches at 8.5 s (after the 2 s settle), detected 80 ms later.
  EXPECT_NEAR(ticks[touch].time_s, 8.58, 0.01);
  // x_e is the deeper of the planned and the measured point.
  EXPECT_GE(contact.session().contact_point.x(), contact.wall.point.x());
  EXPECT_EQ(ticks[touch].window, StiffnessWindow::pressing);
  // The reference rises over force_ramp_s (0.5 s) from zero.
  EXPECT_NEAR(at(ticks, ticks[touch].time_s + 0.25).reference_n, 2.5, 0.01);
  EXPECT_NEAR(at(ticks, ticks[touch].time_s + parameters.force_ramp_s).reference_n, 5.0, 1e-9);
  // Steady-hold samples for the stiffness from 1 s after the ramp.
  EXPECT_EQ(at(ticks, ticks[touch].time_s + 1.45).window, StiffnessWindow::pressing);
  EXPECT_EQ(at(ticks, ticks[touch].time_s + 1.55).window, StiffnessWindow::steady_hold);
  // Success: within force_tolerance (10 %) of 5 N for force_settled_s (1 s), from the last entry into the band.
  double entered = -1.0;
  for (std::size_t i = touch; i < ticks.size(); ++i) {
    const bool within = std::abs(ticks[i].filtered_n - 5.0) <= 0.5 && ticks[i].reference_n >= 5.0;
    if (!within) entered = -1.0;
    else if (entered < 0.0) entered = ticks[i].time_s;
  }
  ASSERT_GT(entered, 0.0);
  EXPECT_NEAR(final->agent_time_s, entered + parameters.force_settled_s, 1.5 * kTick);
  // Measured here: into the band 2.71 s after the touch, 4.74 N at success.
  EXPECT_NEAR(entered - ticks[touch].time_s, 2.71, 0.05);
  EXPECT_NEAR(ticks.back().true_n, 4.74, 0.05);
  EXPECT_TRUE(contact.rig.agent.executor().inContact());
  EXPECT_TRUE(contact.rig.agent.state(contact.rig.time()).in_contact);
}

TEST(ContactSkill, GivenNoSurfaceThenItGivesUpPastTheOvershootWithNoContact) {
  testing::SpringWall absent = referenceWall();
  absent.present = false;
  ContactRig contact(absent);
  const std::uint64_t id = contact.rig.submit(contact.contactGoal());
  std::vector<ContactTick> ticks;
  const auto final = record(contact, id, 30.0, ticks);
  ASSERT_TRUE(final);
  EXPECT_EQ(final->state, SkillState::failed);
  EXPECT_EQ(final->failure, SkillFailure::no_contact);
  const ContactSkillParameters& parameters = contact.rig.skills.contact;
  // x_e stops overshoot_m (15 cm) past the expected surface ...
  double deepest = -1e9;
  for (const ContactTick& tick : ticks) deepest = std::max(deepest, tick.planned.x());
  EXPECT_NEAR(deepest, kTarget.x() + parameters.overshoot_m, 1e-9);
  // ... reached 2 s + 4.5 s + 0.2 m / 0.025 m/s after the goal; 5 s more before giving up.
  EXPECT_NEAR(final->agent_time_s, 2.0 + 4.5 + 8.0 + 5.0, 1.5 * kTick);
  EXPECT_FALSE(contact.rig.agent.executor().inContact());
  // Then it hovers where it is (nothing to back off from).
  contact.rig.run(0.5);
  EXPECT_EQ(contact.rig.agent.lastTick().command.contact_normal, Vector3::Zero());
  EXPECT_TRUE(contact.rig.agent.lastTick().command.armed);
}

TEST(HoldSkill, GivenContactThenItHoldsTheForceForItsDurationAndCountsTheRemainingTimeDown) {
  ContactRig contact;
  pressOn(contact);
  const double start = contact.rig.time();
  const std::uint64_t id = contact.rig.submit(holdGoal(6.0));
  std::vector<ContactTick> ticks;
  const auto final = record(contact, id, 10.0, ticks);
  ASSERT_TRUE(final);
  ASSERT_EQ(final->state, SkillState::succeeded) << final->reason;
  EXPECT_NEAR(final->agent_time_s - start, 6.0, 1.5 * kTick);
  double sum = 0.0;
  double lowest = 1e9;
  for (const ContactTick& tick : ticks) {
    sum += tick.true_n;
    lowest = std::min(lowest, tick.true_n);
    EXPECT_EQ(tick.window, StiffnessWindow::steady_hold);
    EXPECT_TRUE(tick.established);
    EXPECT_DOUBLE_EQ(tick.reference_n, 5.0);
  }
  // Measured: 4.74 N at the start, converging on 5 N.
  EXPECT_NEAR(sum / ticks.size(), 4.9, 0.1);
  EXPECT_GT(lowest, 4.7);
  EXPECT_NEAR(ticks.back().true_n, 5.0, 0.05);
  int running = 0;
  for (const SkillStatus& status : contact.rig.statusesOf(id)) {
    if (status.state != SkillState::running) continue;
    EXPECT_NEAR(status.remaining_s, 6.0 - (status.agent_time_s - start), 1e-9);
    ++running;
  }
  EXPECT_EQ(running, 11);  // every 0.5 s after the acceptance
  // Done, it keeps pressing until the next goal.
  contact.rig.run(1.0);
  EXPECT_TRUE(contact.rig.agent.executor().inContact());
  EXPECT_GT(contact.trueForce(), 4.5);
}

TEST(HoldSkill, GivenTheSurfaceGoneThenItFailsContactLostAfterContactLostSBelowTheThreshold) {
  ContactRig contact;
  pressOn(contact);
  const std::uint64_t id = contact.rig.submit(holdGoal(60.0));
  contact.rig.run(1.0);
  contact.wall.present = false;
  std::vector<ContactTick> ticks;
  const auto final = record(contact, id, 5.0, ticks);
  ASSERT_TRUE(final);
  EXPECT_EQ(final->state, SkillState::failed);
  EXPECT_EQ(final->failure, SkillFailure::contact_lost);
  double below = -1.0;
  for (const ContactTick& tick : ticks) {
    if (tick.filtered_n < contact.rig.skills.contact.contact_threshold_n) {
      below = tick.time_s;
      break;
    }
  }
  ASSERT_GT(below, 0.0);
  EXPECT_NEAR(final->agent_time_s - below, contact.rig.skills.contact.contact_lost_s, 1.5 * kTick);
  EXPECT_FALSE(contact.rig.agent.executor().inContact());
  EXPECT_EQ(contact.session().window, StiffnessWindow::none);
}

// The hold alone on a session in contact, fed scripted wrist samples (500 Hz)
// with the vehicle still at the wall: how long the filtered force stays under
// the threshold decides, not the plant (on the rig a long dip lets the tool
// run in and bounce off).
class HoldOnScriptedForce : public ::testing::Test {
 protected:
  HoldOnScriptedForce()
      : kinematics_(std::make_shared<const ArmKinematics>(*setup_.vehicle.arm)),
        session_(kinematics_, setup_.controller.contact, setup_.vehicle.totalMass()) {
    const contact::ApproachGeometry geometry = contact::approachGeometry(*kinematics_, kNormal, 0.0);
    session_.motion.setGeometry(geometry);
    session_.established = true;
    session_.contact_point = kTarget;
    session_.force_n = 5.0;
    estimate_.pose = hoveringAt(kTarget - geometry.end_effector_in_body).pose;
    estimate_.joint_positions = geometry.joints;
    estimate_.valid = true;
  }

  // Ticks at 1 kHz for `seconds`, the sensor reading `force_n` along the normal; counts the filtered force under the threshold.
  void run(HoldSkill& hold, double seconds, double force_n) {
    const Quaternion tool = session_.motion.toolOrientation(estimate_);
    for (long end = ticks_ + std::lround(seconds / kTick); ticks_ < end; ++ticks_) {
      const double t = static_cast<double>(ticks_) * kTick;
      if (ticks_ % 2 == 0) {
        ForceTorqueSample sample;
        sample.time_s = t;
        sample.force_tool = tool.conjugate() * (force_n * Vector3::UnitX());
        session_.absorbForce(sample, estimate_);
      }
      hold.update(SkillInputs{t, estimate_});
      if (session_.motion.measuredNormalForce() < parameters_.contact_threshold_n) {
        if (below_since_ < 0.0) below_since_ = t;
        longest_below_ = std::max(longest_below_, t - below_since_ + kTick);
      } else {
        below_since_ = -1.0;
      }
      if (hold.phase() == SkillPhase::failed && failed_at_ < 0.0) failed_at_ = t;
    }
  }

  const VehicleSetup& setup_ = testing::referenceSetup(VehicleType::manipulator);
  const ContactSkillParameters parameters_;
  std::shared_ptr<const ArmKinematics> kinematics_;
  ContactSession session_;
  control::VehicleEstimate estimate_;
  long ticks_ = 0;
  double below_since_ = -1.0;
  double longest_below_ = 0.0;
  double failed_at_ = -1.0;
};

TEST_F(HoldOnScriptedForce, GivenTheForceUnderTheThresholdForLessThanContactLostSThenTheHoldGoesOn) {
  HoldSkill hold(session_, 5.0, 3.0, parameters_);
  run(hold, 1.0, 5.0);
  run(hold, 0.3, 0.0);  // the filter chain turns 0.3 s of nothing into ~0.22 s under 0.5 N
  run(hold, 2.0, 5.0);
  EXPECT_GT(longest_below_, 0.15);
  EXPECT_LT(longest_below_, parameters_.contact_lost_s);
  EXPECT_EQ(hold.phase(), SkillPhase::succeeded);
  EXPECT_TRUE(session_.established);
}

TEST_F(HoldOnScriptedForce, GivenTheForceUnderTheThresholdForContactLostSThenContactLostAndTheSessionIsOffTheSurface) {
  HoldSkill hold(session_, 5.0, 30.0, parameters_);
  run(hold, 1.0, 5.0);
  run(hold, 0.5, 0.0);
  ASSERT_EQ(hold.phase(), SkillPhase::failed);
  EXPECT_EQ(hold.failure(), SkillFailure::contact_lost);
  EXPECT_NEAR(failed_at_ - below_since_, parameters_.contact_lost_s, 1.5 * kTick);
  EXPECT_FALSE(session_.established);
  EXPECT_EQ(session_.window, StiffnessWindow::none);
}

// GIVEN a hold whose surface gives way under the tool (the sensor keeps
// reading 2 N of the 5 N asked, above the contact threshold, while the tool
// goes nowhere) WHEN the impedance drives the command deeper THEN it stops at
// the press depth limit and, held there short of the force for
// contact_lost_s, the hold fails contact_lost saying why: no runaway press.
TEST_F(HoldOnScriptedForce, GivenASurfaceThatGivesWayThenThePressStopsAtTheDepthLimitAndTheHoldFails) {
  HoldSkill hold(session_, 5.0, 600.0, parameters_);
  run(hold, 1.0, 5.0);
  ASSERT_EQ(hold.phase(), SkillPhase::running);
  EXPECT_FALSE(session_.motion.pressLimited());
  run(hold, 120.0, 2.0);
  ASSERT_EQ(hold.phase(), SkillPhase::failed);
  EXPECT_EQ(hold.failure(), SkillFailure::contact_lost);
  EXPECT_NE(hold.reason().find("pressed 0.25 m past the contact point without reaching 5.0 N"), std::string::npos)
      << hold.reason();
  EXPECT_LT(longest_below_, parameters_.contact_lost_s) << "it failed on the limit, not on the threshold";
  EXPECT_FALSE(session_.established);
}

TEST_F(HoldOnScriptedForce, GivenAHoldThenRemainingSecondsCountTheDurationDown) {
  HoldSkill hold(session_, 5.0, 3.0, parameters_);
  run(hold, 1.0, 5.0);
  EXPECT_NEAR(hold.remainingSeconds(), 2.0 + kTick, 1e-9);
  EXPECT_NEAR(hold.progress(), (1.0 - kTick) / 3.0, 1e-9);
  run(hold, 2.0, 5.0);
  EXPECT_EQ(hold.phase(), SkillPhase::running) << "2.999 s";
  EXPECT_NEAR(hold.remainingSeconds(), kTick, 1e-9);
  run(hold, kTick, 5.0);
  EXPECT_EQ(hold.phase(), SkillPhase::succeeded) << "3 s";
  EXPECT_EQ(hold.remainingSeconds(), 0.0);
}

TEST(HoldSkill, GivenASessionWithoutContactThenTheSkillFailsNotInContact) {
  const VehicleSetup& setup = testing::referenceSetup(VehicleType::manipulator);
  ContactSession session(std::make_shared<const ArmKinematics>(*setup.vehicle.arm), setup.controller.contact,
                         setup.vehicle.totalMass());
  const ContactSkillParameters parameters;
  HoldSkill hold(session, 5.0, 10.0, parameters);
  control::VehicleEstimate estimate;
  estimate.pose = hoveringAt(Vector3(5.0, 0.0, 3.0)).pose;
  estimate.valid = true;
  const SkillTick tick = hold.update(SkillInputs{1.0, estimate});
  EXPECT_EQ(hold.phase(), SkillPhase::failed);
  EXPECT_EQ(hold.failure(), SkillFailure::not_in_contact);
  EXPECT_TRUE(tick.command.armed);
  EXPECT_EQ(tick.command.contact_normal, Vector3::Zero()) << "not pressing";
}

TEST(DetachSkill, GivenAHeldContactThenItReleasesFirstAndBacksOffAlongTheNormalAtOnceAsTheForceRampsDown) {
  ContactRig contact;
  pressOn(contact);
  ASSERT_EQ(contact.rig.runGoal(holdGoal(1.0), 5.0)->state, SkillState::succeeded);
  const Vector3 contact_point = contact.session().contact_point;
  const double start = contact.rig.time();
  const std::uint64_t id = contact.rig.submit(goalOf(SkillKind::detach));
  std::vector<ContactTick> ticks;
  const auto final = record(contact, id, 10.0, ticks);
  ASSERT_TRUE(final);
  ASSERT_EQ(final->state, SkillState::succeeded) << final->reason;
  const ContactSkillParameters& parameters = contact.rig.skills.contact;
  // The grip opens at the first tick, while the sensor is still pressed on.
  EXPECT_TRUE(ticks.front().release);
  EXPECT_GT(ticks.front().true_n, 4.5);
  for (const ContactTick& tick : ticks) EXPECT_TRUE(tick.release);
  // Let go of, the sensor is a box the bare rod must not hit: x_e backs off
  // along the normal from the first tick, at twice the approach speed, while
  // the reference falls linearly to zero over force_ramp_s.
  const double retract_speed = 2.0 * parameters.approach_speed;
  EXPECT_NEAR(at(ticks, start + 0.25).reference_n, 0.5 * 5.0, 0.02);
  const Vector3 early = at(ticks, start + 0.25).planned - contact_point;
  EXPECT_NEAR(early.dot(kNormal), retract_speed * 0.25, retract_speed * kTick + 1e-9);
  EXPECT_LT((early - early.dot(kNormal) * kNormal).norm(), 1e-12) << "straight out along the normal";
  EXPECT_TRUE(at(ticks, start + 0.25).established);
  EXPECT_NEAR(at(ticks, start + parameters.force_ramp_s).reference_n, 0.0, 1e-9);
  EXPECT_FALSE(at(ticks, start + parameters.force_ramp_s + kTick).established);
  EXPECT_NEAR((at(ticks, start + 2.0).planned - contact_point).dot(kNormal), retract_speed * 2.0,
              retract_speed * kTick + 1e-9);
  EXPECT_NEAR(final->agent_time_s - start, parameters.retract_m / retract_speed, 1.5 * kTick);
  EXPECT_NEAR((ticks.back().planned - contact_point).dot(kNormal), parameters.retract_m, 1e-9);
  EXPECT_NEAR((contact.face() - contact_point).dot(kNormal), parameters.retract_m, 0.01);
  EXPECT_EQ(contact.trueForce(), 0.0);
  EXPECT_FALSE(contact.rig.agent.executor().inContact());
  // The gripper stays open for the rest of the flight.
  contact.rig.run(1.0);
  EXPECT_TRUE(contact.rig.hardware.lastCommand().release_payload);
}

TEST(DetachSkill, GivenKeepPayloadThenItBacksOffStillHoldingTheSensor) {
  ContactRig contact;
  pressOn(contact);
  SkillGoal detach = goalOf(SkillKind::detach);
  detach.keep_payload = true;
  const auto final = contact.rig.runGoal(detach, 10.0);
  ASSERT_TRUE(final);
  EXPECT_EQ(final->state, SkillState::succeeded);
  for (const testing::RecordedWrite& write : contact.rig.hardware.writes()) EXPECT_FALSE(write.command.release_payload);
  EXPECT_EQ(contact.trueForce(), 0.0);
}

TEST(ContactSkills, GivenAPressOnAKnownSpringThenTheStiffnessEstimateIsNearItsStiffness) {
  for (const double stiffness : {1000.0, 300.0}) {
    testing::SpringWall wall = referenceWall();
    wall.stiffness = stiffness;
    ContactRig contact(wall);
    const std::uint64_t id = contact.rig.submit(contact.contactGoal());
    contact.rig.run(6.0);  // approaching
    EXPECT_FALSE(contact.session().stiffness.touched()) << stiffness;
    EXPECT_FALSE(contact.session().stiffness.estimate()) << stiffness;
    std::optional<SkillStatus> contacted;
    ASSERT_TRUE(contact.rig.runUntil([&] { return (contacted = contact.rig.finalStatus(id)).has_value(); }, 20.0));
    ASSERT_EQ(contacted->state, SkillState::succeeded);
    EXPECT_TRUE(contact.session().stiffness.touched()) << stiffness;
    ASSERT_EQ(contact.rig.runGoal(holdGoal(15.0), 20.0)->state, SkillState::succeeded);
    const auto estimate = contact.session().stiffness.estimate();
    ASSERT_TRUE(estimate) << stiffness;
    EXPECT_TRUE(estimate->resolved) << stiffness;
    EXPECT_TRUE(estimate->settled) << stiffness;
    EXPECT_NEAR(estimate->force_n, 5.0, 0.01) << stiffness;
    // The travel from the touch (0.1 N) to the held force is (f - 0.1 N) / k;
    // the line read at the touch comes out 0.05-0.07 mm deep (the tool slows
    // as the force rises; the estimator allows 0.12 mm for it).
    EXPECT_NEAR(estimate->travel_m, (estimate->force_n - 0.1) / stiffness, 0.1e-3) << stiffness;
    // Measured: 1010 N/m on 1000, 301 on 300.
    EXPECT_NEAR(estimate->stiffness_n_per_m, stiffness, 0.015 * stiffness);
    EXPECT_LT(estimate->lower_bound_n_per_m, stiffness);
    EXPECT_GT(estimate->upper_bound_n_per_m, stiffness);
  }
}


TEST(ContactSkills, GivenOneMillimetreOfOdometryNoiseThenTheStiffnessIntervalStillHoldsTheTrueStiffness) {
  // The reference odometry's noise (1 mm per axis at 250 Hz), seeded: on
  // 1e3 N/m the travel (4.9 mm) is resolved; on 1e4 N/m (0.49 mm against
  // 0.2 mm of error) it may be only a lower bound, but the interval holds k.
  for (const double stiffness : {1000.0, 1e4}) {
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      SCOPED_TRACE(std::to_string(stiffness) + " N/m, seed " + std::to_string(seed));
      testing::SpringWall wall = referenceWall();
      wall.stiffness = stiffness;
      RigOptions options = ContactRig::options(wall);
      options.mirror.position_noise_m = 1e-3;
      options.mirror.seed = seed;
      SkillRig rig(options);
      wall.attach(rig);
      ASSERT_EQ(rig.runGoal(wall.contactGoal(5.0), 30.0)->state, SkillState::succeeded);
      ASSERT_EQ(rig.runGoal(holdGoal(15.0), 20.0)->state, SkillState::succeeded);
      const auto estimate = rig.agent.executor().contactSession()->stiffness.estimate();
      ASSERT_TRUE(estimate);
      // Measured: the travel's standard error 0.21-0.22 mm.
      EXPECT_NEAR(estimate->travel_std_m, 0.21e-3, 0.02e-3);
      EXPECT_LE(estimate->lower_bound_n_per_m, stiffness);
      EXPECT_GE(estimate->upper_bound_n_per_m, stiffness);
      if (stiffness == 1000.0) {
        EXPECT_TRUE(estimate->resolved);
        EXPECT_NEAR(estimate->stiffness_n_per_m, stiffness, 0.05 * stiffness);  // measured 956..1011
      }
    }
  }
}

}  // namespace
}  // namespace bondline::skills
