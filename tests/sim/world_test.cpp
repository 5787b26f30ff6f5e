#include "bondline/sim/world.hpp"

#include <gtest/gtest.h>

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
