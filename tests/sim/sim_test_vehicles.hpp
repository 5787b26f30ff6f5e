#pragma once
// The plain vehicles the sim tests fly: the reference airframe (plus, 4
// rotors, 0.314 m arms) as a manipulator with the default arm or as a
// sprayer; a test adds what it needs (a camera, no F/T noise).
#include "bondline/core/vehicle_parameters.hpp"

namespace bondline::sim::testing {

inline VehicleParameters plainManipulator() {
  VehicleParameters vehicle;
  vehicle.id = "manipulator";
  vehicle.type = VehicleType::manipulator;
  vehicle.airframe.rotors = makeRotorLayout("plus", 4, 0.314);
  vehicle.arm = ArmParameters{};
  return vehicle;
}

inline VehicleParameters plainSprayer() {
  VehicleParameters vehicle;
  vehicle.id = "sprayer";
  vehicle.type = VehicleType::sprayer;
  vehicle.airframe.rotors = makeRotorLayout("plus", 4, 0.314);
  vehicle.sprayer = SprayerPayloadParameters{};
  return vehicle;
}

// Joint torques of a stiff PD hold of the arm at `target` (the tests' own
// servo: 20 N m/rad, damping 0.6, 0.4, 0.2 N m s/rad from joint 1 to 3).
inline Vector3 jointHoldTorques(const Vector3& target, const Vector3& joint_positions, const Vector3& joint_velocities) {
  return 20.0 * (target - joint_positions) - Vector3(0.6, 0.4, 0.2).cwiseProduct(joint_velocities);
}

}  // namespace bondline::sim::testing
