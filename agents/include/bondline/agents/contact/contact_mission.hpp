#pragma once
// The manipulator's contact task as a sequence on its own clock: take off, fly
// to a standoff in front of the target with the arm at the optimal pose q* for
// the approach angle, settle, zero the F/T sensor, approach along the normal
// under impedance control, detect contact from the filtered force, raise the
// force reference, hold it, retract, fly back and land.
#include <optional>
#include <string>

#include "bondline/agents/contact/force_controlled_motion.hpp"
#include "bondline/agents/contact/surface_stiffness_estimator.hpp"
#include "bondline/agents/control/flight_control_stack.hpp"
#include "bondline/agents/flight/route_follower.hpp"
#include "bondline/core/arm_kinematics.hpp"
#include "bondline/core/scenario_parameters.hpp"

namespace bondline::contact {

enum class ContactPhase { outbound, settle, approach, press, retract, inbound, landed, failed };
const char* toString(ContactPhase phase);

class ContactMission {
 public:
  ContactMission(const VehicleSetup& setup);

  flight::RouteCommand update(double time_s, const control::VehicleEstimate& estimate);
  void absorbForce(const ForceTorqueSample& sample, const control::VehicleEstimate& estimate);

  ContactPhase phase() const { return phase_; }
  const char* phaseName() const;
  bool finished() const { return phase_ == ContactPhase::landed || phase_ == ContactPhase::failed; }
  bool inContact() const { return phase_ == ContactPhase::press; }
  std::optional<double> contactTime() const { return contact_time_s_; }
  const Vector3& forceReference() const { return force_reference_; }
  const Vector3& measuredForce() const { return motion_.measuredForce(); }
  Vector3 kappa() const { return motion_.kappa(); }
  // The surface's stiffness as the agent measured it (SurfaceStiffnessEstimator):
  // empty before the touch and the first seconds of the hold; after the hold,
  // what its end window measured.
  std::optional<SurfaceStiffnessEstimate> stiffnessEstimate() const { return stiffness_.estimate(); }
  const ApproachGeometry& geometry() const { return motion_.geometry(); }
  const std::string& failure() const { return failure_; }

 private:
  flight::RouteCommand forceControlled(double time_s, const Vector3& planned_end_effector, bool tracking);
  // Approach, or the hold once the force reference has stopped ramping and settled a moment.
  enum class Measuring { nothing, approach, hold };
  Measuring measuring(double time_s) const;

  ContactTaskParameters task_;
  Vector3 pad_position_;
  Vector3 home_pose_;
  ForceControlledMotion motion_;
  flight::RouteFollower outbound_;
  std::optional<flight::RouteFollower> inbound_;
  RouteParameters inbound_route_;
  ContactPhase phase_ = ContactPhase::outbound;
  double phase_start_s_ = 0.0;
  std::optional<double> contact_time_s_;
  Vector3 standoff_end_effector_ = Vector3::Zero();
  Vector3 contact_point_ = Vector3::Zero();
  SurfaceStiffnessEstimator stiffness_;
  std::optional<double> last_pose_time_s_;  // a new odometry sample is a new depth sample
  Vector3 force_reference_ = Vector3::Zero();
  Quaternion attitude_ = Quaternion::Identity();
  std::string failure_;
};

}  // namespace bondline::contact
