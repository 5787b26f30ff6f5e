#include "bondline/agents/control/arm_load_model.hpp"

#include <cmath>

namespace bondline::control {
namespace {

Vector3 direction(double angle) { return Vector3(std::cos(angle), 0.0, std::sin(angle)); }
Vector3 normal(double angle) { return Vector3(-std::sin(angle), 0.0, std::cos(angle)); }

}  // namespace

ArmLoadModel::ArmLoadModel(const ArmParameters& arm, double gravity) : arm_(arm), sensor_(arm.sensor), gravity_(gravity) {}

ArmLoadModel::Layout ArmLoadModel::layout(const Vector3& joint_positions) const {
  Layout result;
  const std::array<double, 3> lengths{arm_.link1_length, arm_.link2_length, arm_.link3_length};
  const std::array<double, 3> masses{arm_.link1_mass, arm_.link2_mass, arm_.link3_mass};
  // The arm moves in the body x-z plane; angles turn body x towards body z.
  Vector3 joint = arm_.mount_position + Vector3(arm_.base_offset, 0.0, 0.0);
  double angle = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    angle += joint_positions[static_cast<int>(i)];
    result.joints[i] = joint;
    result.parts[i] = Part{masses[i], joint + 0.5 * lengths[i] * direction(angle),
                           masses[i] * lengths[i] * lengths[i] / 12.0, static_cast<int>(i)};
    joint += lengths[i] * direction(angle);
  }
  // `joint` is the flange now, `angle` the tool's.
  result.parts[3] = Part{arm_.tool_mass, joint + 0.5 * arm_.tool_length * direction(angle),
                         arm_.tool_mass * arm_.tool_length * arm_.tool_length / 12.0, 2};
  const Vector3 from_face = sensor_.centreOfMassFromFace();
  result.parts[4] = Part{sensor_.mass_kg,
                         joint + (arm_.tool_length + sensor_.thickness() + from_face.x()) * direction(angle) +
                             from_face.z() * normal(angle),
                         sensor_.inertiaInTool().y(), 2};
  return result;
}

Vector3 ArmLoadModel::gravityTorques(const Quaternion& attitude, const Vector3& joint_positions) const {
  const Layout arm = layout(joint_positions);
  const Vector3 g = attitude.normalized().conjugate() * Vector3(0.0, 0.0, -gravity_);  // body frame
  Vector3 torque = Vector3::Zero();
  for (int j = 0; j < 3; ++j) {
    for (const Part& part : arm.parts) {
      if (part.link < j) continue;
      const Vector3 r = part.centre - arm.joints[static_cast<std::size_t>(j)];
      const Vector3 force = part.mass * g;
      // Gravity's torque about the hinge axis (-y) is r_x F_z - r_z F_x; the servo supplies its opposite.
      torque[j] += r.z() * force.x() - r.x() * force.z();
    }
  }
  return torque;
}

Vector3 ArmLoadModel::jointInertia(const Vector3& joint_positions) const {
  const Layout arm = layout(joint_positions);
  Vector3 inertia = arm_.joint_armature;
  for (int j = 0; j < 3; ++j) {
    for (const Part& part : arm.parts) {
      if (part.link < j) continue;
      const Vector3 r = part.centre - arm.joints[static_cast<std::size_t>(j)];
      inertia[j] += part.mass * (r.x() * r.x() + r.z() * r.z()) + part.own_inertia;
    }
  }
  return inertia;
}

}  // namespace bondline::control
