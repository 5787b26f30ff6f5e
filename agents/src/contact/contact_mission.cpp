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
constexpr double kHoldMeasurementDelay = 1.0;  // s after the force ramp before the hold counts as steady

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

ContactMission::ContactMission(const VehicleSetup& setup)
    : task_(*setup.contact),
      pad_position_(setup.start_position + Vector3(0.0, 0.0, setup.vehicle.airframe.landing_gear_height)),
      home_pose_(setup.vehicle.arm->home_pose),
      motion_(*setup.vehicle.arm, setup.controller.contact, setup.vehicle.totalMass()),
      outbound_(
          [&] {
            motion_.setGeometry(approachGeometry(*setup.vehicle.arm, setup.contact->normal, setup.start_yaw));
            // The outbound route ends where the contact face is at the standoff.
            RouteParameters route = setup.route;
            route.land = false;
            route.waypoints = {RouteWaypoint{motion_.bodyFor(task_.target + task_.standoff_m * task_.normal),
                                             motion_.geometry().yaw, 0.0}};
            return route;
          }(),
          pad_position_, setup.start_yaw, setup.start_delay_s) {
  standoff_end_effector_ = task_.target + task_.standoff_m * task_.normal;
  const double cruise_altitude = motion_.bodyFor(standoff_end_effector_).z();
  inbound_route_ = setup.route;
  inbound_route_.land = true;
  inbound_route_.waypoints = {
      RouteWaypoint{Vector3(pad_position_.x(), pad_position_.y(), std::max(cruise_altitude, pad_position_.z() + 1.0)),
                    setup.start_yaw, 0.0}};
}

ContactMission::Measuring ContactMission::measuring(double time_s) const {
  if (phase_ == ContactPhase::approach) return Measuring::approach;
  if (phase_ == ContactPhase::press && time_s - phase_start_s_ >= task_.force_ramp_s + kHoldMeasurementDelay) {
    return Measuring::hold;
  }
  return Measuring::nothing;
}

void ContactMission::absorbForce(const ForceTorqueSample& sample, const control::VehicleEstimate& estimate) {
  motion_.absorbForce(sample, estimate);
  const Measuring what = measuring(sample.time_s);
  // The touch's run of onset samples may outlast the approach: the filtered
  // force that ends it lags the raw one.
  const bool touching = !stiffness_.touched() && (what == Measuring::approach || phase_ == ContactPhase::press);
  if (!touching && what != Measuring::hold) return;
  const double force = motion_.rawNormalForce(sample, estimate);
  if (touching) stiffness_.addApproachForce(sample.time_s, force);
  if (what == Measuring::hold) stiffness_.addHoldForce(sample.time_s, force);
}

const char* ContactMission::phaseName() const {
  if (phase_ == ContactPhase::outbound) return flight::toString(outbound_.phase());
  if (phase_ == ContactPhase::inbound && inbound_) return flight::toString(inbound_->phase());
  return toString(phase_);
}

flight::RouteCommand ContactMission::forceControlled(double time_s, const Vector3& planned_end_effector,
                                                     bool tracking) {
  const bool pressing = phase_ == ContactPhase::press;
  const bool ramped = contact_time_s_ && time_s - *contact_time_s_ >= task_.force_ramp_s;
  return motion_.update(time_s, planned_end_effector, force_reference_, task_.beta, attitude_, pressing,
                        pressing && ramped, tracking);
}

flight::RouteCommand ContactMission::update(double time_s, const control::VehicleEstimate& estimate) {
  attitude_ = estimate.pose.orientation;
  // A depth sample per odometry sample, at the time it was measured: the
  // pose's noise dominates the tool point's, and sampling again at each encoder
  // update (twice as fast) would count each pose's noise twice.
  if (estimate.valid && (!last_pose_time_s_ || estimate.pose_time_s != *last_pose_time_s_)) {
    last_pose_time_s_ = estimate.pose_time_s;
    const Measuring what = measuring(time_s);
    if (what == Measuring::approach) stiffness_.addApproachDepth(estimate.pose_time_s, motion_.toolDepth(estimate));
    if (what == Measuring::hold) stiffness_.addHoldDepth(estimate.pose_time_s, motion_.toolDepth(estimate));
  }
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
                           : motion_.geometry().joints;
      if (outbound_.finished()) {
        enter(ContactPhase::settle);
        motion_.resetForceControl();
        force_reference_.setZero();
      }
      return command;
    }
    case ContactPhase::settle:
      if (elapsed >= task_.settle_s) {
        motion_.zeroForceSensor();
        motion_.resetForceControl();
        stiffness_.reset();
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
      const Vector3 inward = motion_.geometry().inward;
      const Vector3 planned = standoff_end_effector_ + travel * inward;
      if (motion_.measuredNormalForce() > task_.contact_threshold_n) {
        contact_time_s_ = time_s;
        // x_e must not lie short of the surface (the adaptation's gain scaling
        // would take the gap for a soft surface), and stepping the reference back
        // to the measured point pulls the tool off again: keep whichever of the
        // planned and the measured contact points lies deeper along the normal.
        const Vector3 measured =
            motion_.kinematics().endEffectorInWorld(estimate.pose, estimate.joint_positions).position;
        contact_point_ = (planned - measured).dot(inward) > 0.0 ? planned : measured;
        motion_.resetForceControl();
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
      force_reference_ = ramp * task_.force_n * motion_.geometry().inward;
      if (elapsed >= task_.hold_s) {
        contact_point_ = motion_.plannedEndEffector();
        enter(ContactPhase::retract);
      }
      return forceControlled(time_s, contact_point_, false);
    }
    case ContactPhase::retract: {
      const double release = task_.force_ramp_s > 0.0 ? std::max(0.0, 1.0 - elapsed / task_.force_ramp_s) : 0.0;
      force_reference_ = release * task_.force_n * motion_.geometry().inward;
      const double back = std::min(task_.retract_m, kRetractSpeedFactor * task_.approach_speed *
                                                        std::max(0.0, elapsed - task_.force_ramp_s));
      const Vector3 start = contact_time_s_ ? contact_point_ : motion_.plannedEndEffector();
      const Vector3 planned = start + back * task_.normal;
      if (back >= task_.retract_m && release <= 0.0) {
        inbound_.emplace(inbound_route_, pad_position_, motion_.geometry().yaw, 0.0);
        inbound_->startAirborne(time_s, motion_.bodyFor(planned), motion_.geometry().yaw);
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
