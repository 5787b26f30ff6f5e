#pragma once
// The end-effector moved to a planned point under adaptive impedance control,
// at the impedance rate: the contact controller's UAV and arm setpoints, the
// reference force as a thrust feed-forward, and an integral trim of the force
// error once the reference has stopped ramping. The contact, hold and detach
// skills hand one instance on, so the filters and the adaptation survive from
// one skill to the next.
#include <memory>
#include <optional>

#include "bondline/agents/contact/approach_geometry.hpp"
#include "bondline/agents/contact/contact_controller.hpp"
#include "bondline/agents/control/flight_control_stack.hpp"
#include "bondline/agents/flight/flight_command.hpp"
#include "bondline/core/arm_kinematics.hpp"
#include "bondline/agents/control/controller_parameters.hpp"

namespace bondline::contact {

class ForceControlledMotion {
 public:
  // The kinematics is the agent's one instance (its q* cache is shared with
  // the planning worker).
  // `gravity`: the world's, for the wrist sensor's payload compensation.
  ForceControlledMotion(std::shared_ptr<const ArmKinematics> kinematics, const ContactParameters& parameters,
                        double vehicle_mass, double gravity);

  void setGeometry(const ApproachGeometry& geometry);
  // The vehicle's mass changed (a sensor released): the force reference's
  // thrust feed-forward is a force, handed to the stack as force / mass.
  void setVehicleMass(double mass) { vehicle_mass_ = mass; }
  double vehicleMass() const { return vehicle_mass_; }
  // What the wrist sensor carries (the rod and the sensor on it; the rod
  // alone once released), kg. With control.contact.payload_compensation its
  // weight, along the world's vertical at the tool's estimated orientation,
  // is taken out of every reading, so the zero holds only the sensor's bias
  // and a tool that turns after the zero (the vehicle tilts to press, the arm
  // moves to the face) does not turn a heavy sensor's weight into a false
  // contact. Without it the zero at the standoff holds the weight as it was.
  void setToolLoadMass(double mass) { tool_load_mass_ = mass; }
  double toolLoadMass() const { return tool_load_mass_; }
  // The reading less the tool load's weight at this estimate (tool frame, N);
  // the reading as it is without payload compensation.
  Vector3 compensatedToolForce(const ForceTorqueSample& sample, const control::VehicleEstimate& estimate) const;
  // One reading unfiltered, compensated as above, less the sensor offset, in
  // the world frame (N), at the body attitude and joints it was read with.
  Vector3 rawForceWorld(const Vector3& force_tool, const Quaternion& body_orientation, const Vector3& joints) const;
  const ApproachGeometry& geometry() const { return geometry_; }
  void absorbForce(const ForceTorqueSample& sample, const control::VehicleEstimate& estimate);
  // The tool's orientation in the world as the agent estimates it (attitude and arm kinematics).
  Quaternion toolOrientation(const control::VehicleEstimate& estimate) const;
  void zeroForceSensor() { controller_.zeroForceSensor(); }
  void restartForceFiltering() { controller_.restartForceFiltering(); }
  bool forceFilterWarm() const { return controller_.forceFilterWarm(); }
  // A new contact: impedance and adaptation state forgotten, trim cleared.
  void resetForceControl();

  // `pressing`: the tool is on the surface (the position loop's integral then
  // holds along the normal); `trim`: the force reference is steady, so the
  // force error may be integrated into the thrust.
  flight::FlightCommand update(double time_s, const Vector3& planned_end_effector, const Vector3& force_reference,
                              double beta, const Quaternion& attitude, bool pressing, bool trim, bool tracking);

  // The body position that puts the end-effector at `end_effector` under hover
  // at the geometry's yaw and joints.
  Vector3 bodyFor(const Vector3& end_effector) const;
  const Vector3& measuredForce() const { return controller_.measuredForce(); }
  double measuredNormalForce() const { return controller_.measuredForce().dot(geometry_.inward); }
  // The last command was held at the press depth limit (ContactParameters).
  bool pressLimited() const { return press_limited_; }
  double maxPressDepth() const { return controller_.parameters().max_press_depth_m; }
  Vector3 kappa() const { return controller_.kappa(); }
  // One F/T sample unfiltered, less the sensor offset, along the inward normal (N):
  // for measurements that must line up in time with the pose, which the
  // filter chain's ~80 ms lag would not.
  double rawNormalForce(const ForceTorqueSample& sample, const control::VehicleEstimate& estimate) const;
  // The tool point's position along the inward normal (m) as the agent estimates it.
  double toolDepth(const control::VehicleEstimate& estimate) const;
  const Vector3& plannedEndEffector() const { return planned_end_effector_; }
  const ArmKinematics& kinematics() const { return *kinematics_; }

 private:
  Vector3 compensatedToolForce(const Vector3& force_tool, const Quaternion& tool_orientation) const;

  std::shared_ptr<const ArmKinematics> kinematics_;
  control::ContactController controller_;
  control::LoopSchedule schedule_;
  double vehicle_mass_;
  double tool_load_mass_;
  double gravity_;
  ApproachGeometry geometry_;
  Vector3 planned_end_effector_ = Vector3::Zero();
  flight::FlightCommand last_command_;
  double force_trim_ = 0.0;  // N along the inward normal, added to the thrust feed-forward
  bool press_limited_ = false;
  bool compensate_payload_;  // ContactParameters::payload_compensation
};

}  // namespace bondline::contact
