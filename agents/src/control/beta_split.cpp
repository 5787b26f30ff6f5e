#include "bondline/agents/control/beta_split.hpp"

#include <algorithm>
#include <cmath>

namespace bondline::control {
namespace {

constexpr double kMinimumElbowBend = 0.3;  // rad: joint 2 never straightens (a singularity)

ArmParameters withMargin(ArmParameters arm, double margin) {
  for (int i = 0; i < 3; ++i) {
    const double centre = 0.5 * (arm.joint_lower_limits[i] + arm.joint_upper_limits[i]);
    arm.joint_lower_limits[i] = std::min(centre, arm.joint_lower_limits[i] + margin);
    arm.joint_upper_limits[i] = std::max(centre, arm.joint_upper_limits[i] - margin);
  }
  // Elbow up, as q* is: the arm keeps its dexterity and cannot flip branch.
  arm.joint_lower_limits[1] =
      std::min(arm.joint_upper_limits[1], std::max(arm.joint_lower_limits[1], kMinimumElbowBend));
  return arm;
}

// Heading (yaw) of a possibly tilted attitude: where its forward axis points.
double headingOf(const Quaternion& attitude) {
  const Vector3 forward = attitude * Vector3::UnitX();
  return std::atan2(forward.y(), forward.x());
}

}  // namespace

BetaSplit::BetaSplit(const ArmParameters& arm, double limit_margin) : kinematics_(withMargin(arm, limit_margin)) {}

Result<BetaSplitOutput, ControlCode> BetaSplit::update(const Vector3& planned_uav_position, const Quaternion& attitude,
                                                       const Vector3& planned_joints, double approach_angle,
                                                       const Vector3& displacement_world, double beta) const {
  if (!planned_uav_position.allFinite() || !attitude.coeffs().allFinite() || attitude.norm() < 1e-6 ||
      !planned_joints.allFinite() || !std::isfinite(approach_angle) || !displacement_world.allFinite() ||
      !std::isfinite(beta)) {
    return failure(ControlCode::non_finite_input);
  }
  beta = std::clamp(beta, 0.0, 1.0);
  const Quaternion orientation = attitude.normalized();
  // The plan was made level (hover): that is where the tip is meant to be.
  const Pose planned_body{planned_uav_position, Quaternion(Eigen::AngleAxisd(headingOf(orientation), Vector3::UnitZ()))};
  const Vector3 planned_tip = kinematics_.endEffectorInWorld(planned_body, planned_joints).position;
  const Vector3 target = planned_tip + displacement_world;
  const Pose uav_reference{planned_uav_position + beta * displacement_world, orientation};

  // The tilt is taken by joint 3 alone, turning the tool about the wrist: holding
  // the tip still while turning would swing the small arm to its extremes. The
  // tip's resulting displacement goes to the UAV with the rest below.
  const Vector3 forward = orientation * Vector3::UnitX();
  const double heading = headingOf(orientation);
  const double elevation = std::atan2(forward.z(), forward.dot(Vector3(std::cos(heading), std::sin(heading), 0.0)));
  Vector3 tilted_joints = planned_joints;
  tilted_joints.z() += approach_angle - elevation - ArmKinematics::approachAngle(planned_joints);
  // The arm's share, in its base frame L0 (x forward, y up) of the real body.
  const Vector3 share_body = orientation.conjugate() * ((1.0 - beta) * displacement_world);
  const Vector3 share_base = kinematics_.baseInBody().orientation.conjugate() * share_body;
  const ArmInverseKinematics solution =
      kinematics_.inverse(kinematics_.endEffectorPosition(tilted_joints) + Vector2(share_base.x(), share_base.y()),
                          ArmKinematics::approachAngle(tilted_joints), tilted_joints);

  // The UAV takes its share, the sideways part, and whatever the arm could not do.
  BetaSplitOutput output;
  output.joints = solution.joints;
  output.uav_position =
      uav_reference.position + (target - kinematics_.endEffectorInWorld(uav_reference, solution.joints).position);
  output.arm_limited = !solution.exact;
  return output;
}

Result<BetaSplitOutput, ControlCode> BetaSplit::update(const Vector3& planned_uav_position, double yaw,
                                                       const Vector3& planned_joints, const Vector3& displacement_world,
                                                       double beta) const {
  if (!std::isfinite(yaw)) return failure(ControlCode::non_finite_input);
  return update(planned_uav_position, Quaternion(Eigen::AngleAxisd(yaw, Vector3::UnitZ())), planned_joints,
                ArmKinematics::approachAngle(planned_joints), displacement_world, beta);
}

}  // namespace bondline::control
