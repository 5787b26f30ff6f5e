#include "bondline/agents/contact/force_controlled_motion.hpp"

#include <algorithm>
#include <cmath>

namespace bondline::contact {

ApproachGeometry approachGeometry(const ArmKinematics& kinematics, const Vector3& normal, double fallback_yaw) {
  ApproachGeometry geometry;
  geometry.inward = -normal.normalized();
  const double horizontal = geometry.inward.head<2>().norm();
  geometry.yaw = horizontal > 1e-3 ? std::atan2(geometry.inward.y(), geometry.inward.x()) : fallback_yaw;
  geometry.approach_angle = std::atan2(geometry.inward.z(), horizontal);
  geometry.joints = kinematics.optimalPose(geometry.approach_angle).joints;
  geometry.end_effector_in_body = kinematics.endEffectorInBody(geometry.joints).position;
  return geometry;
}

ForceControlledMotion::ForceControlledMotion(std::shared_ptr<const ArmKinematics> kinematics,
                                             const ContactParameters& parameters, double vehicle_mass,
                                             double gravity)
    : kinematics_(std::move(kinematics)),
      controller_(kinematics_->parameters(), parameters),
      schedule_(parameters.impedance.rate_hz),
      vehicle_mass_(vehicle_mass),
      tool_load_mass_(kinematics_->parameters().tool_mass + kinematics_->parameters().sensor.mass_kg),
      gravity_(gravity),
      compensate_payload_(parameters.payload_compensation) {}

void ForceControlledMotion::setGeometry(const ApproachGeometry& geometry) {
  geometry_ = geometry;
  controller_.setContactNormal(geometry_.inward);
}

Quaternion ForceControlledMotion::toolOrientation(const control::VehicleEstimate& estimate) const {
  return estimate.pose.orientation * ArmKinematics::endEffectorOrientationInBody(estimate.joint_positions);
}

Vector3 ForceControlledMotion::compensatedToolForce(const ForceTorqueSample& sample,
                                                   const control::VehicleEstimate& estimate) const {
  if (!compensate_payload_) return sample.force_tool;
  return compensatedToolForce(sample.force_tool, toolOrientation(estimate));
}

Vector3 ForceControlledMotion::compensatedToolForce(const Vector3& force_tool, const Quaternion& tool_orientation) const {
  // A tool load at rest reads its weight, held up: along the world's
  // vertical, at the tool's estimated orientation. Only the weight: the
  // body's acceleration (the IMU's) would take the load's inertia out too,
  // but at the touch the arm gives before the body does, and its samples
  // delayed the contact and biased the stiffness estimate by 11 % on a
  // 1e3 N/m wall.
  if (!compensate_payload_) return force_tool;
  const Vector3 load_world(0.0, 0.0, tool_load_mass_ * gravity_);
  return force_tool - tool_orientation.conjugate() * load_world;
}

Vector3 ForceControlledMotion::rawForceWorld(const Vector3& force_tool, const Quaternion& body_orientation,
                                             const Vector3& joints) const {
  const Quaternion tool = body_orientation * ArmKinematics::endEffectorOrientationInBody(joints);
  return tool * (compensatedToolForce(force_tool, tool) - controller_.sensorOffset());
}

void ForceControlledMotion::absorbForce(const ForceTorqueSample& sample, const control::VehicleEstimate& estimate) {
  ForceTorqueSample compensated = sample;
  compensated.force_tool = compensatedToolForce(sample, estimate);
  controller_.absorbForce(compensated, toolOrientation(estimate));
}

double ForceControlledMotion::rawNormalForce(const ForceTorqueSample& sample,
                                             const control::VehicleEstimate& estimate) const {
  return rawForceWorld(sample.force_tool, estimate.pose.orientation, estimate.joint_positions).dot(geometry_.inward);
}

double ForceControlledMotion::toolDepth(const control::VehicleEstimate& estimate) const {
  return kinematics_->endEffectorInWorld(estimate.pose, estimate.joint_positions).position.dot(geometry_.inward);
}

void ForceControlledMotion::resetForceControl() {
  controller_.resetForceControl();
  force_trim_ = 0.0;
  press_limited_ = false;
}

Vector3 ForceControlledMotion::bodyFor(const Vector3& end_effector) const {
  return end_effector - Quaternion(Eigen::AngleAxisd(geometry_.yaw, Vector3::UnitZ())) * geometry_.end_effector_in_body;
}

flight::FlightCommand ForceControlledMotion::update(double time_s, const Vector3& planned_end_effector,
                                                   const Vector3& force_reference, double beta,
                                                   const Quaternion& attitude, bool pressing, bool trim,
                                                   bool tracking) {
  planned_end_effector_ = planned_end_effector;
  double dt = 0.0;
  if (schedule_.due(time_s, dt)) {
    const auto output = controller_.update(planned_end_effector, force_reference, beta, bodyFor(planned_end_effector),
                                           geometry_.joints, attitude, dt);
    press_limited_ = output.ok() && output.value().press_limited;
    if (output.ok()) {
      // Force feed-forward (not in the paper): the vehicle's thrust provides the
      // reference force directly, so that neither the position loop's integrator
      // nor the arm's has to build it up slowly against a stiff surface. The
      // trim starts once the reference has stopped ramping: during the ramp the
      // error is the ramp itself, and integrating it only overshoots.
      const double reference = force_reference.norm();
      if (pressing && trim && reference > 0.0) {
        const ForceFeedForwardParameters& gains = controller_.parameters().feed_forward;
        const double error = reference - measuredNormalForce();
        force_trim_ = std::clamp(force_trim_ + gains.integral_gain * error * dt, -gains.trim_limit * reference,
                                 gains.trim_limit * reference);
      } else {
        force_trim_ = 0.0;
      }
      const Vector3 thrust_force = force_reference + (reference > 0.0 ? force_trim_ : 0.0) * geometry_.inward;
      last_command_.setpoint.translation =
          control::TranslationalSetpoint{output.value().uav_position, Vector3::Zero(), thrust_force / vehicle_mass_};
      last_command_.setpoint.yaw = geometry_.yaw;
      last_command_.joints = output.value().joints;
    }
  }
  last_command_.armed = true;
  last_command_.tracking = tracking;
  last_command_.contact_normal = pressing ? geometry_.inward : Vector3::Zero();
  return last_command_;
}

}  // namespace bondline::contact
