#include "bondline/agents/control/beta_split.hpp"

#include <algorithm>
#include <cmath>

namespace bondline::control {
namespace {

ArmParameters withMargin(ArmParameters arm, double margin) {
  for (int i = 0; i < 3; ++i) {
    const double centre = 0.5 * (arm.joint_lower_limits[i] + arm.joint_upper_limits[i]);
    arm.joint_lower_limits[i] = std::min(centre, arm.joint_lower_limits[i] + margin);
    arm.joint_upper_limits[i] = std::max(centre, arm.joint_upper_limits[i] - margin);
  }
  return arm;
}

}  // namespace

BetaSplit::BetaSplit(const ArmParameters& arm, double limit_margin) : kinematics_(withMargin(arm, limit_margin)) {}

StepResult<BetaSplitOutput> BetaSplit::update(const Vector3& planned_uav_position, double yaw,
                                              const Vector3& planned_joints, const Vector3& displacement_world,
                                              double beta) const {
  if (!planned_uav_position.allFinite() || !std::isfinite(yaw) || !planned_joints.allFinite() ||
      !displacement_world.allFinite() || !std::isfinite(beta)) {
    return {ControlStatus::non_finite_input, {}};
  }
  beta = std::clamp(beta, 0.0, 1.0);
  const Quaternion heading(Eigen::AngleAxisd(yaw, Vector3::UnitZ()));
  const Vector3 displacement_body = heading.conjugate() * displacement_world;
  // L0: x = body forward, y = body up.
  const Vector2 arm_share = (1.0 - beta) * Vector2(displacement_body.x(), displacement_body.z());
  const Vector2 planned_tip = kinematics_.endEffectorPosition(planned_joints);
  const ArmInverseKinematics solution = kinematics_.inverse(
      planned_tip + arm_share, ArmKinematics::approachAngle(planned_joints), planned_joints);
  const Vector2 arm_done = kinematics_.endEffectorPosition(solution.joints) - planned_tip;
  // The UAV takes its share, the sideways part, and whatever the arm could not do.
  const Vector2 uav_planar = Vector2(displacement_body.x(), displacement_body.z()) - arm_done;
  const Vector3 uav_body(uav_planar.x(), displacement_body.y(), uav_planar.y());
  BetaSplitOutput output;
  output.uav_position = planned_uav_position + heading * uav_body;
  output.joints = solution.joints;
  output.arm_limited = !solution.exact;
  return {ControlStatus::ok, output};
}

}  // namespace bondline::control
