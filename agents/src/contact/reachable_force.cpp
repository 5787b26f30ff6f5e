#include "bondline/agents/contact/reachable_force.hpp"

#include <algorithm>
#include <cmath>

#include "bondline/core/arm_kinematics.hpp"

namespace bondline::contact {
namespace {

// The y component of a x b for vectors in the body's x-z plane: the moment
// about the pitch axis.
double pitchMoment(const Vector3& arm, const Vector3& force) { return arm.z() * force.x() - arm.x() * force.z(); }

// In L0 (x forward, y up): the planar moment of `force` at `tip` about `joint`.
double planarMoment(const Vector2& joint, const Vector2& tip, const Vector2& force) {
  const Vector2 lever = tip - joint;
  return lever.x() * force.y() - lever.y() * force.x();
}

struct Balance {
  bool feasible = false;
  std::string limit;
  double tilt_rad = 0.0;
};

class PressBalance {
 public:
  PressBalance(const VehicleParameters& vehicle, const ArmKinematics& kinematics, const ControllerParameters& controller,
               double gravity, double face_angle_rad, const WindParameters& wind, const ReachableForceMargins& margins)
      : arm_(*vehicle.arm),
        kinematics_(kinematics),
        margins_(margins),
        gravity_(gravity),
        mass_(vehicle.totalMass()),
        face_angle_(face_angle_rad),
        max_tilt_(controller.position.max_tilt * margins.tilt_fraction),
        planned_joints_(kinematics_.optimalPose(face_angle_rad).joints) {
    AirframeParameters airframe = vehicle.airframe;
    // The loader always lists the rotors; a vehicle built in code may not.
    if (airframe.rotors.empty()) airframe.rotors = makeRotorLayout("plus", 4, 0.314);
    rotor_count_ = airframe.rotors.size();
    rotor_max_thrust_ = airframe.thrust_constant * airframe.max_rotor_speed * airframe.max_rotor_speed;
    max_total_thrust_ = controller.position.max_thrust_fraction * rotor_max_thrust_ * rotor_count_;
    for (const RotorParameters& rotor : airframe.rotors) rotor_lever_sum_ += std::abs(rotor.position.x());
    // Drag at the hover rotor speed, the wind along the face's horizontal.
    const double hover_speed = std::sqrt(mass_ * gravity_ / (rotor_count_ * airframe.thrust_constant));
    const double air_speed = wind.steady.head<2>().norm() + margins.gust_sigmas * wind.gust_standard_deviation;
    drag_n_ = (airframe.linear_drag.x() + rotor_count_ * airframe.rotor_drag_coefficient * hover_speed) * air_speed;
  }

  Balance at(double force_n) const {
    Balance balance;
    const Vector3 inward(std::cos(face_angle_), 0.0, std::sin(face_angle_));  // body plane: x toward the face
    // Thrust vector (world x-z, x toward the face): gravity, the push, the drag.
    const Vector3 thrust = Vector3(0.0, 0.0, mass_ * gravity_) + force_n * inward + Vector3(drag_n_, 0.0, 0.0);
    balance.tilt_rad = std::atan2(thrust.x(), thrust.z());
    if (thrust.z() <= 0.0 || balance.tilt_rad > max_tilt_) return fail(balance, "tilt");
    const double total = thrust.norm();
    if (total > max_total_thrust_) return fail(balance, "thrust");
    // The body is pitched nose down by the tilt; work in the body frame.
    const double pitch = balance.tilt_rad;
    const auto toBody = [pitch](const Vector3& world) {
      return Vector3(std::cos(pitch) * world.x() - std::sin(pitch) * world.z(), world.y(),
                     std::sin(pitch) * world.x() + std::cos(pitch) * world.z());
    };
    const Vector3 push_on_tool = toBody(-force_n * inward);
    // The sensor stays flush on the face: as the agent's BetaSplit does, joint
    // 3 alone takes the body's pitch, joints 1 and 2 stay at q* for the face.
    Vector3 joints = planned_joints_;
    joints[2] += pitch;
    const Vector3 centre_of_mass = centreOfMassInBody(joints);
    const Vector3 tip = kinematics_.endEffectorInBody(joints).position;
    // Moments about the centre of mass: the push at the tool, the thrust at
    // the rotor plane's centre (the body origin); the rotors make up the rest.
    const double needed = -(pitchMoment(tip - centre_of_mass, push_on_tool) +
                            pitchMoment(-centre_of_mass, Vector3(0.0, 0.0, total)));
    const double mean = total / rotor_count_;
    const double swing = margins_.rotor_fraction * std::min(rotor_max_thrust_ - mean, mean);
    if (swing <= 0.0 || std::abs(needed) > swing * rotor_lever_sum_) return fail(balance, "rotors");
    // Joint torques: the push and the carried end's weight at the tool, in L0
    // (x body forward, y body up).
    const Vector3 weight_body = toBody(Vector3(0.0, 0.0, -(arm_.sensor.mass_kg + arm_.tool_mass) * gravity_));
    const Vector3 load = push_on_tool + weight_body;
    const Vector2 load_l0(load.x(), load.z());
    const Vector2 tip_l0 = kinematics_.endEffectorPosition(joints);
    const Vector2 joints_l0[3] = {Vector2::Zero(), arm_.link1_length * Vector2(std::cos(joints[0]), std::sin(joints[0])),
                                  kinematics_.wristPosition(joints)};
    for (int j = 0; j < 3; ++j) {
      const double torque = planarMoment(joints_l0[j], tip_l0, load_l0);
      if (std::abs(torque) > margins_.joint_fraction * arm_.joint_max_torque[j]) {
        return fail(balance, "joint " + std::to_string(j + 1));
      }
    }
    balance.feasible = true;
    return balance;
  }

 private:
  static Balance fail(Balance balance, std::string limit) {
    balance.feasible = false;
    balance.limit = std::move(limit);
    return balance;
  }

  // The airframe at the body origin, each link's mass at its middle and the
  // tool and payload at the contact face, at the pressing pose.
  Vector3 centreOfMassInBody(const Vector3& q) const {
    const Pose base = kinematics_.baseInBody();
    const auto inBody = [&base](const Vector2& l0) { return base.transformPoint(Vector3(l0.x(), l0.y(), 0.0)); };
    const Vector2 elbow = arm_.link1_length * Vector2(std::cos(q[0]), std::sin(q[0]));
    const Vector2 wrist = kinematics_.wristPosition(q);
    const Vector2 tip = kinematics_.endEffectorPosition(q);
    Vector3 moment = arm_.link1_mass * inBody(0.5 * elbow) + arm_.link2_mass * inBody(0.5 * (elbow + wrist)) +
                     arm_.link3_mass * inBody(wrist) + (arm_.tool_mass + arm_.sensor.mass_kg) * inBody(tip);
    return moment / mass_;
  }

  const ArmParameters& arm_;
  const ArmKinematics& kinematics_;
  ReachableForceMargins margins_;
  double gravity_;
  double mass_;
  double face_angle_;
  double max_tilt_;
  Vector3 planned_joints_;
  std::size_t rotor_count_ = 1;
  double rotor_max_thrust_ = 0.0;
  double max_total_thrust_ = 0.0;
  double rotor_lever_sum_ = 0.0;
  double drag_n_ = 0.0;
};

}  // namespace

ReachableForce reachablePressingForce(const VehicleParameters& vehicle, const ControllerParameters& controller,
                                      double gravity, double face_angle_rad, const WindParameters& wind,
                                      const ReachableForceMargins& margins) {
  if (!vehicle.arm) return ReachableForce{0.0, "no arm", 0.0};
  const ArmKinematics kinematics(*vehicle.arm);
  return reachablePressingForce(vehicle, kinematics, controller, gravity, face_angle_rad, wind, margins);
}

ReachableForce reachablePressingForce(const VehicleParameters& vehicle, const ArmKinematics& kinematics,
                                      const ControllerParameters& controller, double gravity, double face_angle_rad,
                                      const WindParameters& wind, const ReachableForceMargins& margins) {
  ReachableForce result;
  if (!vehicle.arm) {
    result.limit = "no arm";
    return result;
  }
  const PressBalance balance(vehicle, kinematics, controller, gravity, face_angle_rad, wind, margins);
  const Balance at_zero = balance.at(0.0);
  if (!at_zero.feasible) {
    result.limit = "hover (" + at_zero.limit + ")";
    return result;
  }
  const Balance at_cap = balance.at(margins.force_cap_n);
  if (at_cap.feasible) {
    result.max_force_n = margins.force_cap_n;
    result.limit = "none";
    result.tilt_rad = at_cap.tilt_rad;
    return result;
  }
  // Every bound grows with the force along one face: bisect to 1 mN.
  double low = 0.0, high = margins.force_cap_n;
  std::string limit = at_cap.limit;
  while (high - low > 1e-3) {
    const double middle = 0.5 * (low + high);
    const Balance at_middle = balance.at(middle);
    if (at_middle.feasible) {
      low = middle;
    } else {
      high = middle;
      limit = at_middle.limit;
    }
  }
  result.max_force_n = low;
  result.limit = limit;
  result.tilt_rad = balance.at(low).tilt_rad;
  return result;
}

}  // namespace bondline::contact
