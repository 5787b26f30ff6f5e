// The agent's arm load model against the simulated arm: the gravity
// feed-forward it gives the joint servos is what holds the arm, links, rod
// and sensor, whatever sensor the ground crew mounted.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "bondline/agents/control/flight_control_stack.hpp"
#include "bondline/scenario/scenario_parameters.hpp"
#include "bondline/sim/world.hpp"

namespace bondline::control {
namespace {

struct StandingManipulator {
  explicit StandingManipulator(bool feed_forward) : controller(withFeedForward(setup.controller, feed_forward)) {}
  static ControllerParameters withFeedForward(ControllerParameters controller, bool feed_forward) {
    controller.joint_servo.gravity_feed_forward = feed_forward;
    return controller;
  }
  ScenarioParameters scenario = loadScenarioFile(std::string(BONDLINE_SOURCE_DIR) + "/configs/scenarios/fly.yaml");
  const VehicleSetup& setup = manipulator();
  sim::World world{scenario.world, scenario.seed};
  sim::SimulatedVehicle& vehicle = world.addVehicle(setup.vehicle, setup.start_position, setup.start_yaw);
  VehicleParameters model = setup.vehicle;
  ControllerParameters controller;
  FlightControlStack stack{model, controller, scenario.world.gravity};
  VehicleEstimate estimate;

  const VehicleSetup& manipulator() {
    for (const VehicleSetup& candidate : scenario.vehicles) {
      if (candidate.vehicle.type == VehicleType::manipulator) return candidate;
    }
    throw std::runtime_error("fly.yaml has no manipulator");
  }

  void mount(const SensorPayload& sensor) {
    ASSERT_TRUE(vehicle.mountSensor(sensor));
    model.arm->sensor = sensor;
    stack.setVehicleModel(model);
  }

  // The arm held at its home pose on the ground for `seconds`, the vehicle
  // armed with its rotors still (a disarmed vehicle that stands still sleeps,
  // and a sleeping arm answers no torque).
  void hold(double seconds, bool release = false) {
    ASSERT_TRUE(stack.setJointSetpoint(model.arm->home_pose));
    const double end = world.timeSeconds() + seconds;
    while (world.timeSeconds() < end) {
      absorbReadings(estimate, vehicle.read());
      ActuatorCommand command = stack.update(world.timeSeconds(), estimate);
      command.release_payload = release;
      command.armed = true;
      std::fill(command.rotor_speeds.begin(), command.rotor_speeds.end(), 0.0);
      vehicle.write(command);
      world.step();
    }
  }
};

// The model against the simulated arm: without the feed-forward (the
// default) the servos' integrators come to hold exactly the model's gravity
// torques (within 1 %: the links' widths, which the model leaves out, and the
// encoders' noise make the rest); with it they have nothing left to hold.
// On the pad, not in the air, so that nothing but the arm moves; a 0.25 kg
// sensor rocks the standing vehicle on its gear and is left to the flights.
TEST(ArmLoadModel, GivenTheArmStandingWithEachSensorThenTheModelsGravityTorquesAreWhatHoldsIt) {
  const SensorCatalog catalog;
  for (const char* name : {"accelerometer", "tilt_meter", "strain_gauge"}) {
    SCOPED_TRACE(name);
    StandingManipulator carried(false);
    carried.mount(*catalog.find(name));
    carried.hold(3.0);
    const Vector3 load = carried.stack.armGravityTorques(carried.estimate);
    const Vector3 integral = carried.stack.jointServo().integral();
    StandingManipulator compensated(true);
    compensated.mount(*catalog.find(name));
    compensated.hold(3.0);
    const Vector3 left = compensated.stack.jointServo().integral();
    for (int joint = 0; joint < 3; ++joint) {
      EXPECT_GT(load[joint], 0.1) << "joint " << joint + 1 << " lifts the arm";
      EXPECT_NEAR(integral[joint], load[joint], 0.01 * load[joint]) << "joint " << joint + 1;
      EXPECT_LT(std::abs(left[joint]), 0.01 * load[joint]) << "joint " << joint + 1;
    }
    EXPECT_LT((carried.vehicle.truth().joint_positions - carried.model.arm->home_pose).cwiseAbs().maxCoeff(), 2e-3);
  }
}

// The load follows the sensor: the tilt meter's 70 g more than the
// accelerometer, further out (its 35 mm housing), adds m g r on each joint.
TEST(ArmLoadModel, GivenAHeavierSensorThenEachJointsGravityTorqueGrowsByItsWeightTimesItsLever) {
  const SensorCatalog catalog;
  const ArmParameters arm;
  ArmLoadModel model(arm, 9.81);
  const Vector3 joints = arm.home_pose;
  model.setSensor(*catalog.find("accelerometer"));
  const Vector3 light = model.gravityTorques(Quaternion::Identity(), joints);
  model.setSensor(*catalog.find("tilt_meter"));
  const Vector3 heavy = model.gravityTorques(Quaternion::Identity(), joints);
  // The sensor's centre of mass along the level arm, from each joint.
  const auto lever = [&](const SensorPayload& sensor, int joint) {
    double angle = 0.0;
    double x = 0.0;
    const double lengths[3] = {arm.link1_length, arm.link2_length, arm.link3_length};
    for (int i = 0; i < 3; ++i) {
      angle += joints[i];
      if (i >= joint) x += lengths[i] * std::cos(angle);
    }
    const Vector3 from_face = sensor.centreOfMassFromFace();
    return x + (arm.tool_length + sensor.thickness() + from_face.x()) * std::cos(angle) - from_face.z() * std::sin(angle);
  };
  for (int joint = 0; joint < 3; ++joint) {
    const double expected = 9.81 * (0.12 * lever(*catalog.find("tilt_meter"), joint) -
                                    0.05 * lever(*catalog.find("accelerometer"), joint));
    EXPECT_NEAR(heavy[joint] - light[joint], expected, 1e-9) << "joint " << joint + 1;
    EXPECT_GT(heavy[joint] - light[joint], 0.25) << "joint " << joint + 1;
  }
}

// The tool body is reshaped at each release and mount (its origin moved to
// the new centre of mass, joint 3 re-anchored): the arm's pose, the contact
// face on the tool and the joint readings come back as they were, though the
// tilt meter moves the body's centre of mass by 15 cm. (A 0.25 kg sensor
// rocks the standing vehicle on its gear: not a test of the reshaping.)
TEST(ArmLoadModel, GivenTheSensorReleasedAndMountedAgainThenTheArmAndTheContactFaceAreWhereTheyWere) {
  StandingManipulator rig(true);
  const SensorPayload heavy = *SensorCatalog().find("tilt_meter");
  rig.mount(heavy);
  rig.hold(1.0);
  const auto faceInBody = [&] {
    const sim::VehicleTruth& truth = rig.vehicle.truth();
    return truth.pose.inverse().compose(truth.contact_face);
  };
  const Pose before = faceInBody();
  const Vector3 joints_before = rig.vehicle.truth().joint_positions;
  rig.model.arm->sensor.mass_kg = 0.0;  // released: the model's sensor has no mass
  rig.stack.setVehicleModel(rig.model);
  rig.hold(3.0, true);
  ASSERT_TRUE(rig.vehicle.truth().payload_released);
  EXPECT_LT((rig.vehicle.truth().joint_positions - joints_before).cwiseAbs().maxCoeff(), 2e-3);
  EXPECT_LT((faceInBody().position - before.position).norm(), 1e-3);
  rig.mount(heavy);
  rig.hold(3.0);
  EXPECT_FALSE(rig.vehicle.truth().payload_released);
  EXPECT_LT((rig.vehicle.truth().joint_positions - joints_before).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT((faceInBody().position - before.position).norm(), 5e-4);
  EXPECT_LT(faceInBody().orientation.angularDistance(before.orientation), 1e-3);
}

// The thrust feed-forward follows the sensor: hovering at its setpoint, the
// stack asks the rotors for the model's weight, 70 g x g more with the tilt
// meter on the rod than with the accelerometer, and back again once it is
// let go of (mass 0 in the model).
TEST(ArmLoadModel, GivenTheSensorOnTheRodChangesThenTheHoverThrustChangesByItsWeight) {
  const ControllerParameters controller;
  VehicleParameters vehicle;
  vehicle.type = VehicleType::manipulator;
  vehicle.airframe.rotors = makeRotorLayout("plus", 4, 0.314);
  vehicle.arm = ArmParameters{};
  const double g = 9.80665;
  FlightControlStack stack(vehicle, controller, g);
  VehicleEstimate estimate;
  estimate.pose.position = Vector3(0.0, 0.0, 2.0);
  estimate.valid = true;
  FlightSetpoint hover;
  hover.translation.position = estimate.pose.position;
  ASSERT_TRUE(stack.setFlightSetpoint(hover));
  stack.arm();
  const auto thrustAt = [&](double time_s) { return (stack.update(time_s, estimate), stack.thrustAttitude().thrust); };
  const double with_accelerometer = thrustAt(0.0);
  EXPECT_NEAR(with_accelerometer, vehicle.totalMass() * g, 1e-9);
  vehicle.arm->sensor = *SensorCatalog().find("tilt_meter");
  stack.setVehicleModel(vehicle);
  EXPECT_NEAR(thrustAt(0.01) - with_accelerometer, 0.07 * g, 1e-9);
  vehicle.arm->sensor.mass_kg = 0.0;
  stack.setVehicleModel(vehicle);
  EXPECT_NEAR(with_accelerometer - thrustAt(0.02), 0.05 * g, 1e-9);
}

}  // namespace
}  // namespace bondline::control
