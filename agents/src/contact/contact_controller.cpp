#include "bondline/agents/contact/contact_controller.hpp"

#include <cmath>

namespace bondline::control {
namespace {

constexpr double kArmLimitMargin = 0.15;  // rad kept between any joint and its limit in contact

}  // namespace

ContactController::ContactController(const ArmParameters& arm, const ContactParameters& parameters)
    : parameters_(parameters),
      force_chain_(parameters.force_filter),
      impedance_(parameters.impedance),
      adaptation_(parameters.adaptation, parameters.impedance),
      split_(arm, kArmLimitMargin) {}

void ContactController::absorbForce(const ForceTorqueSample& sample, const Quaternion& tool_orientation) {
  const double dt = last_force_time_s_ < 0.0 ? 0.0 : sample.time_s - last_force_time_s_;
  last_force_time_s_ = sample.time_s;
  if (dt <= 0.0) return;
  const auto filtered = force_chain_.update(sample.force_tool, tool_orientation, dt);
  if (filtered.ok()) measured_force_world_ = filtered.value().world;
}

void ContactController::zeroForceSensor() {
  if (force_chain_.zero()) measured_force_world_ = force_chain_.latest().world;
}

void ContactController::restartForceFiltering() {
  force_chain_.reset();
  last_force_time_s_ = -1.0;
}

void ContactController::setContactNormal(const Vector3& inward) {
  if (!inward.allFinite() || inward.norm() < 1e-9) return;
  contact_frame_ = Quaternion::FromTwoVectors(Vector3::UnitX(), inward.normalized());
}

Vector3 ContactController::kappa() const {
  // Along the contact frame's axes; in the world only the normal one means much.
  return adaptation_.kappa();
}

void ContactController::resetForceControl() {
  impedance_.reset();
  adaptation_.reset();
}

Result<ContactControlOutput, ControlCode> ContactController::update(const Vector3& planned_end_effector,
                                                                    const Vector3& force_reference, double beta,
                                                                    const Vector3& planned_uav_position,
                                                                    const Vector3& planned_joints, const Quaternion& attitude,
                                                                    double dt) {
  // Impedance and adaptation run per axis of the contact frame (see the header):
  // rotate in, filter, rotate the commanded point back out.
  const Quaternion to_contact = contact_frame_.conjugate();
  const Vector3 planned_contact = to_contact * planned_end_effector;
  const Vector3 reference_contact = to_contact * force_reference;
  const Vector3 measured_contact = to_contact * measured_force_world_;
  const auto reference = adaptation_.update(planned_contact, reference_contact, measured_contact, dt);
  if (!reference.ok()) return reference.status();
  // The adaptation's gain scaling protects the loop along the pressing axis.
  // Axes without a force reference keep the plain impedance of eq. (10): there
  // the tool is held by friction and the loop sees the vehicle's compliance,
  // and scaling them down would let the vehicle lean its weight on the surface.
  Vector3 error_gain = Vector3::Ones();
  for (int axis = 0; axis < 3; ++axis) {
    if (adaptation_.active(axis)) error_gain[axis] = adaptation_.gainScale()[axis];
  }
  const auto command = impedance_.update(reference.value(), reference_contact, measured_contact, dt, error_gain);
  if (!command.ok()) return command.status();
  Vector3 commanded = contact_frame_ * command.value();
  const Vector3 inward = contact_frame_ * Vector3::UnitX();
  const double past_planned = (commanded - planned_end_effector).dot(inward);
  const bool press_limited = past_planned > parameters_.max_press_depth_m;
  if (press_limited) commanded -= (past_planned - parameters_.max_press_depth_m) * inward;
  const auto split = split_.update(planned_uav_position, attitude, planned_joints,
                                   ArmKinematics::approachAngle(planned_joints), commanded - planned_end_effector, beta);
  if (!split.ok()) return split.status();
  ContactControlOutput output;
  output.uav_position = split.value().uav_position;
  output.joints = split.value().joints;
  output.commanded_end_effector = commanded;
  output.arm_limited = split.value().arm_limited;
  output.press_limited = press_limited;
  return output;
}

}  // namespace bondline::control
