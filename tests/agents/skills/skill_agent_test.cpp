// The skill agent on the mock hardware: what it reads and writes. Arming and
// disarming the stack as its skills command, the skills' spray, camera and
// release flags on the hardware (the release latched until the next arming),
// the state it reports, when it is ready, the camera frames it hands to its
// perception, and garbage sensor data.
#include "bondline/agents/skills/skill_agent.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "skill_test_rig.hpp"
#include "support/synthetic_rgbd_frame.hpp"

namespace bondline::skills {
namespace {

using testing::goalOf;
using testing::hoveringAt;
using testing::RigOptions;
using testing::SkillRig;

constexpr double kTick = SkillRig::kDt;

RigOptions onThePad(VehicleType type = VehicleType::manipulator) {
  RigOptions options;
  options.type = type;
  const VehicleSetup& setup = testing::referenceSetup(type);
  options.start = hoveringAt(Vector3(0.0, 0.0, 0.16), 0.0, setup.vehicle.arm ? setup.vehicle.arm->home_pose : Vector3::Zero());
  return options;
}

bool finite(const ActuatorCommand& command) {
  for (const double speed : command.rotor_speeds) {
    if (!std::isfinite(speed)) return false;
  }
  return command.joint_torques.allFinite();
}

TEST(SkillAgent, GivenNoGoalThenTheAgentWritesEveryTickDisarmedWithTheArmHeldAtHome) {
  SkillRig rig(onThePad());
  rig.run(0.5);
  ASSERT_EQ(rig.hardware.writes().size(), 500u);
  EXPECT_EQ(rig.hardware.readCount(), 500u);
  for (const testing::RecordedWrite& write : rig.hardware.writes()) {
    EXPECT_FALSE(write.command.armed);
    ASSERT_EQ(write.command.rotor_speeds.size(), rig.setup.vehicle.airframe.rotors.size());
    for (const double speed : write.command.rotor_speeds) EXPECT_EQ(speed, 0.0);
    EXPECT_FALSE(write.command.spray_on || write.command.camera_enabled || write.command.release_payload);
  }
  // The idle skill holds the arm at its home pose: standing there, no torque.
  EXPECT_TRUE(rig.hardware.lastCommand().joint_torques.isZero(1e-9)) << rig.hardware.lastCommand().joint_torques.transpose();
  EXPECT_FALSE(rig.agent.controlStack().armed());
}

TEST(SkillAgent, GivenATakeOffThenItArmsAtOnceAndHoveringEveryRotorCarriesAQuarterOfTheWeight) {
  SkillRig rig(onThePad());
  SkillGoal take_off = goalOf(SkillKind::take_off);
  take_off.target = Vector3(0.0, 0.0, 2.0);
  rig.submit(take_off);
  rig.step();
  EXPECT_TRUE(rig.agent.controlStack().armed());
  EXPECT_TRUE(rig.hardware.lastCommand().armed);
  ASSERT_EQ(rig.runGoal(goalOf(SkillKind::hover), 6.0), std::nullopt);  // hovering, no duration
  // On the setpoint and at rest, the thrust is the model's weight, shared evenly.
  const AirframeParameters& airframe = rig.setup.vehicle.airframe;
  const double hover_speed = std::sqrt(rig.setup.vehicle.totalMass() * 9.81 /
                                       (static_cast<double>(airframe.rotors.size()) * airframe.thrust_constant));
  for (const double speed : rig.hardware.lastCommand().rotor_speeds) EXPECT_NEAR(speed, hover_speed, 1e-6 * hover_speed);
}

TEST(SkillAgent, GivenALandingThenTheAgentDisarmsTheStackOnceLandedAndTheRotorsStop) {
  SkillRig rig;
  rig.ground_z = 0.16;
  rig.submit(goalOf(SkillKind::hover));
  rig.run(0.5);
  ASSERT_TRUE(rig.agent.controlStack().armed());
  ASSERT_EQ(rig.runGoal(goalOf(SkillKind::land), 10.0)->state, SkillState::succeeded);
  EXPECT_FALSE(rig.agent.controlStack().armed());
  EXPECT_FALSE(rig.hardware.lastCommand().armed);
  for (const double speed : rig.hardware.lastCommand().rotor_speeds) EXPECT_EQ(speed, 0.0);
  EXPECT_FALSE(rig.agent.state(rig.time()).armed);
}

TEST(SkillAgent, GivenTheSkillsFlagsThenTheAgentWritesThemToTheHardware) {
  SkillRig manipulator;
  SkillGoal survey = goalOf(SkillKind::survey);
  survey.target = Vector3(6.0, 0.0, 3.0);
  survey.normal = Vector3(-1.0, 0.0, 0.0);
  manipulator.submit(survey);
  manipulator.step();
  EXPECT_TRUE(manipulator.agent.lastTick().camera_enabled);
  EXPECT_TRUE(manipulator.hardware.lastCommand().camera_enabled);
  EXPECT_FALSE(manipulator.hardware.lastCommand().spray_on);

  RigOptions options;
  options.type = VehicleType::sprayer;
  SkillRig sprayer(options);
  SkillGoal spray = goalOf(SkillKind::spray);
  spray.target = Vector3(3.0, 0.0, 3.2);  // 2.75 m ahead of the nozzle, at its height once aimed
  spray.normal = Vector3(-1.0, 0.0, 0.0);
  spray.duration_s = 1.0;
  const std::uint64_t id = sprayer.submit(spray);
  sprayer.runUntil([&] { return sprayer.agent.lastTick().spray_on; }, 10.0);
  EXPECT_TRUE(sprayer.hardware.lastCommand().spray_on);
  EXPECT_FALSE(sprayer.hardware.lastCommand().camera_enabled);
  sprayer.runUntil([&] { return sprayer.finalStatus(id).has_value(); }, 5.0);
  EXPECT_FALSE(sprayer.hardware.lastCommand().spray_on);
}

TEST(SkillAgent, GivenADetachThenTheReleaseLatchesThroughTheFlightAndOpensOnlyUntilTheNextArming) {
  SkillRig rig;
  testing::SpringWall wall;
  wall.attach(rig);
  rig.ground_z = 0.16;
  rig.hardware.setState(wall.standoffState(rig.setup, rig.skills.contact.standoff_m));
  ASSERT_EQ(rig.runGoal(wall.contactGoal(5.0), 30.0)->state, SkillState::succeeded);
  for (const testing::RecordedWrite& write : rig.hardware.writes()) ASSERT_FALSE(write.command.release_payload);
  ASSERT_EQ(rig.runGoal(goalOf(SkillKind::detach), 10.0)->state, SkillState::succeeded);
  EXPECT_TRUE(rig.hardware.lastCommand().release_payload);
  // The hover after it does not ask for a release; the gripper stays open anyway.
  ASSERT_EQ(rig.runGoal(goalOf(SkillKind::hover), 1.0), std::nullopt);
  EXPECT_FALSE(rig.agent.lastTick().release_payload);
  EXPECT_TRUE(rig.hardware.lastCommand().release_payload);
  ASSERT_EQ(rig.runGoal(goalOf(SkillKind::land), 20.0)->state, SkillState::succeeded);
  rig.run(1.0);
  EXPECT_TRUE(rig.hardware.lastCommand().release_payload) << "landed and disarmed: still open";
  // The next flight: the gripper closes with the arming (a new sensor may be on the rod).
  SkillGoal take_off = goalOf(SkillKind::take_off);
  take_off.target = Vector3(0.0, 0.0, 2.0);
  rig.submit(take_off);
  rig.step();
  EXPECT_TRUE(rig.hardware.lastCommand().armed);
  EXPECT_FALSE(rig.hardware.lastCommand().release_payload);
}

TEST(SkillAgent, GivenOdometryAndBatteryThenTheStateReflectsTheEstimateTheBatteryAndTheActiveGoal) {
  SkillRig rig;
  testing::KinematicState state = hoveringAt(Vector3(1.0, 2.0, 3.0), 0.7, Vector3(0.1, 0.8, -0.5));
  state.linear_velocity = Vector3(0.2, -0.1, 0.05);
  state.angular_velocity = Vector3(0.01, 0.02, 0.03);
  rig.hardware.setState(state);
  rig.follow = false;
  const std::uint64_t id = rig.submit(goalOf(SkillKind::hover));
  rig.step();
  const VehicleStateMessage message = rig.agent.state(12.5);
  EXPECT_EQ(message.vehicle_id, rig.setup.vehicle.id);
  EXPECT_EQ(message.time_s, 12.5);
  EXPECT_TRUE(message.pose.position.isApprox(state.pose.position, 1e-12));
  EXPECT_NEAR(testing::yawOf(message.pose.orientation), 0.7, 1e-12);
  EXPECT_TRUE(message.twist.linear.isApprox(state.linear_velocity, 1e-12));
  EXPECT_TRUE(message.twist.angular.isApprox(state.angular_velocity, 1e-12));
  EXPECT_TRUE(message.joint_positions.isApprox(state.joint_positions, 1e-12));
  EXPECT_EQ(message.state_of_charge, 0.8);  // the rig's battery sample
  EXPECT_EQ(message.remaining_flight_time_s, 1200.0);
  EXPECT_TRUE(message.armed);
  EXPECT_EQ(message.active_skill, SkillKind::hover);
  EXPECT_EQ(message.active_goal_id, id);
  EXPECT_FALSE(message.in_contact);
  EXPECT_EQ(message.filtered_force_world, Vector3::Zero());
  // A later battery sample replaces it.
  BatterySample battery;
  battery.state_of_charge = 0.42;
  battery.remaining_flight_time_s = 300.0;
  rig.hardware.next().battery = battery;
  rig.step();
  EXPECT_EQ(rig.agent.state(rig.time()).state_of_charge, 0.42);
  EXPECT_EQ(rig.agent.state(rig.time()).remaining_flight_time_s, 300.0);
}

TEST(SkillAgent, GivenOnlyOdometryOrOnlyTheBatteryThenItIsNotReady) {
  RigOptions no_battery;
  no_battery.battery = false;
  SkillRig odometry_only(no_battery);
  odometry_only.run(0.1);
  EXPECT_TRUE(odometry_only.agent.estimate().valid);
  EXPECT_FALSE(odometry_only.agent.ready());
  BatterySample battery;
  battery.state_of_charge = 0.9;
  odometry_only.hardware.next().battery = battery;
  odometry_only.step();
  EXPECT_TRUE(odometry_only.agent.ready());

  SkillRig battery_only;
  battery_only.hardware.stopMirror();
  battery_only.follow = false;
  battery_only.run(0.1);
  EXPECT_FALSE(battery_only.agent.estimate().valid);
  EXPECT_FALSE(battery_only.agent.ready());
}

// Fifteen synthetic colour-depth pairs of a disc on the wall at 30 Hz, the
// depth 3 ms after its colour, handed to the agent as its hardware would.
struct BlobFrames {
  explicit BlobFrames(SkillRig& rig_in) : rig(rig_in) {
    rig.hardware.setState(hoveringAt(Vector3(4.0, 0.0, 3.0), 0.0, rig.setup.vehicle.arm->home_pose));
    step();
    const CameraParameters& camera = *rig.setup.vehicle.camera;
    const Pose optical = hoveringAt(Vector3(4.0, 0.0, 3.0)).pose.compose(camera.opticalInBody());
    scene.intrinsics = camera.intrinsics;
    scene.discs = {testing::SyntheticDisc{optical.inverse().transformPoint(blob), 0.0625, 0.0}};
    scene.plane_normal = optical.orientation.conjugate() * Vector3(-1.0, 0.0, 0.0);
  }
  // One agent update; keeps what the perception delivered and when.
  void step() {
    const double update_s = rig.time();
    rig.step();
    for (const perception::PerceptionFrameReport& report : rig.agent.perceptionReports()) {
      reports.push_back(report);
      delivered_at_s.push_back(update_s);
    }
    for (DetectionMessage& detection : rig.agent.takeDetections()) detections.push_back(std::move(detection));
  }
  void sendFrame(int frame) {
    const CameraParameters& camera = *rig.setup.vehicle.camera;
    while (rig.time() < frame / camera.rate_hz - 0.5 * kTick) step();
    scene.stamp_s = rig.time();
    scene.seed = static_cast<std::uint64_t>(frame + 1);
    const RgbdFrame rendered = testing::renderSyntheticFrame(scene);
    rig.hardware.next().color_image = rendered.color;
    step();
    while (rig.time() < scene.stamp_s + camera.depth_time_offset_s - 0.5 * kTick) step();
    DepthImage depth = rendered.depth;
    depth.stamp_s = rig.time();
    depth_sent_at_s.push_back(depth.stamp_s);
    rig.hardware.next().depth_image = depth;
    step();
  }

  SkillRig& rig;
  const Vector3 blob{6.0, 0.0, 3.0};  // a 12.5 cm disc of resin on the wall at x = 6 m, straight ahead
  testing::SyntheticScene scene;
  std::vector<perception::PerceptionFrameReport> reports;
  std::vector<double> delivered_at_s;
  std::vector<double> depth_sent_at_s;
  std::vector<DetectionMessage> detections;
};

TEST(SkillAgent, GivenCameraFramesOfABlobAheadThenTheAgentsPerceptionLocksOnItInTheWorld) {
  SkillRig rig;  // the manipulator: it has a camera
  BlobFrames frames(rig);
  for (int frame = 0; frame < 15; ++frame) frames.sendFrame(frame);
  for (int i = 0; i < 100; ++i) frames.step();  // the last pair's results come after the perception's latency
  ASSERT_EQ(frames.reports.size(), 15u);
  int detected = 0;
  for (const perception::PerceptionFrameReport& report : frames.reports) {
    EXPECT_TRUE(report.has_pose) << "odometry covers the exposure";
    detected += report.detected;
  }
  EXPECT_EQ(detected, 15);
  ASSERT_EQ(frames.detections.size(), 15u);
  const DetectionMessage& last = frames.detections.back();
  EXPECT_EQ(last.vehicle_id, rig.setup.vehicle.id);
  EXPECT_TRUE(last.locked);
  EXPECT_LT((last.position - frames.blob).norm(), 0.01) << last.position.transpose();
  EXPECT_GT(last.normal.dot(Vector3(-1.0, 0.0, 0.0)), 0.99);
  EXPECT_NEAR(last.radius_m, 0.0625, 0.01);
  EXPECT_FALSE(frames.detections.front().locked) << "ten frames in a row before a lock";
}

TEST(SkillAgent, GivenCameraFramesThenThePerceptionDeliversThemItsLatencyLaterAndNotBefore) {
  // GIVEN a perception that takes 30 ms of agent time per job (the default)
  SkillRig rig;
  const double latency_s = rig.setup.perceptionParameters().processing_latency_s;
  ASSERT_DOUBLE_EQ(latency_s, 0.03);
  BlobFrames frames(rig);
  // WHEN three pairs come in
  for (int frame = 0; frame < 3; ++frame) frames.sendFrame(frame);
  for (int i = 0; i < 100; ++i) frames.step();
  // THEN each pair's report comes on the first tick at or after its depth frame + the latency
  ASSERT_EQ(frames.reports.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_GE(frames.delivered_at_s[i], frames.depth_sent_at_s[i] + latency_s - 1e-9);
    EXPECT_LT(frames.delivered_at_s[i], frames.depth_sent_at_s[i] + latency_s + kTick + 1e-9);
  }
  // AND each pair gave its detection
  EXPECT_EQ(frames.detections.size(), 3u);
}

TEST(SkillAgent, GivenFramesInFlightWhenANewSearchStartsThenTheirDetectionsAreNotDelivered) {
  // GIVEN a pair handed to the perception, its result not due yet
  SkillRig rig;
  BlobFrames frames(rig);
  frames.sendFrame(0);
  ASSERT_TRUE(frames.detections.empty()) << "within the latency: nothing delivered yet";
  // WHEN a survey starts a new search
  SkillGoal survey = goalOf(SkillKind::survey);
  survey.target = frames.blob;
  survey.normal = Vector3(-1.0, 0.0, 0.0);
  rig.submit(survey);
  for (int i = 0; i < 100; ++i) frames.step();
  // THEN the old frames' reports still come (the record of what was seen) but no
  // detection from before the search reaches the orchestrator
  EXPECT_EQ(frames.reports.size(), 1u);
  EXPECT_TRUE(frames.detections.empty());
  // AND the search's own frames are detected again
  for (int frame = 6; frame < 8; ++frame) frames.sendFrame(frame);
  for (int i = 0; i < 100; ++i) frames.step();
  EXPECT_EQ(frames.detections.size(), 2u);
}


// Garbage from the sensors: every kind of non-finite or degenerate sample.
struct Garbage {
  std::string what;
  std::function<void(SensorReadings&, double)> put;
};

std::vector<Garbage> garbage() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const auto odometry = [](double time_s) {
    OdometrySample sample;
    sample.time_s = time_s;
    sample.pose = hoveringAt(Vector3(0.0, 0.0, 3.0)).pose;
    return sample;
  };
  return {
      {"NaN position", [=](SensorReadings& r, double t) { r.odometry = odometry(t); r.odometry->pose.position.x() = nan; }},
      {"infinite velocity", [=](SensorReadings& r, double t) { r.odometry = odometry(t); r.odometry->linear_velocity.z() = -inf; }},
      {"NaN body rate", [=](SensorReadings& r, double t) { r.odometry = odometry(t); r.odometry->angular_velocity.y() = nan; }},
      {"zero quaternion", [=](SensorReadings& r, double t) { r.odometry = odometry(t); r.odometry->pose.orientation = Quaternion(0.0, 0.0, 0.0, 0.0); }},
      {"NaN quaternion", [=](SensorReadings& r, double t) { r.odometry = odometry(t); r.odometry->pose.orientation.w() = nan; }},
      {"NaN odometry stamp", [=](SensorReadings& r, double) { r.odometry = odometry(nan); }},
      {"NaN gyro", [=](SensorReadings& r, double t) { r.imu = ImuSample{t, Vector3(nan, 0.0, 0.0), Vector3(0.0, 0.0, 9.81)}; }},
      {"NaN joints", [=](SensorReadings& r, double t) { r.joints = JointStateSample{t, Vector3(0.0, nan, 0.0), Vector3::Zero()}; }},
      {"infinite joint rate", [=](SensorReadings& r, double t) { r.joints = JointStateSample{t, Vector3::Zero(), Vector3(inf, 0.0, 0.0)}; }},
      {"NaN force", [=](SensorReadings& r, double t) {
         ForceTorqueSample sample;
         sample.time_s = t;
         sample.force_tool = Vector3(nan, 0.0, 0.0);
         r.force_torque = sample;
       }},
      {"NaN battery", [=](SensorReadings& r, double t) {
         BatterySample battery;
         battery.time_s = t;
         battery.state_of_charge = nan;
         battery.remaining_flight_time_s = nan;
         r.battery = battery;
       }},
  };
}

TEST(SkillAgent, GivenGarbageSensorDataWhileHoveringThenNoActuatorCommandIsNonFiniteAndTheHoverHoldsItsSetpoint) {
  for (const Garbage& bad : garbage()) {
    SCOPED_TRACE(bad.what);
    SkillRig rig;
    rig.submit(goalOf(SkillKind::hover));
    rig.run(1.0);
    rig.follow = false;
    const Vector3 held = rig.agent.controlStack().flightSetpoint().translation.position;
    // 50 ms of garbage, every tick, then good data again.
    for (int i = 0; i < 50; ++i) {
      bad.put(rig.hardware.next(), rig.time());
      rig.step();
      ASSERT_TRUE(finite(rig.hardware.lastCommand())) << "tick " << i;
      ASSERT_TRUE(rig.agent.controlStack().flightSetpoint().translation.position.isApprox(held, 1e-12));
    }
    rig.run(1.0);
    EXPECT_TRUE(finite(rig.hardware.lastCommand()));
    EXPECT_TRUE(rig.hardware.lastCommand().armed);
    EXPECT_TRUE(rig.agent.controlStack().flightSetpoint().translation.position.isApprox(held, 1e-12));
  }
}

TEST(SkillAgent, GivenAGarbageOdometryOrEncoderSampleThenTheEstimateKeepsTheLastValidOne) {
  for (const Garbage& bad : garbage()) {
    if (bad.what.find("force") != std::string::npos || bad.what.find("battery") != std::string::npos) continue;
    SCOPED_TRACE(bad.what);
    SkillRig rig;
    rig.follow = false;
    rig.run(0.1);
    const control::VehicleEstimate before = rig.agent.estimate();
    rig.hardware.stopMirror();  // nothing but the garbage
    bad.put(rig.hardware.next(), rig.time());
    rig.step();
    const control::VehicleEstimate& after = rig.agent.estimate();
    EXPECT_TRUE(after.valid);
    EXPECT_EQ(after.pose.position, before.pose.position);
    EXPECT_TRUE(after.pose.orientation.isApprox(before.pose.orientation, 0.0));
    EXPECT_EQ(after.pose_time_s, before.pose_time_s);
    EXPECT_EQ(after.linear_velocity, before.linear_velocity);
    EXPECT_EQ(after.angular_velocity, before.angular_velocity);
    EXPECT_EQ(after.joint_positions, before.joint_positions);
    EXPECT_EQ(after.joint_velocities, before.joint_velocities);
  }
}

TEST(SkillAgent, GivenANonFiniteFirstOdometryWhenATakeOffWaitsThenItStartsFromTheFirstValidSample) {
  // One bad first sample used to start the take-off from NaN: every setpoint
  // was rejected and the stack, armed, flew to its initial setpoint, the origin.
  SkillRig rig(onThePad());
  rig.hardware.setState(hoveringAt(Vector3(2.0, -3.0, 0.16), 0.0, rig.setup.vehicle.arm->home_pose));
  OdometrySample bad;
  bad.pose.position = Vector3(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
  rig.hardware.next().odometry = bad;
  SkillGoal take_off = goalOf(SkillKind::take_off);
  take_off.target = Vector3(0.0, 0.0, 2.5);
  const std::uint64_t id = rig.submit(take_off);
  rig.step();
  EXPECT_FALSE(rig.agent.estimate().valid);
  EXPECT_FALSE(rig.hardware.lastCommand().armed) << "still waiting for a valid estimate";
  const auto final = [&] {
    std::optional<SkillStatus> status;
    rig.runUntil([&] { return (status = rig.finalStatus(id)).has_value(); }, 10.0);
    return status;
  }();
  ASSERT_TRUE(final);
  EXPECT_EQ(final->state, SkillState::succeeded);
  EXPECT_TRUE(rig.hardware.state().pose.position.isApprox(Vector3(2.0, -3.0, 2.5), 1e-9))
      << rig.hardware.state().pose.position.transpose();
}

TEST(SkillAgent, GivenANonFiniteForceSampleDuringTheHoldThenTheStiffnessEstimateStaysFinite) {
  SkillRig rig;
  testing::SpringWall wall;
  wall.attach(rig);
  rig.hardware.setState(wall.standoffState(rig.setup, rig.skills.contact.standoff_m));
  ASSERT_EQ(rig.runGoal(wall.contactGoal(5.0), 30.0)->state, SkillState::succeeded);
  SkillGoal hold = goalOf(SkillKind::hold);
  hold.force_n = 5.0;
  hold.duration_s = 8.0;
  const std::uint64_t id = rig.submit(hold);
  rig.run(4.0);
  const std::function<void(double)> sense = rig.before_update;
  rig.before_update = [&](double time_s) {
    sense(time_s);
    if (rig.hardware.next().force_torque) rig.hardware.next().force_torque->force_tool.x() = std::nan("");
  };
  rig.run(0.01);  // five bad samples
  rig.before_update = sense;
  rig.runUntil([&] { return rig.finalStatus(id).has_value(); }, 10.0);
  ASSERT_EQ(rig.finalStatus(id)->state, SkillState::succeeded);
  EXPECT_TRUE(std::isfinite(rig.agent.executor().filteredForce().norm()));
  const auto estimate = rig.agent.executor().contactSession()->stiffness.estimate();
  ASSERT_TRUE(estimate);
  EXPECT_TRUE(std::isfinite(estimate->stiffness_n_per_m));
  EXPECT_NEAR(estimate->stiffness_n_per_m, 1000.0, 20.0);
}

// A skill that commands what cannot be flown: a survey whose hint is finite
// but whose first leg's length is not (1e308 on two axes) samples that leg as
// NaN after its first tick. The stack refuses those setpoints; the agent must
// keep the vehicle on the setpoint it had, count the refusal, and fail the goal.
TEST(SkillAgent, GivenASkillWhoseSetpointIsNotFiniteThenTheStackKeepsThePreviousOneTheAgentCountsItAndTheGoalFails) {
  SkillRig rig;
  rig.submit(goalOf(SkillKind::hover));
  rig.run(0.5);
  const Vector3 held = rig.agent.controlStack().flightSetpoint().translation.position;
  ASSERT_EQ(rig.agent.rejectedSetpoints().total(), 0u);
  SkillGoal absurd = goalOf(SkillKind::survey);
  absurd.target = Vector3(1e308, 1e308, 3.0);
  const std::uint64_t id = rig.submit(absurd);
  ASSERT_TRUE(rig.runUntil([&] { return rig.finalStatus(id).has_value(); }, 1.0));
  const SkillStatus failed = *rig.finalStatus(id);
  EXPECT_EQ(failed.state, SkillState::failed);
  EXPECT_EQ(failed.failure, SkillFailure::invalid_setpoint);
  EXPECT_NE(failed.reason.find("flight setpoint (non-finite input)"), std::string::npos) << failed.reason;
  EXPECT_EQ(rig.agent.rejectedSetpoints().flight, 1u);
  EXPECT_EQ(rig.agent.rejectedSetpoints().joint, 0u);
  EXPECT_TRUE(rig.agent.controlStack().flightSetpoint().translation.position.isApprox(held, 1e-12));
  EXPECT_TRUE(finite(rig.hardware.lastCommand()));
  // The safe hover takes over where the vehicle is: armed, finite, nothing more refused.
  rig.run(1.0);
  EXPECT_EQ(rig.agent.rejectedSetpoints().total(), 1u);
  EXPECT_TRUE(rig.hardware.lastCommand().armed);
  EXPECT_TRUE(finite(rig.hardware.lastCommand()));
  EXPECT_TRUE(rig.agent.controlStack().flightSetpoint().translation.position.isApprox(held, 1e-9));
  EXPECT_EQ(rig.statusesOf(id).back().state, SkillState::failed);  // one final status, nothing after it
}

}  // namespace
}  // namespace bondline::skills
