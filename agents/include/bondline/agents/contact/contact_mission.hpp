#pragma once
// The manipulator's contact task as a sequence on its own clock: take off, fly
// to a standoff in front of the target with the arm at the optimal pose q* for
// the approach angle, settle, zero the F/T sensor, approach along the normal
// under impedance control, detect contact from the filtered force, raise the
// force reference, hold it, retract, fly back and land.
#include <optional>
#include <string>

#include "bondline/agents/contact/force_controlled_motion.hpp"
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
  // The surface's compliance along the normal as the force loop has found it
  // (m/N): the secant from the measured touch (estimated tool point, filtered
  // force at contact detection) to x_r = x_e + kappa_eq f_r, kappa_eq the
  // kappa that puts the force right without the thrust trim
  // (ForceControlledMotion::equivalentNormalKappa): (x_r - x_touch) . n /
  // (f_r - f_touch). x_e itself lies a position-loop lag (~1.5 cm) beyond the
  // touch (see update), which kappa alone absorbs. Empty before contact or
  // while f_r <= f_touch.
  std::optional<double> contactCompliance() const;
  const ApproachGeometry& geometry() const { return motion_.geometry(); }
  const std::string& failure() const { return failure_; }

 private:
  flight::RouteCommand forceControlled(double time_s, const Vector3& planned_end_effector, bool tracking);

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
  Vector3 touch_point_ = Vector3::Zero();  // estimated tool point at contact detection
  double touch_force_n_ = 0.0;             // filtered normal force then
  Vector3 force_reference_ = Vector3::Zero();
  Quaternion attitude_ = Quaternion::Identity();
  std::string failure_;
};

}  // namespace bondline::contact
