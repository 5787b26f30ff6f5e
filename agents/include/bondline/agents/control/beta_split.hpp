#pragma once
// The motion distribution of eqs. (3)-(4): an end-effector displacement dP goes
// beta to the UAV position reference and (1 - beta) to the arm through inverse
// kinematics, at the fixed approach angle. The arm works in its base frame L0
// (body x-z plane), so a sideways component always goes to the UAV. Whatever the
// arm cannot do without coming within `limit_margin` of a joint limit also goes
// to the UAV, so the arm never saturates and the end-effector still moves by dP.
// The split uses the hover assumption: the body frame is the yawed world frame.
#include "bondline/agents/control/control_status.hpp"
#include "bondline/core/arm_kinematics.hpp"

namespace bondline::control {

struct BetaSplitOutput {
  Vector3 uav_position = Vector3::Zero();  // world
  Vector3 joints = Vector3::Zero();
  bool arm_limited = false;  // part of the arm's share was handed to the UAV
};

class BetaSplit {
 public:
  BetaSplit(const ArmParameters& arm, double limit_margin);
  StepResult<BetaSplitOutput> update(const Vector3& planned_uav_position, double yaw, const Vector3& planned_joints,
                                     const Vector3& displacement_world, double beta) const;
  const ArmKinematics& kinematics() const { return kinematics_; }

 private:
  ArmKinematics kinematics_;  // with the limits pulled in by the margin
};

}  // namespace bondline::control
