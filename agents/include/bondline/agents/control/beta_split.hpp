#pragma once
// The motion distribution of eqs. (3)-(4): an end-effector displacement dP goes
// beta to the UAV position reference and (1 - beta) to the arm through inverse
// kinematics at the approach angle. The arm works in its base frame L0 (body
// x-z plane), so a sideways component always goes to the UAV, and whatever the
// arm cannot do without coming within `limit_margin` of a joint limit goes to
// the UAV too: the arm never saturates and the end-effector still moves by dP.
// The arm also stays elbow-up and bent (joint 2 >= 0.3 rad): a straight arm is
// singular and can do nothing along its own axis.
//
// With the vehicle's attitude given, the split is made in the body frame as it
// really is, not under the hover assumption: pressing on a wall needs the
// vehicle tilted, which turns the arm's base. The arm then corrects the
// approach angle for the tilt, and the UAV reference absorbs the tip's
// displacement the arm cannot. Positions use the UAV's reference, never its
// measured position, so the correction does not feed the UAV's own tracking
// error back into its reference.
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

  // planned_*: the UAV reference and joints that put the end-effector at its
  // planned point; approach_angle: the tool's wanted elevation in the world,
  // in the vertical plane of the heading; attitude: the vehicle's estimate.
  Result<BetaSplitOutput, ControlCode> update(const Vector3& planned_uav_position, const Quaternion& attitude,
                                              const Vector3& planned_joints, double approach_angle,
                                              const Vector3& displacement_world, double beta) const;
  // Under the hover assumption: a level vehicle at heading `yaw`, approach angle of the planned joints.
  Result<BetaSplitOutput, ControlCode> update(const Vector3& planned_uav_position, double yaw, const Vector3& planned_joints,
                                              const Vector3& displacement_world, double beta) const;
  const ArmKinematics& kinematics() const { return kinematics_; }

 private:
  ArmKinematics kinematics_;  // with the limits pulled in by the margin
};

}  // namespace bondline::control
