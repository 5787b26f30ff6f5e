// The approach on the mock hardware, planned inline (no model in the loop):
// the vehicle holds where it was until the modelled planning latency has
// passed, then flies the plan to the standoff in front of the target with the
// arm at q*; a plan that fails fails the skill, a plan that never comes keeps
// the vehicle holding.
#include "bondline/agents/skills/approach_skill.hpp"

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
constexpr double kLatency = 0.3;  // s
const Vector3 kTarget(6.0, 0.0, 3.0);
const Vector3 kNormal(-1.0, 0.0, 0.0);
const Vector3 kStart(3.0, 0.5, 2.8);
constexpr double kStartYaw = 0.3;

// Runs every job at once and never lets the skill use it.
class NeverReadyWorker final : public ComputeWorker {
 public:
  [[nodiscard]] ComputeTicket start(double time_s, std::function<void()> job) override {
    ++started;
    return inline_.start(time_s, std::move(job));
  }
  [[nodiscard]] bool ready(const ComputeTicket&, double) const override { return false; }
  int started = 0;

 private:
  InlineComputeWorker inline_;
};

const Vector3& homePose() { return testing::referenceSetup(VehicleType::manipulator).vehicle.arm->home_pose; }

RigOptions withPlanner(ComputeWorker& planner) {
  RigOptions options;
  options.planner = &planner;
  options.start = hoveringAt(kStart, kStartYaw, homePose());
  return options;
}

SkillGoal approachGoal(const Vector3& target = kTarget) {
  SkillGoal goal = goalOf(SkillKind::approach);
  goal.target = target;
  goal.normal = kNormal;
  return goal;
}

struct Tick {
  double time_s = 0.0;
  control::FlightSetpoint setpoint;
  Vector3 joints = Vector3::Zero();
  Vector3 joint_rates = Vector3::Zero();
};

// Steps until the goal ends or the limit, recording the setpoint and the joint setpoint of each tick.
std::optional<SkillStatus> record(SkillRig& rig, std::uint64_t id, double limit_s, std::vector<Tick>& ticks) {
  std::optional<SkillStatus> final;
  rig.runUntil(
      [&] {
        const SkillTick& tick = rig.agent.lastTick();
        ticks.push_back(Tick{rig.time() - kTick, rig.agent.controlStack().flightSetpoint(),
                             tick.command.joints.value_or(Vector3::Constant(std::nan(""))), tick.joint_rates});
        return (final = rig.finalStatus(id)).has_value();
      },
      limit_s);
  return final;
}

// The first tick at or after `time_s`.
const Tick& at(const std::vector<Tick>& ticks, double time_s) {
  for (const Tick& tick : ticks) {
    if (tick.time_s >= time_s - 0.5 * kTick) return tick;
  }
  return ticks.back();
}

// The plan the skill must fly: the same problem, solved here.
ApproachPlan expectedPlan(const SkillRig& rig, const Vector3& target) {
  ApproachProblem problem;
  problem.vehicle = rig.setup.vehicle;
  problem.kinematics = std::make_shared<const ArmKinematics>(*rig.setup.vehicle.arm);
  problem.controller = rig.setup.controller;
  problem.parameters = rig.skills;
  problem.target = target;
  problem.normal = kNormal;
  problem.start_pose = hoveringAt(kStart, kStartYaw).pose;
  problem.start_joints = homePose();
  return planApproach(problem);
}

TEST(ApproachSkill, GivenAnInlinePlannerWithLatencyThenTheVehicleHoldsItsStartPoseUntilThePlanMayBeUsed) {
  InlineComputeWorker planner(kLatency);
  SkillRig rig(withPlanner(planner));
  rig.step();  // the first odometry: the approach starts where the vehicle is
  const double t0 = rig.time();
  const std::uint64_t id = rig.submit(approachGoal());
  std::vector<Tick> ticks;
  record(rig, id, 2.0, ticks);
  int held = 0;
  for (const Tick& tick : ticks) {
    if (tick.time_s >= t0 + kLatency - 0.5 * kTick) break;
    EXPECT_TRUE(tick.setpoint.translation.position.isApprox(kStart, 1e-12)) << "at " << tick.time_s;
    EXPECT_EQ(tick.setpoint.translation.velocity, Vector3::Zero());
    EXPECT_NEAR(tick.setpoint.yaw, kStartYaw, 1e-12);
    EXPECT_TRUE(tick.joints.isApprox(homePose(), 1e-12));
    ++held;
  }
  EXPECT_EQ(held, static_cast<int>(std::lround(kLatency / kTick)));
  // From then on the plan: moving, and not from anywhere but the start.
  const Tick& first = ticks[held];
  EXPECT_TRUE(first.setpoint.translation.position.isApprox(kStart, 1e-9));
  EXPECT_GT((ticks[held + 200].setpoint.translation.position - kStart).norm(), 0.01);
}

TEST(ApproachSkill, GivenThePlanThenTheVehicleFliesItToTheStandoffWithTheArmAtTheOptimalPoseAndSucceedsAfterSettling) {
  InlineComputeWorker planner(kLatency);
  SkillRig rig(withPlanner(planner));
  rig.step();
  const double t0 = rig.time();
  const std::uint64_t id = rig.submit(approachGoal());
  std::vector<Tick> ticks;
  const auto final = record(rig, id, 30.0, ticks);
  ASSERT_TRUE(final);
  ASSERT_EQ(final->state, SkillState::succeeded) << final->reason;
  const ApproachPlan plan = expectedPlan(rig, kTarget);
  ASSERT_TRUE(plan.trajectory) << plan.failure;
  EXPECT_FALSE(plan.report.corrected) << "no copies: flown as TOPP-RA made it";
  // The setpoints are the plan's samples, 10 ms each, from the tick the plan may be used.
  const planning::SampledTrajectory& trajectory = *plan.trajectory;
  const double plan_start = at(ticks, t0 + kLatency).time_s;
  int compared = 0;
  for (const Tick& tick : ticks) {
    const double elapsed = tick.time_s - plan_start;
    if (elapsed < 0.0 || elapsed >= trajectory.duration) continue;
    const int row = static_cast<int>(std::floor(elapsed / 0.01 + 1e-9));
    const Vector3 planned(trajectory.position(row, 0), trajectory.position(row, 1), trajectory.position(row, 2));
    const Vector3 planned_joints(trajectory.position(row, 6), trajectory.position(row, 7), trajectory.position(row, 8));
    ASSERT_TRUE(tick.setpoint.translation.position.isApprox(planned, 1e-12)) << "at " << tick.time_s;
    ASSERT_NEAR(tick.setpoint.yaw, trajectory.position(row, 5), 1e-12);
    ASSERT_TRUE(tick.joints.isApprox(planned_joints, 1e-12));
    ++compared;
  }
  EXPECT_EQ(compared, static_cast<int>(std::ceil(trajectory.duration / kTick - 1e-9)));
  // Latency, the trajectory, then settle_s (1 s) holding its end.
  EXPECT_NEAR(final->agent_time_s - t0, kLatency + plan.trajectory->duration + rig.skills.approach.settle_s, 2.5 * kTick);
  // The end: the contact face on the normal through the target, standoff_m (0.5 m) off,
  // the arm at q*(0) = (-0.151, 0.953, -0.803), facing the wall.
  const ArmKinematics kinematics(*rig.setup.vehicle.arm);
  const Vector3 q_star = kinematics.optimalPose(0.0).joints;
  EXPECT_TRUE(q_star.isApprox(Vector3(-0.151, 0.953, -0.803), 1e-3)) << q_star.transpose();
  const testing::KinematicState& end = rig.hardware.state();
  EXPECT_TRUE(end.joint_positions.isApprox(q_star, 1e-9)) << end.joint_positions.transpose();
  EXPECT_NEAR(testing::yawOf(end.pose.orientation), 0.0, 1e-9);
  const Vector3 face = kinematics.endEffectorInWorld(end.pose, end.joint_positions).position;
  EXPECT_LT((face - (kTarget + rig.skills.contact.standoff_m * kNormal)).norm(), 1e-6) << face.transpose();
  // Flown within the planner's limits, without a jump anywhere (the hold, the
  // switch to the plan, the sample steps, the end).
  double largest_step = 0.0;
  for (std::size_t i = 1; i < ticks.size(); ++i) {
    largest_step = std::max(largest_step,
                            (ticks[i].setpoint.translation.position - ticks[i - 1].setpoint.translation.position).norm());
    const Vector3& velocity = ticks[i].setpoint.translation.velocity;
    EXPECT_LE(std::abs(velocity.x()), rig.skills.approach.linear_speed + 1e-6);
    EXPECT_LE(std::abs(velocity.y()), rig.skills.approach.linear_speed + 1e-6);
    EXPECT_LE(std::abs(velocity.z()), rig.skills.approach.vertical_speed + 1e-6);
    EXPECT_LE(ticks[i].joint_rates.cwiseAbs().maxCoeff(), rig.skills.approach.joint_rate + 1e-6);
  }
  // The setpoint moves one 10 ms sample of the plan at a time: 5.2 mm at most
  // (about 0.5 m/s, the linear speed limit).
  EXPECT_LT(largest_step, 0.006);
  EXPECT_GT(largest_step, 0.004);
}

TEST(ApproachSkill, GivenAnUnreachableTargetThenThePlanningFailsTheSkillAndTheVehicleHoversWhereItIs) {
  InlineComputeWorker planner(kLatency);
  SkillRig rig(withPlanner(planner));
  rig.step();
  const double t0 = rig.time();
  // A billion metres away: the trajectory would need more samples than the sampler allows.
  const std::uint64_t id = rig.submit(approachGoal(Vector3(1e9, 0.0, 3.0)));
  std::vector<Tick> ticks;
  const auto final = record(rig, id, 2.0, ticks);
  ASSERT_TRUE(final);
  EXPECT_EQ(final->state, SkillState::failed);
  EXPECT_EQ(final->failure, SkillFailure::planning);
  EXPECT_NE(final->reason.find("approach sampling"), std::string::npos) << final->reason;
  // Known only once the worker lets the skill look.
  EXPECT_NEAR(final->agent_time_s - t0, kLatency, 1.5 * kTick);
  rig.run(1.0);
  for (const Tick& tick : ticks) EXPECT_TRUE(tick.setpoint.translation.position.isApprox(kStart, 1e-12));
  EXPECT_TRUE(rig.agent.controlStack().flightSetpoint().translation.position.isApprox(kStart, 1e-12));
  EXPECT_TRUE(rig.hardware.lastCommand().armed);
}

TEST(ApproachSkill, GivenANonFiniteTargetPassedToTheSkillThenItFailsPlanningAndKeepsHolding) {
  // The executor rejects such a goal before a skill exists (skill_executor_test);
  // the skill itself must still fail cleanly.
  const VehicleSetup& setup = testing::referenceSetup(VehicleType::manipulator);
  const SkillParameters parameters;
  InlineComputeWorker planner(kLatency);
  ApproachSkill skill(setup.vehicle, std::make_shared<const ArmKinematics>(*setup.vehicle.arm), setup.controller, 9.81,
                      nullptr, Vector3(std::numeric_limits<double>::quiet_NaN(), 0.0, 3.0), kNormal, parameters,
                      planner);
  control::VehicleEstimate estimate;
  estimate.pose = hoveringAt(kStart, kStartYaw).pose;
  estimate.joint_positions = homePose();
  estimate.valid = true;
  double t = 10.0;
  SkillTick tick;
  for (; t < 10.0 + kLatency - 0.5 * kTick; t += kTick) {
    tick = skill.update(SkillInputs{t, estimate});
    ASSERT_EQ(skill.phase(), SkillPhase::running) << "at " << t;
  }
  tick = skill.update(SkillInputs{10.0 + kLatency, estimate});
  EXPECT_EQ(skill.phase(), SkillPhase::failed);
  EXPECT_EQ(skill.failure(), SkillFailure::planning);
  EXPECT_NE(skill.reason().find("not finite"), std::string::npos) << skill.reason();
  EXPECT_TRUE(skill.planned());
  EXPECT_TRUE(tick.command.setpoint.translation.position.isApprox(kStart, 1e-12));
  EXPECT_TRUE(tick.command.armed);
  EXPECT_TRUE(tick.command.joints.value_or(Vector3::Zero()).isApprox(homePose(), 1e-12));
}

TEST(ApproachSkill, GivenAWorkerThatNeverGetsReadyThenTheVehicleKeepsHoldingItsStartPose) {
  NeverReadyWorker planner;
  SkillRig rig(withPlanner(planner));
  rig.step();
  const std::uint64_t id = rig.submit(approachGoal());
  std::vector<Tick> ticks;
  EXPECT_FALSE(record(rig, id, 10.0, ticks));
  EXPECT_EQ(planner.started, 1) << "planned once, not at every tick";
  for (const Tick& tick : ticks) {
    EXPECT_TRUE(tick.setpoint.translation.position.isApprox(kStart, 1e-12));
    EXPECT_EQ(tick.setpoint.translation.velocity, Vector3::Zero());
    EXPECT_NEAR(tick.setpoint.yaw, kStartYaw, 1e-12);
    EXPECT_TRUE(tick.joints.isApprox(homePose(), 1e-12));
  }
  EXPECT_EQ(rig.agent.executor().activeKind(), SkillKind::approach);
  const std::vector<SkillStatus> statuses = rig.statusesOf(id);
  ASSERT_FALSE(statuses.empty());
  EXPECT_EQ(statuses.back().state, SkillState::running);
  EXPECT_EQ(statuses.back().progress, 0.0);
}

TEST(ApproachSkill, GivenAVehicleWithoutAnArmThenTheSkillFailsRejectedAtOnce) {
  const VehicleSetup& setup = testing::referenceSetup(VehicleType::sprayer);
  const SkillParameters parameters;
  InlineComputeWorker planner(kLatency);
  ApproachSkill skill(setup.vehicle, nullptr, setup.controller, 9.81, nullptr, kTarget, kNormal, parameters, planner);
  control::VehicleEstimate estimate;
  estimate.pose = hoveringAt(kStart, kStartYaw).pose;
  estimate.valid = true;
  const SkillTick tick = skill.update(SkillInputs{0.0, estimate});
  EXPECT_EQ(skill.phase(), SkillPhase::failed);
  EXPECT_EQ(skill.failure(), SkillFailure::rejected);
  EXPECT_TRUE(tick.command.setpoint.translation.position.isApprox(kStart, 1e-12));
  EXPECT_FALSE(tick.command.joints);
}

}  // namespace
}  // namespace bondline::skills
