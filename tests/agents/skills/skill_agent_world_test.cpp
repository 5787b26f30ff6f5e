// The agents' skills in the shared ODE world: goals in, statuses out, the
// manipulator taking off, approaching on a corrected plan, pressing, holding,
// detaching and landing; pre-emption and bad goals.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>

#include "bondline/agents/skills/skill_agent.hpp"
#include "bondline/scenario/scenario_parameters.hpp"
#include "bondline/sim/vehicle_copy.hpp"
#include "bondline/sim/world.hpp"

namespace bondline::skills {
namespace {

struct Rig {
  explicit Rig(VehicleType type = VehicleType::manipulator) : type_(type) {}
  VehicleType type_;
  ScenarioParameters scenario = loadScenarioFile(std::string(BONDLINE_SOURCE_DIR) + "/configs/scenarios/fly.yaml");
  const VehicleSetup& setup = setupOf(type_);
  sim::World world{scenario.world, scenario.seed};
  sim::SimulatedVehicle& vehicle = world.addVehicle(setup.vehicle, setup.start_position, setup.start_yaw);
  sim::SimulatedVehicleCopyFactory copies{scenario.world.step_s, scenario.world.gravity, scenario.seed};
  SkillParameters parameters;
  const SensorCatalog sensors;
  SkillAgent agent{vehicle, setup.controller, scenario.world.gravity, parameters, setup.perceptionParameters(),
                   AgentServices{&copies, nullptr, nullptr, &sensors}};
  std::uint64_t next_goal = 1;
  std::vector<SkillStatus> statuses;

  const VehicleSetup& setupOf(VehicleType type) {
    for (const VehicleSetup& candidate : scenario.vehicles) {
      if (candidate.vehicle.type == type) return candidate;
    }
    throw std::runtime_error("fly.yaml lacks a vehicle of the type asked for");
  }

  void step() {
    agent.update(world.timeSeconds());
    const int before = vehicle.truth().collisions;
    world.step();
    if (std::getenv("SKILL_DEBUG") && vehicle.truth().collisions != before) {
      std::printf("collision at %.3f s, skill %s, position %.3f %.3f %.3f\n", world.timeSeconds(),
                  skillKindName(agent.executor().activeKind()), vehicle.truth().pose.position.x(),
                  vehicle.truth().pose.position.y(), vehicle.truth().pose.position.z());
    }
    for (SkillStatus& status : agent.takeStatusUpdates()) statuses.push_back(std::move(status));
  }

  std::uint64_t submit(SkillGoal goal) {
    goal.vehicle_id = setup.vehicle.id;
    goal.goal_id = next_goal++;
    agent.submit(goal, world.timeSeconds());
    return goal.goal_id;
  }

  std::optional<SkillStatus> finalStatus(std::uint64_t goal_id) const {
    for (const SkillStatus& status : statuses) {
      if (status.goal_id == goal_id && status.state != SkillState::accepted && status.state != SkillState::running) {
        return status;
      }
    }
    return std::nullopt;
  }

  // Steps until the goal ends or `limit_s` passes; returns its final state.
  SkillStatus runGoal(SkillGoal goal, double limit_s, const std::function<void()>& each_step = {}) {
    const std::uint64_t id = submit(goal);
    const double end = world.timeSeconds() + limit_s;
    while (world.timeSeconds() < end) {
      step();
      if (each_step) each_step();
      if (auto status = finalStatus(id)) return *status;
    }
    SkillStatus timeout;
    timeout.state = SkillState::failed;
    timeout.reason = "test timeout";
    return timeout;
  }
};

SkillGoal goalOf(SkillKind kind) {
  SkillGoal goal;
  goal.kind = kind;
  return goal;
}

TEST(SkillAgent, GivenTheManipulatorWhenTheMountingSkillsRunInOrderThenEachSucceedsAndTheForceIsHeld) {
  Rig rig;
  const Vector3 target(6.0, 0.0, 3.0);
  const Vector3 normal(-1.0, 0.0, 0.0);
  SkillGoal takeoff = goalOf(SkillKind::take_off);
  takeoff.target = Vector3(0.0, 0.0, 2.5);
  ASSERT_EQ(rig.runGoal(takeoff, 20.0).state, SkillState::succeeded);

  SkillGoal approach = goalOf(SkillKind::approach);
  approach.target = target;
  approach.normal = normal;
  const SkillStatus approached = rig.runGoal(approach, 60.0);
  ASSERT_EQ(approached.state, SkillState::succeeded) << approached.reason;

  SkillGoal contact = goalOf(SkillKind::contact);
  contact.target = target;
  contact.normal = normal;
  contact.force_n = 5.0;
  const SkillStatus contacted = rig.runGoal(contact, 30.0);
  ASSERT_EQ(contacted.state, SkillState::succeeded) << contacted.reason;
  EXPECT_TRUE(rig.vehicle.truth().tool_in_contact);

  SkillGoal hold = goalOf(SkillKind::hold);
  hold.force_n = 5.0;
  hold.duration_s = 20.0;
  double force_sum = 0.0;
  double force_min = 1e9;
  int samples = 0;
  const double hold_start = rig.world.timeSeconds();
  const SkillStatus held = rig.runGoal(hold, 40.0, [&] {
    const double force = rig.vehicle.truth().force_torque.force_tool.x();
    force_sum += force;
    force_min = std::min(force_min, force);
    ++samples;
  });
  ASSERT_EQ(held.state, SkillState::succeeded) << held.reason;
  // The cure runs on the agent's clock: 20 s, not a tick less.
  EXPECT_GE(rig.world.timeSeconds() - hold_start, 20.0);
  EXPECT_LT(rig.world.timeSeconds() - hold_start, 20.1);
  EXPECT_NEAR(force_sum / samples, 5.0, 0.25);
  EXPECT_GT(force_min, 3.0);
  // Running statuses of the hold counted the cure down.
  double last_remaining = 1e9;
  int running = 0;
  for (const SkillStatus& status : rig.statuses) {
    if (status.kind != SkillKind::hold || status.state != SkillState::running) continue;
    EXPECT_LE(status.remaining_s, last_remaining);
    last_remaining = status.remaining_s;
    ++running;
  }
  EXPECT_GE(running, 30);

  EXPECT_FALSE(rig.vehicle.loadSensor()) << "the sensor is still carried";
  const double mass_with_sensor = rig.agent.model().totalMass();
  const SkillStatus detached = rig.runGoal(goalOf(SkillKind::detach), 20.0);
  ASSERT_EQ(detached.state, SkillState::succeeded) << detached.reason;
  // Let go of, the sensor is out of the agent's model: 50 g lighter.
  EXPECT_FALSE(rig.agent.sensorOnRod());
  EXPECT_NEAR(rig.agent.model().totalMass(), mass_with_sensor - 0.05, 1e-12);
  EXPECT_NEAR(rig.agent.controlStack().modelMass(), mass_with_sensor - 0.05, 1e-12);
  EXPECT_FALSE(rig.vehicle.truth().tool_in_contact);
  EXPECT_TRUE(rig.agent.lastTick().release_payload);
  // Nothing was sprayed: the sensor falls, and the bond says why.
  EXPECT_TRUE(rig.vehicle.truth().payload_released);
  EXPECT_EQ(rig.vehicle.truth().bond.state, sim::BondState::failed);
  EXPECT_NE(rig.vehicle.truth().bond.reason.find("over paint"), std::string::npos) << rig.vehicle.truth().bond.reason;
  ASSERT_EQ(rig.world.releasedSensors().size(), 1u);
  EXPECT_FALSE(rig.world.releasedSensors()[0].bonded);

  const SkillStatus landed = rig.runGoal(goalOf(SkillKind::land), 40.0);
  ASSERT_EQ(landed.state, SkillState::succeeded) << landed.reason;
  for (int i = 0; i < 500; ++i) rig.step();
  EXPECT_FALSE(rig.agent.state(rig.world.timeSeconds()).armed);
  EXPECT_LT(rig.world.releasedSensors()[0].pose.position.z(), 0.1);  // it fell to the ground
  EXPECT_EQ(rig.vehicle.truth().collisions, 0);

  // The ground crew loads a new sensor: a fresh bond record on the vehicle,
  // the released one keeps its own.
  ASSERT_TRUE(rig.vehicle.loadSensor());
  EXPECT_FALSE(rig.vehicle.truth().payload_released);
  EXPECT_EQ(rig.vehicle.truth().bond.state, sim::BondState::none);
  EXPECT_FALSE(rig.vehicle.loadSensor()) << "a sensor is carried already";
  EXPECT_EQ(rig.world.releasedSensors()[0].bond.state, sim::BondState::failed);
  for (int i = 0; i < 500; ++i) rig.step();
  EXPECT_EQ(rig.vehicle.truth().collisions, 0);
}

// A take-off that names the tilt meter, on the pad where the ground crew put
// it on the rod: the agent's model carries its 120 g (70 g more than the
// accelerometer the vehicle started with) in the thrust, the joint servos'
// damping, the wrist sensor's load and the planner's copies; in the air a
// goal for another sensor is refused, and an unknown name anywhere.
TEST(SkillAgent, GivenATakeOffNamingTheTiltMeterThenTheAgentsModelAndTheSimulatedBodyCarryItsMass) {
  Rig rig;
  const SensorPayload& tilt_meter = *rig.sensors.find("tilt_meter");
  const double start_mass = rig.agent.model().totalMass();
  const Vector3 home = rig.setup.vehicle.arm->home_pose;
  EXPECT_EQ(rig.agent.controlStack().jointDampingScale(home), Vector3::Ones());
  ASSERT_TRUE(rig.vehicle.mountSensor(tilt_meter));  // the crew
  SkillGoal takeoff = goalOf(SkillKind::take_off);
  takeoff.target = Vector3(0.0, 0.0, 2.0);
  takeoff.payload = "tilt_meter";
  ASSERT_EQ(rig.runGoal(takeoff, 20.0).state, SkillState::succeeded);
  EXPECT_EQ(rig.agent.mountedSensor()->name, "tilt_meter");
  EXPECT_NEAR(rig.agent.model().totalMass() - start_mass, 0.07, 1e-12);
  EXPECT_NEAR(rig.agent.controlStack().modelMass() - start_mass, 0.07, 1e-12);
  EXPECT_NEAR(rig.agent.executor().contactSession()->motion.vehicleMass() - start_mass, 0.07, 1e-12);
  EXPECT_NEAR(rig.agent.executor().contactSession()->motion.toolLoadMass(),
              rig.setup.vehicle.arm->tool_mass + 0.12, 1e-12);
  // Each joint carries 1.8 to 2 times the reference's inertia at the home pose; the damping follows.
  const Vector3 scale = rig.agent.controlStack().jointDampingScale(home);
  for (int joint = 0; joint < 3; ++joint) {
    EXPECT_GT(scale[joint], 1.7) << "joint " << joint + 1;
    EXPECT_LT(scale[joint], 2.1) << "joint " << joint + 1;
  }
  // Hovering, the wrist sensor holds up the rod and the tilt meter (the
  // simulated body is the one the crew mounted), within its noise.
  for (int i = 0; i < 2000; ++i) rig.step();
  const double held = rig.vehicle.truth().force_torque.force_world.z();
  EXPECT_NEAR(held, (rig.setup.vehicle.arm->tool_mass + 0.12) * rig.scenario.world.gravity, 0.05);

  SkillGoal other = goalOf(SkillKind::go_to);
  other.target = Vector3(0.0, 0.0, 2.0);
  other.payload = "accelerometer";
  const SkillStatus refused = rig.runGoal(other, 1.0);
  EXPECT_EQ(refused.state, SkillState::failed);
  EXPECT_EQ(refused.failure, SkillFailure::rejected);
  EXPECT_THAT(refused.reason, ::testing::HasSubstr("payload: the vehicle is flying with 'tilt_meter', not 'accelerometer'"));
  other.payload = "thermometer";
  EXPECT_THAT(rig.runGoal(other, 1.0).reason,
              ::testing::HasSubstr("payload: unknown sensor 'thermometer' (known: accelerometer, strain_gauge, tilt_meter)"));
  other.payload = "tilt_meter";
  EXPECT_EQ(rig.runGoal(other, 20.0).state, SkillState::succeeded);
  EXPECT_NEAR(rig.agent.model().totalMass() - start_mass, 0.07, 1e-12) << "refused goals changed nothing";
}

TEST(SkillAgent, GivenARunningGoToWhenANewGoalArrivesThenTheOldIsCancelledAndTheVehicleHoldsTheNewSetpoint) {
  Rig rig;
  SkillGoal takeoff = goalOf(SkillKind::take_off);
  takeoff.target = Vector3(0.0, 0.0, 2.0);
  ASSERT_EQ(rig.runGoal(takeoff, 20.0).state, SkillState::succeeded);
  SkillGoal far = goalOf(SkillKind::go_to);
  far.target = Vector3(-5.0, 0.0, 2.0);
  const std::uint64_t far_id = rig.submit(far);
  for (int i = 0; i < 1500; ++i) rig.step();
  SkillGoal cancel;
  cancel.cancel = true;
  rig.submit(cancel);
  const Vector3 where = rig.agent.estimate().pose.position;
  for (int i = 0; i < 5000; ++i) rig.step();
  const auto status = rig.finalStatus(far_id);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->state, SkillState::cancelled);
  // Stopped near where the cancel found it, not at the go-to's target.
  EXPECT_LT((rig.vehicle.truth().pose.position - where).norm(), 1.0);
  EXPECT_GT((rig.vehicle.truth().pose.position - far.target).norm(), 2.0);
}

TEST(SkillAgent, GivenBadGoalsThenEachIsRejectedByNameAndTheRunningGoalContinues) {
  Rig rig;
  SkillGoal takeoff = goalOf(SkillKind::take_off);
  takeoff.target = Vector3(0.0, 0.0, 2.0);
  const std::uint64_t takeoff_id = rig.submit(takeoff);
  for (int i = 0; i < 200; ++i) rig.step();

  SkillGoal no_force = goalOf(SkillKind::contact);
  no_force.force_n = 0.0;
  SkillGoal hold_without_contact = goalOf(SkillKind::hold);
  hold_without_contact.force_n = 5.0;
  SkillGoal nan_target = goalOf(SkillKind::go_to);
  nan_target.target.x() = std::nan("");
  SkillGoal negative = goalOf(SkillKind::hover);
  negative.duration_s = -1.0;
  const std::pair<SkillGoal, std::string> cases[] = {{no_force, "force_n"},
                                                     {hold_without_contact, "not in contact"},
                                                     {nan_target, "target"},
                                                     {negative, "duration_s"}};
  for (const auto& [goal, expected] : cases) {
    const std::uint64_t id = rig.submit(goal);
    rig.step();
    const auto status = rig.finalStatus(id);
    ASSERT_TRUE(status) << expected;
    EXPECT_EQ(status->state, SkillState::failed);
    EXPECT_NE(status->reason.find(expected), std::string::npos) << status->reason;
  }
  EXPECT_EQ(rig.agent.executor().activeGoalId(), takeoff_id);
  // A short hover pre-empts the take-off cleanly, and itself runs to the end.
  SkillGoal hover = goalOf(SkillKind::hover);
  hover.duration_s = 0.2;
  const SkillStatus done = rig.runGoal(hover, 1.0);
  EXPECT_EQ(done.state, SkillState::succeeded) << done.reason;
  const auto takeoff_status = rig.finalStatus(takeoff_id);
  ASSERT_TRUE(takeoff_status);
  EXPECT_EQ(takeoff_status->state, SkillState::cancelled);
}

}  // namespace
}  // namespace bondline::skills

namespace bondline::skills {
namespace {

// Up to a settled 5 N contact on the pier wall.
void pressOnTheWall(Rig& rig) {
  SkillGoal takeoff = goalOf(SkillKind::take_off);
  takeoff.target = Vector3(0.0, 0.0, 2.5);
  ASSERT_EQ(rig.runGoal(takeoff, 20.0).state, SkillState::succeeded);
  SkillGoal approach = goalOf(SkillKind::approach);
  approach.target = Vector3(6.0, 0.0, 3.0);
  approach.normal = Vector3(-1.0, 0.0, 0.0);
  ASSERT_EQ(rig.runGoal(approach, 60.0).state, SkillState::succeeded);
  SkillGoal contact = approach;
  contact.kind = SkillKind::contact;
  contact.force_n = 5.0;
  ASSERT_EQ(rig.runGoal(contact, 30.0).state, SkillState::succeeded);
}

TEST(SkillAgent, GivenAHoldWhenCancelledThenTheToolBacksOffWithoutReleasingTheSensor) {
  Rig rig;
  pressOnTheWall(rig);
  SkillGoal hold = goalOf(SkillKind::hold);
  hold.force_n = 5.0;
  hold.duration_s = 60.0;
  const std::uint64_t hold_id = rig.submit(hold);
  for (int i = 0; i < 3000; ++i) rig.step();
  ASSERT_TRUE(rig.vehicle.truth().tool_in_contact);
  SkillGoal cancel;
  cancel.cancel = true;
  rig.submit(cancel);
  bool released = false;
  for (int i = 0; i < 8000; ++i) {
    rig.step();
    released = released || rig.agent.lastTick().release_payload;
  }
  const auto status = rig.finalStatus(hold_id);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->state, SkillState::cancelled);
  EXPECT_FALSE(rig.vehicle.truth().tool_in_contact);
  EXPECT_FALSE(released);
  EXPECT_FALSE(rig.agent.executor().inContact());
  EXPECT_EQ(rig.vehicle.truth().collisions, 0);
}

// The hold on its own, fed force samples by hand: the surface goes away.
TEST(HoldSkill, GivenAnEstablishedContactWhenTheForceVanishesThenTheHoldFailsWithContactLost) {
  ArmParameters arm;
  ContactParameters contact;
  ContactSession session(std::make_shared<const ArmKinematics>(arm), contact, 2.5);
  session.motion.setGeometry(contact::approachGeometry(session.motion.kinematics(), Vector3(-1.0, 0.0, 0.0), 0.0));
  session.established = true;
  session.contact_point = Vector3(6.0, 0.0, 3.0);
  session.force_n = 5.0;
  ContactSkillParameters parameters;
  HoldSkill hold(session, 5.0, 100.0, parameters);
  control::VehicleEstimate estimate;
  estimate.valid = true;
  estimate.joint_positions = session.motion.geometry().joints;
  double failed_at = -1.0;
  for (int k = 0; k < 2000 && failed_at < 0.0; ++k) {
    const double time = 0.001 * k;
    ForceTorqueSample sample;
    sample.time_s = time;
    sample.force_tool = Vector3(time < 0.5 ? 5.0 : 0.0, 0.0, 0.0);  // pressing, then nothing
    session.motion.absorbForce(sample, estimate);
    hold.update(SkillInputs{time, estimate, nullptr});
    if (hold.phase() == SkillPhase::failed) failed_at = time;
  }
  ASSERT_GT(failed_at, 0.0);
  EXPECT_EQ(hold.failure(), SkillFailure::contact_lost) << hold.reason();
  // The filtered force falls below the threshold shortly after 0.5 s, then the
  // debounce of contact_lost_s runs.
  EXPECT_GT(failed_at, 0.5 + parameters.contact_lost_s);
  EXPECT_LT(failed_at, 0.5 + parameters.contact_lost_s + 0.3);
  EXPECT_FALSE(session.established);
  EXPECT_GT(hold.remainingSeconds(), 98.0);
}

}  // namespace
}  // namespace bondline::skills

namespace bondline::skills {
namespace {

TEST(SkillAgent, GivenTheSprayerWhenItSpraysFromTheStandoffThenTheBlobLandsOnTheTarget) {
  Rig rig(VehicleType::sprayer);
  const Vector3 target(6.0, 1.0, 3.0);
  const Vector3 normal(-1.0, 0.0, 0.0);
  SkillGoal takeoff = goalOf(SkillKind::take_off);
  takeoff.target = Vector3(0.0, 0.0, 3.0);
  ASSERT_EQ(rig.runGoal(takeoff, 20.0).state, SkillState::succeeded);
  SkillGoal transit = goalOf(SkillKind::go_to);
  transit.target = target + 1.5 * normal;
  ASSERT_EQ(rig.runGoal(transit, 40.0).state, SkillState::succeeded);
  SkillGoal spray = goalOf(SkillKind::spray);
  spray.target = target;
  spray.normal = normal;
  spray.duration_s = 3.0;
  bool sprayed = false;
  const SkillStatus done = rig.runGoal(spray, 30.0, [&] { sprayed = sprayed || rig.vehicle.truth().spraying; });
  ASSERT_EQ(done.state, SkillState::succeeded) << done.reason;
  EXPECT_TRUE(sprayed);
  const auto centroid = rig.world.paint().centroid();
  ASSERT_TRUE(centroid);
  // Aimed with the droplets' fall and the hover attitude corrected: the blob
  // is centred on the target (uncorrected, the 0.03 rad hover pitch put it 3.7 cm high).
  EXPECT_LT((*centroid - target).norm(), 0.015) << centroid->transpose();
  EXPECT_FALSE(rig.vehicle.truth().spraying);
  EXPECT_EQ(rig.vehicle.truth().collisions, 0);
}

}  // namespace
}  // namespace bondline::skills
