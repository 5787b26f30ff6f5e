#include "bondline/sim/world.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "bondline/core/arm_kinematics.hpp"
#include "bondline/scenario/scenario_parameters.hpp"
#include "sim_test_vehicles.hpp"

namespace bondline::sim {
namespace {

VehicleParameters manipulatorParameters() {
  VehicleParameters vehicle = testing::plainManipulator();
  vehicle.sensors.force_noise = 0.0;
  vehicle.sensors.torque_noise = 0.0;
  return vehicle;
}

WorldParameters emptyWorld() {
  WorldParameters world;
  world.bridge.clear();
  return world;
}

TEST(WorldTest, GivenManipulatorAtRestWhenArmHeldThenForceTorqueReadsToolAndPayloadWeight) {
  World world(emptyWorld(), 1);
  SimulatedVehicle& vehicle = world.addVehicle(manipulatorParameters(), Vector3::Zero(), 0.0);
  // Hold the arm still: the servo torques come from a stiff PD on the truth.
  const Vector3 home = vehicle.parameters().arm->home_pose;
  for (int step = 0; step < 3000; ++step) {
    ActuatorCommand command;
    command.rotor_speeds.assign(4, 0.0);
    const Vector3 error = home - vehicle.truth().joint_positions;
    command.joint_torques = 20.0 * error - Vector3(0.6, 0.4, 0.2).cwiseProduct(vehicle.truth().joint_velocities);
    vehicle.write(command);
    world.step();
  }
  const ArmParameters& arm = *vehicle.parameters().arm;
  const double expected = (arm.tool_mass + arm.sensor.mass_kg) * world.parameters().gravity;
  const ForceTorqueSample& reading = vehicle.truth().force_torque;
  EXPECT_NEAR(reading.force_world.z(), expected, 0.01 * expected);
  EXPECT_NEAR(reading.force_world.head<2>().norm(), 0.0, 0.01 * expected);
}

// A servo's rotor inertia is on its joint's own rate. Were it on the link's
// absolute rotation, joints 2 and 3 turning against each other (link 3 keeping
// its direction) would see none of joint 3's, and servos whose damping is
// scheduled for a quarter-kilogram sensor (ArmLoadModel, diagonal armature)
// chattered at a quarter of their 500 Hz rate with the arm raised: the wrist
// read +16 / -11 N alternating every 2 ms (envelope study, deck underside).
TEST(WorldTest, GivenAQuarterKilogramSensorWhenScheduledServosHoldTheArmRaisedThenTheWristIsQuiet) {
  WorldParameters parameters = emptyWorld();
  parameters.gravity = 0.0;  // the wrist then reads only the tool's own motion
  World world(parameters, 1);
  VehicleParameters vehicle_parameters = manipulatorParameters();
  vehicle_parameters.arm->sensor.mass_kg = 0.224;
  SimulatedVehicle& vehicle = world.addVehicle(vehicle_parameters, Vector3(0.0, 0.0, 5.0), 0.0);
  // The agent's servo gains at 500 Hz, their damping times the inertia ratio
  // the agent's load model gives this sensor against the 0.05 kg reference at
  // this pose (FlightControlStack::jointDampingScale).
  const Vector3 proportional(15.0, 10.0, 5.0);
  const Vector3 damping = Vector3(0.6, 0.4, 0.2).cwiseProduct(Vector3(2.97, 3.08, 3.25));
  const Vector3 raised(0.3, 1.0, 0.25);
  ActuatorCommand command;
  command.rotor_speeds.assign(4, 0.0);
  double largest_wrist_force = 0.0;
  for (int step = 0; step < 3000; ++step) {
    if (step % 2 == 0) {
      const VehicleTruth& truth = vehicle.truth();
      command.joint_torques = proportional.cwiseProduct(raised - truth.joint_positions) -
                              damping.cwiseProduct(truth.joint_velocities);
    }
    vehicle.write(command);
    world.step();
    if (step >= 2000) largest_wrist_force = std::max(largest_wrist_force, vehicle.truth().force_torque.force_world.norm());
  }
  // Measured 5e-5 N and 0 rad; with the armature on the link instead, 14.2 N
  // and 0.038 rad.
  EXPECT_LT(largest_wrist_force, 1e-3);
  EXPECT_LT((vehicle.truth().joint_positions - raised).norm(), 0.01);
}

// ODE pushes a powered joint motor's whole torque bound into a stop it sits
// on: the armature's motor is off while a joint is on a stop (with an
// unbounded motor the pushed torque would be infinite).
TEST(WorldTest, GivenAJointDrivenIntoItsStopThenTheArmatureAddsNoTorque) {
  WorldParameters parameters = emptyWorld();
  parameters.gravity = 0.0;
  World world(parameters, 1);
  SimulatedVehicle& vehicle = world.addVehicle(manipulatorParameters(), Vector3(0.0, 0.0, 5.0), 0.0);
  const ArmParameters& arm = *vehicle.parameters().arm;
  ActuatorCommand command;
  command.rotor_speeds.assign(4, 0.0);
  double fastest_body_rate = 0.0;
  for (int step = 0; step < 2000; ++step) {
    // Joint 1 pressed down onto its lower stop with a third of its torque, the
    // others held.
    command.joint_torques = testing::jointHoldTorques(arm.home_pose, vehicle.truth().joint_positions,
                                                      vehicle.truth().joint_velocities);
    command.joint_torques[0] = -1.0;
    vehicle.write(command);
    world.step();
    fastest_body_rate = std::max(fastest_body_rate, vehicle.truth().angular_velocity.norm());
  }
  EXPECT_NEAR(vehicle.truth().joint_positions[0], arm.joint_lower_limits[0], 0.02);
  // The arm's swing onto the stop turns the floating airframe (measured
  // 1.22 rad/s); the motor's bound pushed into the stop spun it at 232 rad/s.
  EXPECT_NEAR(fastest_body_rate, 1.22, 0.2);
}

TEST(WorldTest, GivenProbePushedOnThePayloadFaceThenForceTorqueReadsThePushPlusTheToolWeight) {
  // The F/T sensor must see what acts on the rod and payload through contact,
  // not only their weight: a free box pressed on the contact face with a known
  // force, once everything is still, is held by the arm through the sensor.
  World world(emptyWorld(), 1);
  SimulatedVehicle& vehicle = world.addVehicle(manipulatorParameters(), Vector3::Zero(), 0.0);
  const Vector3 home = vehicle.parameters().arm->home_pose;
  const auto holdArm = [&] {
    ActuatorCommand command;
    command.armed = true;  // armed on the ground with the rotors still: it never sleeps
    command.rotor_speeds.assign(4, 0.0);
    command.joint_torques =
        testing::jointHoldTorques(home, vehicle.truth().joint_positions, vehicle.truth().joint_velocities);
    vehicle.write(command);
    world.step();
  };
  for (int step = 0; step < 1500; ++step) holdArm();
  const Pose face = vehicle.truth().contact_face;
  const Vector3 normal = face.orientation * Vector3::UnitX();  // out of the face
  constexpr double kProbeSide = 0.03;
  ProbeBody& probe =
      world.addProbe(face.position + (0.5 * kProbeSide + 0.001) * normal, Vector3::Constant(kProbeSide), 0.05, false);
  constexpr double kPush = 2.0;  // N, onto the face
  for (int step = 0; step < 3000; ++step) {
    probe.applyForce(-kPush * normal);
    holdArm();
  }
  ASSERT_LT(probe.velocity().norm(), 1e-4);
  const ArmParameters& arm = *vehicle.parameters().arm;
  const double tool_weight = (arm.tool_mass + arm.sensor.mass_kg) * world.parameters().gravity;
  const Vector3 expected = kPush * normal + Vector3(0.0, 0.0, tool_weight);
  EXPECT_NEAR((vehicle.truth().force_torque.force_world - expected).norm(), 0.0, 0.01 * kPush);
}

TEST(WorldTest, GivenArmMovedWhenComparedWithKinematicsThenSimulatedContactFaceMatchesEquationTwo) {
  World world(emptyWorld(), 1);
  SimulatedVehicle& vehicle = world.addVehicle(manipulatorParameters(), Vector3(1.0, 2.0, 0.0), 0.7);
  const Vector3 target(0.2, 0.6, -0.5);
  for (int step = 0; step < 3000; ++step) {
    ActuatorCommand command;
    command.rotor_speeds.assign(4, 0.0);
    command.joint_torques =
        testing::jointHoldTorques(target, vehicle.truth().joint_positions, vehicle.truth().joint_velocities);
    vehicle.write(command);
    world.step();
  }
  const VehicleTruth& truth = vehicle.truth();
  // A PD servo sags under gravity; what matters is that the arm left its home pose.
  EXPECT_GT((truth.joint_positions - vehicle.parameters().arm->home_pose).norm(), 0.5);
  const ArmKinematics kinematics(*vehicle.parameters().arm);
  const Pose expected = kinematics.endEffectorInWorld(truth.pose, truth.joint_positions);
  EXPECT_NEAR((truth.contact_face.position - expected.position).norm(), 0.0, 1e-3);
  EXPECT_NEAR(truth.contact_face.orientation.angularDistance(expected.orientation), 0.0, 1e-3);
}

TEST(WorldTest, GivenDisarmedVehicleStandingStillThenItKeepsReportingAndTakesOffWhenArmed) {
  World world(emptyWorld(), 1);
  VehicleParameters parameters = manipulatorParameters();
  SimulatedVehicle& vehicle = world.addVehicle(parameters, Vector3::Zero(), 0.0);
  const Vector3 home = parameters.arm->home_pose;
  const auto command = [&](bool armed, double rotor_speed) {
    ActuatorCommand actuators;
    actuators.armed = armed;
    actuators.rotor_speeds.assign(4, rotor_speed);
    actuators.joint_torques =
        testing::jointHoldTorques(home, vehicle.truth().joint_positions, vehicle.truth().joint_velocities);
    return actuators;
  };
  // Three seconds standing disarmed: long enough to be put to sleep.
  for (int step = 0; step < 3000; ++step) {
    vehicle.write(command(false, 0.0));
    world.step();
  }
  const double standing_height = vehicle.truth().pose.position.z();
  const SensorReadings readings = vehicle.read();
  ASSERT_TRUE(readings.imu.has_value());
  EXPECT_NEAR(readings.imu->specific_force.z(), world.parameters().gravity, 0.3);
  EXPECT_TRUE(vehicle.truth().feet_on_ground);
  // Armed with more than hover speed, it rises (open loop, so only briefly:
  // without attitude control the arm's weight soon tips it).
  for (int step = 0; step < 400; ++step) {
    vehicle.write(command(true, 1000.0));
    world.step();
  }
  EXPECT_GT(vehicle.truth().pose.position.z(), standing_height + 0.2);
  EXPECT_FALSE(vehicle.truth().feet_on_ground);
  EXPECT_EQ(vehicle.truth().collisions, 0);
}

}  // namespace
}  // namespace bondline::sim
