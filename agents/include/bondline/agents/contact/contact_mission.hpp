#pragma once
// The manipulator's contact task as a sequence on its own clock: take off, fly
// to a standoff in front of the target with the arm at the optimal pose q* for
// the approach angle, settle, zero the F/T sensor, approach along the normal
// under impedance control, detect contact from the filtered force, raise the
// force reference, hold it, retract, fly back and land.
#include <optional>
#include <string>

#include "bondline/agents/contact/contact_controller.hpp"
#include "bondline/agents/control/flight_control_stack.hpp"
#include "bondline/agents/flight/route_follower.hpp"
#include "bondline/core/arm_kinematics.hpp"
#include "bondline/core/scenario_parameters.hpp"

namespace bondline::contact {

enum class ContactPhase { outbound, settle, approach, press, retract, inbound, landed, failed };
const char* toString(ContactPhase phase);

// The approach geometry fixed by the target's normal.
struct ApproachGeometry {
  Vector3 inward = Vector3::UnitX();  // -normal: the direction the tool pushes
  double yaw = 0.0;                   // heading that puts the surface ahead
  double approach_angle = 0.0;        // delta: tool elevation in the body x-z plane
  Vector3 joints = Vector3::Zero();   // q*(delta)
  Vector3 end_effector_in_body = Vector3::Zero();
};
ApproachGeometry approachGeometry(const ArmParameters& arm, const Vector3& normal, double fallback_yaw);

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
  const Vector3& measuredForce() const { return controller_.measuredForce(); }
  Vector3 kappa() const { return controller_.kappa(); }
  const ApproachGeometry& geometry() const { return geometry_; }
  const std::string& failure() const { return failure_; }

 private:
  Vector3 bodyFor(const Vector3& end_effector) const;
  flight::RouteCommand forceControlled(double time_s, const Vector3& planned_end_effector, bool tracking);

  ContactTaskParameters task_;
  ArmKinematics kinematics_;
  Vector3 pad_position_;
  ApproachGeometry geometry_;
  Vector3 home_pose_;
  double vehicle_mass_;
  control::ContactController controller_;
  flight::RouteFollower outbound_;
  std::optional<flight::RouteFollower> inbound_;
  RouteParameters inbound_route_;
  control::LoopSchedule force_schedule_;
  ContactPhase phase_ = ContactPhase::outbound;
  double phase_start_s_ = 0.0;
  std::optional<double> contact_time_s_;
  Vector3 standoff_end_effector_ = Vector3::Zero();
  Vector3 contact_point_ = Vector3::Zero();
  Vector3 planned_end_effector_ = Vector3::Zero();
  Vector3 force_reference_ = Vector3::Zero();
  flight::RouteCommand last_force_command_;
  Quaternion attitude_ = Quaternion::Identity();
  double force_trim_ = 0.0;  // N along the inward normal, added to the thrust feed-forward
  std::string failure_;
};

}  // namespace bondline::contact
