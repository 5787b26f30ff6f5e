#pragma once
// Force control of the end-effector in contact (paper section 4.2): the F/T
// measurement chain, the adaptive impedance filter per axis (eqs. 10-17),
// and the beta split of the resulting end-effector correction between the UAV
// and the arm (eqs. 3-4). Runs at the impedance rate; force samples are fed at
// the sensor's rate.
//
// The paper filters per world axis. We filter per axis of the contact frame
// (x along the inward normal, y and z in the surface): on an inclined surface
// world axes mix the pressing direction with the sliding ones, so each world
// axis keeps adapting to a small error that friction, not stiffness, causes,
// and the tool creeps along the surface. On a wall facing -x both are the same.
#include "bondline/agents/control/beta_split.hpp"
#include "bondline/agents/control/force_measurement_chain.hpp"
#include "bondline/agents/control/impedance_filter.hpp"
#include "bondline/agents/control/stiffness_adaptation.hpp"
#include "bondline/agents/contact/contact_parameters.hpp"
#include "bondline/core/vehicle_hardware.hpp"

namespace bondline::control {

struct ContactControlOutput {
  Vector3 uav_position = Vector3::Zero();     // world position setpoint of the body
  Vector3 joints = Vector3::Zero();           // arm joint setpoint
  Vector3 commanded_end_effector = Vector3::Zero();  // x_c, world
  bool arm_limited = false;
  // The commanded point was held at max_press_depth_m past the planned one.
  bool press_limited = false;
};

class ContactController {
 public:
  ContactController(const ArmParameters& arm, const ContactParameters& parameters);

  // Every F/T sample, at the sensor rate, with the tool's orientation in the
  // world as the agent estimates it (attitude and arm kinematics): the sensor
  // itself knows only its own frame.
  void absorbForce(const ForceTorqueSample& sample, const Quaternion& tool_orientation);
  // Removes the sensor's own reading (tool weight, offset) before contact. The
  // measured force reads zero at once, not only from the next F/T sample on: a
  // contact check in between would otherwise see the tool's weight (on a surface
  // seen from below, most of it lies along the normal) and take it for contact.
  void zeroForceSensor();
  // The filter chain forgets its history (the offset is kept) and starts
  // again with the next sample: after an idle stretch, whose stale history
  // and long first interval would otherwise run through the filters.
  void restartForceFiltering();
  bool forceFilterWarm() const { return force_chain_.warm(); }
  // The surface's inward normal (the direction the tool pushes); default +x.
  void setContactNormal(const Vector3& inward);
  // Forget impedance and adaptation state (a new contact).
  void resetForceControl();

  // planned_end_effector is x_e of eq. (16): the trajectory's end-effector point;
  // planned_uav_position and planned_joints put it there under hover. The
  // estimated attitude corrects the arm's approach angle for the body's pitch:
  // pressing needs the vehicle tilted, and the tool must stay on the normal.
  Result<ContactControlOutput, ControlCode> update(const Vector3& planned_end_effector, const Vector3& force_reference,
                                                   double beta, const Vector3& planned_uav_position,
                                                   const Vector3& planned_joints, const Quaternion& attitude, double dt);

  const Vector3& measuredForce() const { return measured_force_world_; }
  // The sensor's offset that zeroForceSensor took (tool frame, N): raw readings less this read zero then.
  const Vector3& sensorOffset() const { return force_chain_.offset(); }
  // kappa per contact-frame axis: x is the normal (m/N).
  Vector3 kappa() const;
  const ContactParameters& parameters() const { return parameters_; }

 private:
  ContactParameters parameters_;
  ForceMeasurementChain force_chain_;
  ImpedanceFilter impedance_;
  StiffnessAdaptation adaptation_;
  BetaSplit split_;
  Vector3 measured_force_world_ = Vector3::Zero();
  Quaternion contact_frame_ = Quaternion::Identity();  // contact frame to world
  double last_force_time_s_ = -1.0;
};

}  // namespace bondline::control
