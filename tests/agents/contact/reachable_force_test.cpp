// The reachable pressing force (issue 14, item 2) against answers derived by
// hand for vehicles where one bound is made to bind, and its behaviour over
// the face angles, payloads and winds of the envelope.
#include "bondline/agents/contact/reachable_force.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace bondline::contact {
namespace {

constexpr double kGravity = 9.81;

VehicleParameters manipulator() {
  VehicleParameters vehicle;
  vehicle.type = VehicleType::manipulator;
  vehicle.arm = ArmParameters{};
  vehicle.airframe.rotors = makeRotorLayout("plus", 4, 0.314);
  return vehicle;
}

// Servos and rotors far stronger than needed: only the tilt and the thrust can bind.
VehicleParameters strongManipulator() {
  VehicleParameters vehicle = manipulator();
  vehicle.arm->joint_max_torque = Vector3(1e6, 1e6, 1e6);
  vehicle.airframe.rotors = makeRotorLayout("plus", 4, 100.0);  // 100 m arms: any moment
  return vehicle;
}

TEST(ReachableForce, GivenAWallAndStrongServosThenTheTiltBindsAtWeightTimesTanOfTheUsableTilt) {
  const VehicleParameters vehicle = strongManipulator();
  const ControllerParameters controller;
  const ReachableForce reach = reachablePressingForce(vehicle, controller, kGravity, 0.0, WindParameters{});
  // Horizontal push F against weight m g: tan(tilt) = F / (m g).
  const double expected = vehicle.totalMass() * kGravity * std::tan(0.85 * controller.position.max_tilt);
  EXPECT_EQ(reach.limit, "tilt");
  EXPECT_NEAR(reach.max_force_n, expected, 2e-3);
}

TEST(ReachableForce, GivenWindAtTheWallThenItsDragComesOffTheForce) {
  const VehicleParameters vehicle = strongManipulator();
  const ControllerParameters controller;
  WindParameters wind;
  wind.steady = Vector3(0.0, 4.0, 0.0);  // along the wall: the worst direction is assumed anyway
  wind.gust_standard_deviation = 0.5;
  const ReachableForce calm = reachablePressingForce(vehicle, controller, kGravity, 0.0, WindParameters{});
  const ReachableForce windy = reachablePressingForce(vehicle, controller, kGravity, 0.0, wind);
  const AirframeParameters& airframe = vehicle.airframe;
  const double hover_speed = std::sqrt(vehicle.totalMass() * kGravity / (4.0 * airframe.thrust_constant));
  const double drag = (airframe.linear_drag.x() + 4.0 * airframe.rotor_drag_coefficient * hover_speed) * (4.0 + 2.0 * 0.5);
  EXPECT_NEAR(calm.max_force_n - windy.max_force_n, drag, 2e-3);
}

TEST(ReachableForce, GivenTheDeckUndersideThenTheThrustBindsAtWhatTheRotorsGiveBeyondTheWeight) {
  const VehicleParameters vehicle = strongManipulator();
  const ControllerParameters controller;
  const ReachableForce reach = reachablePressingForce(vehicle, controller, kGravity, M_PI / 2, WindParameters{});
  const AirframeParameters& airframe = vehicle.airframe;
  const double rotors = 4.0 * airframe.thrust_constant * airframe.max_rotor_speed * airframe.max_rotor_speed;
  EXPECT_EQ(reach.limit, "thrust");
  EXPECT_NEAR(reach.max_force_n, controller.position.max_thrust_fraction * rotors - vehicle.totalMass() * kGravity, 2e-3);
  EXPECT_NEAR(reach.tilt_rad, 0.0, 1e-9);
}

TEST(ReachableForce, GivenNoArmOrAWindTooStrongToHoverThenNothingIsReachable) {
  VehicleParameters sprayer;
  EXPECT_EQ(reachablePressingForce(sprayer, ControllerParameters{}, kGravity, 0.0, WindParameters{}).max_force_n, 0.0);
  WindParameters gale;
  gale.steady = Vector3(60.0, 0.0, 0.0);
  const ReachableForce reach = reachablePressingForce(manipulator(), ControllerParameters{}, kGravity, 0.0, gale);
  EXPECT_EQ(reach.max_force_n, 0.0);
  EXPECT_EQ(reach.limit.rfind("hover", 0), 0u) << reach.limit;
}

// The reference vehicle over the envelope: printed for the docs, and the
// invariants a regression would break.
TEST(ReachableForce, GivenTheReferenceManipulatorThenTheForceIsBoundedAndWindNeverHelps) {
  const ControllerParameters controller;
  for (const double payload : {0.01, 0.05, 0.12, 0.25}) {
    for (int degrees = 0; degrees <= 90; degrees += 15) {
      VehicleParameters vehicle = manipulator();
      vehicle.arm->sensor.mass_kg = payload;
      const double angle = degrees * M_PI / 180.0;
      const ReachableForce calm = reachablePressingForce(vehicle, controller, kGravity, angle, WindParameters{});
      WindParameters wind;
      wind.steady = Vector3(5.0, 0.0, 0.0);
      wind.gust_standard_deviation = 1.5;
      const ReachableForce windy = reachablePressingForce(vehicle, controller, kGravity, angle, wind);
      std::printf("payload %.2f kg, face %2d deg: %6.2f N (%s), in 5 m/s + 1.5 gusts %6.2f N (%s)\n", payload, degrees,
                  calm.max_force_n, calm.limit.c_str(), windy.max_force_n, windy.limit.c_str());
      EXPECT_GT(calm.max_force_n, 0.0);
      EXPECT_LT(calm.max_force_n, 100.0);
      EXPECT_LE(windy.max_force_n, calm.max_force_n + 1e-3);
    }
  }
}

}  // namespace
}  // namespace bondline::contact
