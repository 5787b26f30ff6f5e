#include "bondline/agents/skills/contact_skills.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace bondline::skills {
namespace {

// The force ramp ends, then the hold needs a moment before it counts as steady.
constexpr double kSteadyHoldDelay_s = 1.0;

// The press has been held at its depth limit (ContactParameters::max_press_depth_m)
// with the force short of the reference for `patience_s`: the surface is not
// where the contact point says. `since_s` keeps when that began (-1: not now).
bool pressRunAway(const ContactSession& session, double now_s, double force_n, double tolerance, double patience_s,
                  double& since_s) {
  const bool short_of_force = session.motion.measuredNormalForce() < (1.0 - tolerance) * force_n;
  if (!session.motion.pressLimited() || !short_of_force) {
    since_s = -1.0;
    return false;
  }
  if (since_s < 0.0) since_s = now_s;
  return now_s - since_s >= patience_s;
}

std::string pressRunAwayReason(const ContactSession& session, double force_n) {
  char text[200];
  std::snprintf(text, sizeof text,
                "pressed %.2f m past the contact point without reaching %.1f N (%.1f N measured): the surface is not "
                "where the contact was made",
                session.motion.maxPressDepth(), force_n,
                session.motion.measuredNormalForce());
  return text;
}

std::string percent(double fraction) { return std::to_string(static_cast<int>(std::lround(100.0 * fraction))) + " %"; }

}  // namespace

BondCheck BondCheck::fromGoal(const SkillGoal& goal) {
  BondCheck check;
  check.window_min_n = goal.window_min_n;
  check.window_max_n = goal.window_max_n;
  if (goal.blob_radius_m > 0.0) {
    check.blob = contact::LockedBlob{goal.target, goal.normal.normalized(), goal.blob_radius_m};
    check.required_overlap = goal.required_overlap;
  }
  return check;
}

double BondCheck::faceOverlap(const ContactSession& session, const control::VehicleEstimate& estimate) const {
  if (!blob) return -1.0;
  const ArmKinematics& kinematics = session.motion.kinematics();
  const SensorPayload& sensor = kinematics.parameters().sensor;
  const contact::GluedFace face{kinematics.endEffectorInWorld(estimate.pose, estimate.joint_positions),
                                sensor.faceWidthY(), sensor.faceWidthZ()};
  return contact::faceOverlapWithBlob(face, *blob);
}

void ContactSession::absorbForce(const ForceTorqueSample& sample, const control::VehicleEstimate& estimate) {
  motion.absorbForce(sample, estimate);
  const bool onset = !stiffness.touched() && window != StiffnessWindow::none;
  if (!onset && window != StiffnessWindow::steady_hold) return;
  const double force = motion.rawNormalForce(sample, estimate);
  if (onset) stiffness.addApproachForce(sample.time_s, force);
  if (window == StiffnessWindow::steady_hold) stiffness.addHoldForce(sample.time_s, force);
}

void ContactSession::absorbPose(const control::VehicleEstimate& estimate) {
  // One depth sample per odometry sample, at the time it was measured: the
  // pose's noise dominates the tool point's, and sampling again at each
  // encoder update (twice as fast) would count each pose's noise twice.
  if (!estimate.valid || (last_pose_time_s_ && estimate.pose_time_s == *last_pose_time_s_)) return;
  last_pose_time_s_ = estimate.pose_time_s;
  if (window == StiffnessWindow::approach) stiffness.addApproachDepth(estimate.pose_time_s, motion.toolDepth(estimate));
  if (window == StiffnessWindow::steady_hold) stiffness.addHoldDepth(estimate.pose_time_s, motion.toolDepth(estimate));
}

SkillTick forceControlledTick(ContactSession& session, const SkillInputs& inputs, const Vector3& planned,
                              double force_n, double beta, bool pressing, bool trim, bool tracking) {
  session.force_n = force_n;
  SkillTick tick;
  tick.command = session.motion.update(inputs.time_s, planned, force_n * session.motion.geometry().inward, beta,
                                       inputs.estimate.pose.orientation, pressing, trim, tracking);
  return tick;
}

ContactSkill::ContactSkill(ContactSession& session, const Vector3& target, const Vector3& normal, double force_n,
                           const ContactSkillParameters& parameters)
    : session_(session), target_(target), normal_(normal.normalized()), force_n_(force_n), parameters_(parameters) {}

SkillTick ContactSkill::update(const SkillInputs& inputs) {
  const double now = inputs.time_s;
  if (!stage_start_s_) {
    const double yaw = eulerFromQuaternion(inputs.estimate.pose.orientation).yaw;
    session_.motion.setGeometry(contact::approachGeometry(session_.motion.kinematics(), normal_, yaw));
    session_.sought = true;
    session_.motion.resetForceControl();
    session_.established = false;
    session_.contact_time_s.reset();
    standoff_ = target_ + parameters_.standoff_m * normal_;
    stage_start_s_ = now;
  }
  const double elapsed = now - *stage_start_s_;
  const Vector3 inward = session_.motion.geometry().inward;
  const auto enter = [&](Stage next) {
    stage_ = next;
    stage_start_s_ = now;
  };
  switch (stage_) {
    case Stage::settle:
      session_.window = StiffnessWindow::none;
      report(0.1 * std::min(1.0, elapsed / parameters_.settle_s));
      // A contact straight after a flight skill starts the filters afresh:
      // the zero waits for their windows to fill (tens of milliseconds).
      if (elapsed >= parameters_.settle_s && session_.motion.forceFilterWarm()) {
        // Hovering still at the standoff, the sensor reads only the tool's
        // weight and its own offset: that is the zero.
        session_.motion.zeroForceSensor();
        session_.motion.resetForceControl();
        session_.stiffness.reset();
        session_.window = StiffnessWindow::approach;
        enter(Stage::approach);
      }
      return forceControlledTick(session_, inputs, standoff_, 0.0, parameters_.beta, false, false, true);
    case Stage::approach: {
      // Full speed until the last centimetres before the expected surface, then
      // slower: the impact of a stiff tool scales with speed.
      const double fast_distance = std::max(0.0, parameters_.standoff_m - parameters_.slow_distance_m);
      const double fast_time = fast_distance / parameters_.approach_speed;
      const double slow_speed = parameters_.slow_factor * parameters_.approach_speed;
      const double limit = parameters_.standoff_m + parameters_.overshoot_m;
      const double travel =
          std::min(elapsed < fast_time ? parameters_.approach_speed * elapsed
                                       : fast_distance + slow_speed * (elapsed - fast_time),
                   limit);
      report(0.1 + 0.6 * std::min(1.0, travel / parameters_.standoff_m));
      const Vector3 planned = standoff_ + travel * inward;
      if (session_.motion.measuredNormalForce() > parameters_.contact_threshold_n) {
        // x_e must not lie short of the surface: keep whichever of the planned
        // and the measured contact points lies deeper along the normal.
        const Vector3 measured =
            session_.motion.kinematics().endEffectorInWorld(inputs.estimate.pose, inputs.estimate.joint_positions).position;
        session_.contact_point = (planned - measured).dot(inward) > 0.0 ? planned : measured;
        session_.established = true;
        session_.contact_time_s = now;
        session_.motion.resetForceControl();
        session_.window = StiffnessWindow::pressing;
        enter(Stage::press);
        return forceControlledTick(session_, inputs, session_.contact_point, 0.0, parameters_.beta, true, false, false);
      }
      const double give_up = fast_time + (limit - fast_distance) / slow_speed + 5.0;
      if (elapsed > give_up) {
        session_.window = StiffnessWindow::none;
        fail(SkillFailure::no_contact, "no contact within " + std::to_string(limit) + " m of the standoff");
      }
      return forceControlledTick(session_, inputs, planned, 0.0, parameters_.beta, false, false, true);
    }
    case Stage::press: {
      const double ramp = parameters_.force_ramp_s > 0.0 ? std::min(1.0, elapsed / parameters_.force_ramp_s) : 1.0;
      const bool ramped = ramp >= 1.0;
      session_.window = elapsed >= parameters_.force_ramp_s + kSteadyHoldDelay_s ? StiffnessWindow::steady_hold
                                                                                 : StiffnessWindow::pressing;
      const double error = std::abs(session_.motion.measuredNormalForce() - force_n_);
      if (ramped && error <= parameters_.force_tolerance * force_n_) {
        if (within_since_s_ < 0.0) within_since_s_ = now;
        if (now - within_since_s_ >= parameters_.force_settled_s) succeed();
      } else if (phase() == SkillPhase::running) {
        within_since_s_ = -1.0;
      }
      if (phase() == SkillPhase::running &&
          pressRunAway(session_, now, ramp * force_n_, parameters_.force_tolerance, parameters_.contact_lost_s,
                       limited_since_s_)) {
        session_.established = false;
        session_.window = StiffnessWindow::none;
        fail(SkillFailure::no_contact, pressRunAwayReason(session_, ramp * force_n_));
      }
      if (phase() == SkillPhase::running) report(0.7 + 0.3 * ramp * 0.9);
      return forceControlledTick(session_, inputs, session_.contact_point, ramp * force_n_, parameters_.beta, true,
                                 ramped, false);
    }
  }
  return {};
}

HoldSkill::HoldSkill(ContactSession& session, double force_n, double duration_s,
                     const ContactSkillParameters& parameters, BondCheck check)
    : session_(session), force_n_(force_n), duration_s_(duration_s), parameters_(parameters),
      check_(std::move(check)) {}

SkillTick HoldSkill::update(const SkillInputs& inputs) {
  const double now = inputs.time_s;
  if (!session_.established) {
    fail(SkillFailure::not_in_contact, "no contact to hold: run the contact skill first");
    return forceControlledTick(session_, inputs, session_.motion.plannedEndEffector(), 0.0, parameters_.beta, false,
                               false, true);
  }
  if (!start_s_) {
    start_s_ = now;
    last_s_ = now;
  }
  session_.window = StiffnessWindow::steady_hold;
  const double elapsed = now - *start_s_;
  const double dt = now - last_s_;
  last_s_ = now;
  // A new force reference moves there at the ramp rate, not as a step.
  const double previous = session_.force_n;
  const double ramp_rate = parameters_.force_ramp_s > 0.0 ? std::max(force_n_, previous) / parameters_.force_ramp_s
                                                          : 1e9;
  const double force = previous < force_n_ ? std::min(force_n_, previous + ramp_rate * dt)
                                           : std::max(force_n_, previous - ramp_rate * dt);
  if (phase() == SkillPhase::running) {
    // The resin's window at the tick rate: each tick stands for the time
    // since the one before, judged by what the agent reads now. The glue is
    // pressed along the glued face's own normal, the tool axis (the agent's
    // attitude and encoders): a tool that wobbles or tips on the face presses
    // less along it than along the surface's normal, so both must lie inside.
    const double pressing_n = session_.motion.measuredNormalForce();
    const Vector3 tool_axis = session_.motion.toolOrientation(inputs.estimate) * Vector3::UnitX();
    const double along_tool_n = session_.motion.measuredForce().dot(tool_axis);
    const auto outside = [this](double force) { return force < check_.window_min_n || force > check_.window_max_n; };
    const double overlap = check_.faceOverlap(session_, inputs.estimate);
    const bool force_outside = check_.hasWindow() && (outside(pressing_n) || outside(along_tool_n));
    const bool off_blob = check_.blob && overlap < check_.required_overlap;
    if (force_outside || off_blob) outside_window_s_ += std::max(0.0, dt);
    reportBond(outside_window_s_, overlap);
    if (session_.motion.measuredNormalForce() < parameters_.contact_threshold_n) {
      if (below_since_s_ < 0.0) below_since_s_ = now;
      if (now - below_since_s_ >= parameters_.contact_lost_s) {
        session_.established = false;
        session_.window = StiffnessWindow::none;
        fail(SkillFailure::contact_lost, "contact lost: normal force below " + std::to_string(parameters_.contact_threshold_n) + " N for " +
             std::to_string(parameters_.contact_lost_s) + " s");
      }
    } else {
      below_since_s_ = -1.0;
    }
    if (phase() == SkillPhase::running &&
        pressRunAway(session_, now, force, parameters_.force_tolerance, parameters_.contact_lost_s, limited_since_s_)) {
      session_.established = false;
      session_.window = StiffnessWindow::none;
      fail(SkillFailure::contact_lost, "contact lost: " + pressRunAwayReason(session_, force));
    }
    report(duration_s_ > 0.0 ? std::min(1.0, elapsed / duration_s_) : 1.0, std::max(0.0, duration_s_ - elapsed));
    if (elapsed >= duration_s_ && phase() == SkillPhase::running) succeed();
  }
  return forceControlledTick(session_, inputs, session_.contact_point, force, parameters_.beta, session_.established,
                             std::abs(force - force_n_) < 1e-9, false);
}

DetachSkill::DetachSkill(ContactSession& session, bool release, const ContactSkillParameters& parameters,
                         BondCheck check)
    : session_(session), release_(release), parameters_(parameters), check_(std::move(check)) {}

SkillTick DetachSkill::update(const SkillInputs& inputs) {
  const double now = inputs.time_s;
  session_.window = StiffnessWindow::none;
  if (!start_s_) {
    start_s_ = now;
    start_force_n_ = session_.force_n;
    start_point_ = session_.established ? session_.contact_point : session_.motion.plannedEndEffector();
    // Let go only where the face is on the resin: off it, a release leaves a
    // sensor that falls; kept, it comes home and the mission says why.
    const double overlap = check_.faceOverlap(session_, inputs.estimate);
    reportBond(0.0, overlap);
    if (release_ && check_.blob && overlap < check_.required_overlap) {
      release_ = false;
      char text[200];
      std::snprintf(text, sizeof text, "%.1f mm from its centre",
                    1e3 * contact::inPlaneOffset(session_.motion.kinematics()
                                                     .endEffectorInWorld(inputs.estimate.pose,
                                                                         inputs.estimate.joint_positions)
                                                     .position,
                                                 *check_.blob));
      kept_because_ = "the glued face is " + percent(overlap) + " over the blob (radius " +
                      std::to_string(static_cast<int>(std::lround(1e3 * check_.blob->radius_m))) + " mm, face " +
                      text + "), a bond needs " + percent(check_.required_overlap) +
                      ": not released, the sensor kept";
    }
  }
  const double elapsed = now - *start_s_;
  const double ramp_s = parameters_.force_ramp_s;
  const double release_fraction = ramp_s > 0.0 ? std::max(0.0, 1.0 - elapsed / ramp_s) : 0.0;
  const double retract_speed = 2.0 * parameters_.approach_speed;
  // The grip lets go first, while the sensor is still pressed onto the
  // surface: lowering the force first lets the impedance back the tool off,
  // and the sensor would be released centimetres short of the wall. Let go
  // of, it is a box on the surface that the bare rod must not hit: the rod
  // backs off along the normal at once while the force ramps down (the
  // agent's joint servos drop the press they held at the same moment), so a
  // sideways load the cure left on the arm cannot whip the rod across the
  // sensor's back and into the surface. Kept (a pressing test), the sensor
  // eases off first and then backs off with the tool.
  const double wait_s = release_ ? 0.0 : ramp_s;
  const double back = std::min(parameters_.retract_m, retract_speed * std::max(0.0, elapsed - wait_s));
  const Vector3 outward = -session_.motion.geometry().inward;
  const bool released = release_;
  if (release_fraction <= 0.0) session_.established = false;
  report(std::min(0.99, (elapsed / std::max(wait_s + parameters_.retract_m / retract_speed, 1e-6))));
  if (back >= parameters_.retract_m) {
    if (kept_because_) {
      fail(SkillFailure::off_resin, *kept_because_);
    } else {
      succeed();
    }
  }
  SkillTick tick = forceControlledTick(session_, inputs, start_point_ + back * outward,
                                       release_fraction * start_force_n_, parameters_.beta,
                                       release_fraction > 0.0, false, back > 0.0);
  tick.release_payload = released;
  return tick;
}

}  // namespace bondline::skills
