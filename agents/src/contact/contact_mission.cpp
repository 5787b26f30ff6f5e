#include "bondline/agents/contact/contact_mission.hpp"

#include <algorithm>
#include <cmath>

namespace bondline::contact {
namespace {

constexpr double kApproachOvershoot = 0.15;   // m past the target before giving up
constexpr double kApproachTimeMargin = 5.0;   // s beyond the nominal approach time
constexpr double kRetractSpeedFactor = 2.0;   // retract this much faster than the approach
constexpr double kSlowApproachDistance = 0.05;  // m before the expected surface
constexpr double kSlowApproachFactor = 0.25;

}  // namespace

const char* toString(ContactPhase phase) {
  switch (phase) {
    case ContactPhase::outbound: return "outbound";
    case ContactPhase::settle: return "settle";
    case ContactPhase::approach: return "approach";
    case ContactPhase::press: return "contact";
    case ContactPhase::retract: return "retract";
    case ContactPhase::inbound: return "inbound";
    case ContactPhase::landed: return "landed";
    case ContactPhase::failed: return "failed";
  }
  return "unknown";
}

ApproachGeometry approachGeometry(const ArmParameters& arm, const Vector3& normal, double fallback_yaw) {
  ApproachGeometry geometry;
  geometry.inward = -normal.normalized();
  const double horizontal = geometry.inward.head<2>().norm();
  // A ceiling seen from straight below has no preferred heading: keep the given one.
  geometry.yaw = horizontal > 1e-3 ? std::atan2(geometry.inward.y(), geometry.inward.x()) : fallback_yaw;
  geometry.approach_angle = std::atan2(geometry.inward.z(), horizontal);
  const ArmKinematics kinematics(arm);
  geometry.joints = kinematics.optimalPose(geometry.approach_angle).joints;
  geometry.end_effector_in_body = kinematics.endEffectorInBody(geometry.joints).position;
  return geometry;
}

ContactMission::ContactMission(const VehicleSetup& setup)
    : task_(*setup.contact),
      kinematics_(*setup.vehicle.arm),
      pad_position_(setup.start_position + Vector3(0.0, 0.0, setup.vehicle.airframe.landing_gear_height)),
      geometry_(approachGeometry(*setup.vehicle.arm, setup.contact->normal, setup.start_yaw)),
      home_pose_(setup.vehicle.arm->home_pose),
      vehicle_mass_(setup.vehicle.totalMass()),
      controller_(*setup.vehicle.arm, setup.controller.contact),
      outbound_(
          [&] {
            // The outbound route ends where the contact face is at the standoff.
            RouteParameters route = setup.route;
            route.land = false;
            route.waypoints = {RouteWaypoint{bodyFor(task_.target + task_.standoff_m * task_.normal), geometry_.yaw, 0.0}};
            return route;
          }(),
          pad_position_, setup.start_yaw, setup.start_delay_s),
      force_schedule_(setup.controller.contact.impedance.rate_hz) {
  standoff_end_effector_ = task_.target + task_.standoff_m * task_.normal;
  controller_.setContactNormal(geometry_.inward);
  const double cruise_altitude = bodyFor(standoff_end_effector_).z();
  inbound_route_ = setup.route;
  inbound_route_.land = true;
  inbound_route_.waypoints = {
      RouteWaypoint{Vector3(pad_position_.x(), pad_position_.y(), std::max(cruise_altitude, pad_position_.z() + 1.0)),
                    setup.start_yaw, 0.0}};
}

void ContactMission::absorbForce(const ForceTorqueSample& sample, const control::VehicleEstimate& estimate) {
  const Quaternion tool = estimate.pose.orientation * kinematics_.endEffectorInBody(estimate.joint_positions).orientation;
  controller_.absorbForce(sample, tool);
}

Vector3 ContactMission::bodyFor(const Vector3& end_effector) const {
  return end_effector - Quaternion(Eigen::AngleAxisd(geometry_.yaw, Vector3::UnitZ())) * geometry_.end_effector_in_body;
}

const char* ContactMission::phaseName() const {
  if (phase_ == ContactPhase::outbound) return flight::toString(outbound_.phase());
  if (phase_ == ContactPhase::inbound && inbound_) return flight::toString(inbound_->phase());
  return toString(phase_);
}

flight::RouteCommand ContactMission::forceControlled(double time_s, const Vector3& planned_end_effector,
                                                     bool tracking) {
  planned_end_effector_ = planned_end_effector;
  double dt = 0.0;
  if (force_schedule_.due(time_s, dt)) {
    const auto output = controller_.update(planned_end_effector, force_reference_, task_.beta,
                                           bodyFor(planned_end_effector), geometry_.joints,
                                           attitude_, dt);
    if (output.ok()) {
      // Force feed-forward (not in the paper): the vehicle's thrust provides the
      // reference force directly, so that neither the position loop's integrator
      // nor the arm's has to build it up slowly against a stiff surface.
      const double reference = force_reference_.norm();
      // The trim starts once the reference has stopped ramping: during the ramp
      // the error is the ramp itself, and integrating it only overshoots.
      const bool ramped = contact_time_s_ && time_s - *contact_time_s_ >= task_.force_ramp_s;
      if (phase_ == ContactPhase::press && reference > 0.0 && ramped) {
        const ForceFeedForwardParameters& gains = controller_.parameters().feed_forward;
        const double error = reference - controller_.measuredForce().dot(geometry_.inward);
        force_trim_ = std::clamp(force_trim_ + gains.integral_gain * error * dt, -gains.trim_limit * task_.force_n,
                                 gains.trim_limit * task_.force_n);
      } else {
        force_trim_ = 0.0;
      }
      const Vector3 thrust_force = force_reference_ + (reference > 0.0 ? force_trim_ : 0.0) * geometry_.inward;
      last_force_command_.setpoint.translation = control::TranslationalSetpoint{
          output.output.uav_position, Vector3::Zero(), thrust_force / vehicle_mass_};
      last_force_command_.setpoint.yaw = geometry_.yaw;
      last_force_command_.joints = output.output.joints;
    }
  }
  last_force_command_.armed = true;
  last_force_command_.tracking = tracking;
  last_force_command_.contact_normal = phase_ == ContactPhase::press ? geometry_.inward : Vector3::Zero();
  return last_force_command_;
}

flight::RouteCommand ContactMission::update(double time_s, const control::VehicleEstimate& estimate) {
  attitude_ = estimate.pose.orientation;
  const double elapsed = time_s - phase_start_s_;
  const auto enter = [&](ContactPhase next) {
    phase_ = next;
    phase_start_s_ = time_s;
  };
  switch (phase_) {
    case ContactPhase::outbound: {
      flight::RouteCommand command = outbound_.update(time_s, estimate);
      // The arm unfolds to q* once airborne, and stays home on the ground.
      command.joints = outbound_.phase() == flight::RoutePhase::waiting ||
                               outbound_.phase() == flight::RoutePhase::takeoff
                           ? home_pose_
                           : geometry_.joints;
      if (outbound_.finished()) {
        enter(ContactPhase::settle);
        controller_.resetForceControl();
        force_reference_.setZero();
      }
      return command;
    }
    case ContactPhase::settle:
      if (elapsed >= task_.settle_s) {
        controller_.zeroForceSensor();
        controller_.resetForceControl();
        enter(ContactPhase::approach);
      }
      return forceControlled(time_s, standoff_end_effector_, true);
    case ContactPhase::approach: {
      // Full speed until the last few centimetres before the expected surface,
      // then a quarter of it: the impact of a stiff tool scales with speed, and
      // at small force references it would bounce the tool off.
      const double fast_distance = std::max(0.0, task_.standoff_m - kSlowApproachDistance);
      const double fast_time = fast_distance / task_.approach_speed;
      const double travel = std::min(
          elapsed < fast_time ? task_.approach_speed * elapsed
                              : fast_distance + kSlowApproachFactor * task_.approach_speed * (elapsed - fast_time),
          task_.standoff_m + kApproachOvershoot);
      const Vector3 planned = standoff_end_effector_ + travel * geometry_.inward;
      if (controller_.measuredForce().dot(geometry_.inward) > task_.contact_threshold_n) {
        contact_time_s_ = time_s;
        // x_e must not lie short of the surface (the adaptation's gain scaling
        // would take the gap for a soft surface), and stepping the reference back
        // to the measured point pulls the tool off again: keep whichever of the
        // planned and the measured contact points lies deeper along the normal.
        const Vector3 measured = kinematics_.endEffectorInWorld(estimate.pose, estimate.joint_positions).position;
        contact_point_ = (planned - measured).dot(geometry_.inward) > 0.0 ? planned : measured;
        controller_.resetForceControl();
        enter(ContactPhase::press);
        return forceControlled(time_s, contact_point_, false);
      }
      if (travel >= task_.standoff_m + kApproachOvershoot &&
          elapsed > fast_time + (kSlowApproachDistance + kApproachOvershoot) / (kSlowApproachFactor * task_.approach_speed) +
                        kApproachTimeMargin) {
        failure_ = "no contact within " + std::to_string(task_.standoff_m + kApproachOvershoot) + " m of approach";
        enter(ContactPhase::retract);
      }
      return forceControlled(time_s, planned, true);
    }
    case ContactPhase::press: {
      const double ramp = task_.force_ramp_s > 0.0 ? std::min(1.0, elapsed / task_.force_ramp_s) : 1.0;
      force_reference_ = ramp * task_.force_n * geometry_.inward;
      if (elapsed >= task_.hold_s) {
        contact_point_ = planned_end_effector_;
        enter(ContactPhase::retract);
      }
      return forceControlled(time_s, contact_point_, false);
    }
    case ContactPhase::retract: {
      const double release = task_.force_ramp_s > 0.0 ? std::max(0.0, 1.0 - elapsed / task_.force_ramp_s) : 0.0;
      force_reference_ = release * task_.force_n * geometry_.inward;
      const double back = std::min(task_.retract_m, kRetractSpeedFactor * task_.approach_speed *
                                                        std::max(0.0, elapsed - task_.force_ramp_s));
      const Vector3 start = contact_time_s_ ? contact_point_ : planned_end_effector_;
      const Vector3 planned = start + back * task_.normal;
      if (back >= task_.retract_m && release <= 0.0) {
        inbound_.emplace(inbound_route_, pad_position_, geometry_.yaw, 0.0);
        inbound_->startAirborne(time_s, bodyFor(planned), geometry_.yaw);
        enter(ContactPhase::inbound);
      }
      return forceControlled(time_s, planned, true);
    }
    case ContactPhase::inbound: {
      flight::RouteCommand command = inbound_->update(time_s, estimate);
      command.joints = home_pose_;
      if (inbound_->finished()) enter(failure_.empty() ? ContactPhase::landed : ContactPhase::failed);
      return command;
    }
    case ContactPhase::landed:
    case ContactPhase::failed:
      break;
  }
  flight::RouteCommand idle;
  idle.joints = home_pose_;
  return idle;
}

}  // namespace bondline::contact
