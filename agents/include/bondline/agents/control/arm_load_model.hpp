#pragma once
// What the arm's links, the rod and the sensor on its tip load the joints
// with, from the agent's model of its vehicle (the sensor the ground crew
// mounted, nothing once it is released):
//  - each joint's inertia about its axis (the links beyond it held rigid),
//    against which the servos' damping is scheduled (FlightControlStack): a
//    0.25 kg sensor on the tip triples it, and the servos tuned for the
//    0.05 kg reference let the arm and the airframe swing together;
//  - the gravity torques at the vehicle's attitude and the arm's pose (a
//    0.25 kg sensor is 1.5 N m on joint 1, half its torque), a feed-forward
//    the servos take only when control.joint_servo.gravity_feed_forward is
//    set: the integrators carry the load by default, which measured better
//    with heavy sensors pressed on a face (BENCHMARKS.md).
// The parts are point masses at their centres, with their own box inertias,
// as the simulation builds them (links and rod uniform, the sensor at its
// catalog centre of mass), plus each joint's servo armature.
#include <array>

#include "bondline/core/vehicle_parameters.hpp"

namespace bondline::control {

class ArmLoadModel {
 public:
  ArmLoadModel(const ArmParameters& arm, double gravity);
  // The sensor on the rod changed (mounted, or released: mass 0).
  void setSensor(const SensorPayload& sensor) { sensor_ = sensor; }
  const SensorPayload& sensor() const { return sensor_; }
  // N m per joint, positive as the joint angles (about body -y).
  Vector3 gravityTorques(const Quaternion& attitude, const Vector3& joint_positions) const;
  // kg m^2 per joint, about its hinge.
  Vector3 jointInertia(const Vector3& joint_positions) const;

 private:
  struct Part {
    double mass = 0.0;
    Vector3 centre = Vector3::Zero();  // body frame
    double own_inertia = 0.0;          // kg m^2 about its centre, about the hinge axis
    int link = 0;                      // the link it rides on (0..2): joints 0..link carry it
  };
  struct Layout {
    std::array<Vector3, 3> joints{};  // body frame
    std::array<Part, 5> parts{};      // three links, the rod, the sensor
  };
  Layout layout(const Vector3& joint_positions) const;

  ArmParameters arm_;
  SensorPayload sensor_;
  double gravity_;
};

}  // namespace bondline::control
