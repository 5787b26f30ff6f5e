#pragma once
// The approach geometry fixed by a surface's outward normal: the heading that
// puts the surface ahead, the approach angle delta in the body x-z plane, and
// the optimal arm pose q*(delta) (paper section 3.1).
#include "bondline/core/arm_kinematics.hpp"

namespace bondline::contact {

struct ApproachGeometry {
  Vector3 inward = Vector3::UnitX();  // -normal: the direction the tool pushes
  double yaw = 0.0;                   // heading that puts the surface ahead
  double approach_angle = 0.0;        // delta: tool elevation in the body x-z plane
  Vector3 joints = Vector3::Zero();   // q*(delta)
  Vector3 end_effector_in_body = Vector3::Zero();
};

// A ceiling seen from straight below has no preferred heading: `fallback_yaw`
// is kept. q*(delta) costs milliseconds the first time for each delta: pass
// the agent's one ArmKinematics, whose cache the planning worker fills first.
ApproachGeometry approachGeometry(const ArmKinematics& kinematics, const Vector3& normal, double fallback_yaw);

}  // namespace bondline::contact
