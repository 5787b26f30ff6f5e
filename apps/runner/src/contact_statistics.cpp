#include "contact_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pressing_force.hpp"

namespace bondline::runner {
namespace {

constexpr int kAveragingSteps = 10;         // 10 ms at 1 kHz: the force statistics smooth this much
constexpr double kSettlingBand = 0.05;      // settled when within 5 % of the reference for good
constexpr double kStatisticsDelay = 3.0;    // s after contact before the hold statistics start
constexpr double kLossDebounce = 0.02;      // s without touching that count as a lost contact
// Settling and overshoot read the force averaged over 100 ms, as a force
// controller's bandwidth sees it: the millisecond impact spike of a stiff tool
// meeting concrete is not an overshoot of the force loop.
constexpr std::size_t kResponseBuckets = 10;
constexpr double kEffectiveStiffnessWindow = 5.0;  // s: the agent's estimator averages the same end of the hold

// A point of the element's face that the tool pushes on (outward normal most
// against `inward`): the target is given to 0.1 mm in the scenarios, and a
// stiff surface's depth is tens of micrometres.
Vector3 undeformedSurfacePoint(const BridgeElement& element, const Vector3& inward) {
  int best_axis = 0;
  double best_alignment = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    const double alignment = (element.orientation * Vector3::Unit(axis)).dot(inward);
    if (std::abs(alignment) > std::abs(best_alignment)) {
      best_axis = axis;
      best_alignment = alignment;
    }
  }
  // The face's outward normal points against the push: -sign(alignment) along that axis.
  const double side = best_alignment > 0.0 ? -1.0 : 1.0;
  return element.center + element.orientation * (side * 0.5 * element.size[best_axis] * Vector3::Unit(best_axis));
}

}  // namespace

ContactStatistics::ContactStatistics(const VehicleSetup& setup, const WorldParameters& world)
    : task_(*setup.contact),
      world_(world),
      tool_weight_n_(toolWeightNewtons(*setup.vehicle.arm, world.gravity)),
      inward_(-setup.contact->normal.normalized()),
      face_half_width_y_(0.5 * setup.vehicle.arm->sensor.faceWidthY()),
      face_half_width_z_(0.5 * setup.vehicle.arm->sensor.faceWidthZ()),
      hold_force_(kAveragingSteps) {}

void ContactStatistics::observe(double time_s, const sim::VehicleTruth& truth, const skills::SkillAgent& agent) {
  const skills::SkillExecutor& executor = agent.executor();
  const skills::ContactSession& session = *executor.contactSession();
  if (!hold_start_s_ && session.contact_time_s) hold_start_s_ = *session.contact_time_s;
  // From the agent's contact detection to the detach.
  const SkillKind skill = executor.activeKind();
  const bool pressing_phase = session.established && (skill == SkillKind::contact || skill == SkillKind::hold);
  if (hold_start_s_ && !pressing_phase && !hold_end_s_) hold_end_s_ = time_s;
  if (truth.tool_in_contact && !first_touch_s_) first_touch_s_ = time_s;
  // The arm's pose as the approach along the normal begins: q* held at the
  // standoff, before the touch and its transient move the joints.
  if (!joints_before_touch_ && session.window == skills::StiffnessWindow::approach) {
    joints_before_touch_ = truth.joint_positions;
  }
  if (truth.tool_contact_element >= 0 && truth.tool_contact_element != touched_element_ &&
      static_cast<std::size_t>(truth.tool_contact_element) < world_.bridge.size()) {
    touched_element_ = truth.tool_contact_element;
    surface_point_ = undeformedSurfacePoint(world_.bridge[static_cast<std::size_t>(touched_element_)], inward_);
  }
  if (!first_touch_s_ || hold_end_s_) return;

  const double pressing = pressingForce(truth, tool_weight_n_).dot(inward_);
  window_sum_ += pressing;
  if (++window_count_ == kAveragingSteps) {
    samples_.push_back(Sample{time_s, window_sum_ / kAveragingSteps});
    window_sum_ = 0.0;
    window_count_ = 0;
  }
  // The hold's force figures: the 10 ms mean at every step, whatever the
  // millisecond of the first touch (see MovingMeanStatistics).
  hold_force_.add(pressing, hold_start_s_ && time_s >= *hold_start_s_ + kStatisticsDelay);
  if (!hold_start_s_) return;
  if (!body_at_contact_) body_at_contact_ = truth.pose.position;
  // kappa as the hold leaves it: the retract ramps the reference down (sigma
  // divides by it) and walks x_e off the surface, which says nothing about it.
  hold_kappa_ = session.motion.kappa().x();  // the contact frame's x is the inward normal
  // Contact losses during the hold, debounced.
  if (truth.tool_in_contact) {
    touching_ = true;
    counted_loss_ = false;
  } else {
    if (touching_) lost_since_s_ = time_s;
    touching_ = false;
    if (!counted_loss_ && time_s - lost_since_s_ >= kLossDebounce) {
      ++contact_lost_count_;
      counted_loss_ = true;
    }
  }
  if (time_s >= *hold_start_s_ + kStatisticsDelay) {
    min_orientation_dot_ = std::min(min_orientation_dot_, (truth.contact_face.orientation * Vector3::UnitX()).dot(inward_));
    face_sum_ += truth.contact_face.position;
    body_travel_sum_ += (truth.pose.position - *body_at_contact_).dot(inward_);
    // Joints 1-2 only: joint 3 turns the tool back against the vehicle's tilt whatever beta is.
    const Vector3 reference = joints_before_touch_.value_or(truth.joint_positions);
    joint_travel_sum_ += (truth.joint_positions - reference).head<2>().norm();
    ++face_count_;
  }
  if (pressing_phase && skill == SkillKind::hold && surface_point_ &&
      executor.activeRemainingSeconds() <= kEffectiveStiffnessWindow) {
    end_force_sum_ += pressing;
    end_depth_sum_ += pressedDepth(truth.contact_face);
    ++end_count_;
  }
}

double ContactStatistics::pressedDepth(const Pose& face) const {
  // The mean depth of the face's corners that are in the surface: a face
  // tilted by a few milliradians rests on an edge, and 20 mm of face then
  // differ by more than a stiff surface's whole depth. (ODE shares the
  // stiffness among the contact points, so the force goes with this mean.)
  double sum = 0.0;
  int count = 0;
  for (const double along_y : {-1.0, 1.0}) {
    for (const double along_z : {-1.0, 1.0}) {
      const Vector3 corner = face.position + face.orientation * Vector3(0.0, along_y * face_half_width_y_,
                                                                        along_z * face_half_width_z_);
      const double depth = (corner - *surface_point_).dot(inward_);
      if (depth > 0.0) {
        sum += depth;
        ++count;
      }
    }
  }
  return count > 0 ? sum / count : 0.0;
}

ContactReport ContactStatistics::finish(const skills::SkillAgent& agent, const std::string& failure) const {
  ContactReport report;
  report.force_ref_n = task_.force_n;
  report.contact_made = hold_start_s_.has_value();
  if (!report.contact_made) {
    report.failure = failure.empty() ? "no contact" : failure;
    return report;
  }
  const double hold_end = hold_end_s_.value_or(samples_.empty() ? *hold_start_s_ : samples_.back().time_s);
  report.contact_time_s = *hold_start_s_;
  report.hold_s = hold_end - *hold_start_s_;
  const double reference = task_.force_n;
  // Settling: the last time the (100 ms) force was outside the band, from the first touch.
  double last_outside = *first_touch_s_;
  double peak = -std::numeric_limits<double>::infinity();
  std::vector<double> response(samples_.size());
  double running = 0.0;
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    running += samples_[i].force_n;
    if (i >= kResponseBuckets) running -= samples_[i - kResponseBuckets].force_n;
    response[i] = running / static_cast<double>(kResponseBuckets);  // no force before the first touch
  }
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    const Sample& sample = samples_[i];
    if (sample.time_s <= hold_end && std::abs(response[i] - reference) > kSettlingBand * reference) {
      last_outside = sample.time_s;
    }
  }
  report.settling_time_s = last_outside - *first_touch_s_;
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    if (samples_[i].time_s <= last_outside + 1.0) peak = std::max(peak, response[i]);
  }
  report.overshoot_pct = std::max(0.0, (peak - reference) / reference * 100.0);
  if (const MovingMeanSummary hold = hold_force_.summary(); hold.count > 0) {
    report.force_mean_n = hold.mean;
    report.force_mean_error_pct = std::abs(hold.mean - reference) / reference * 100.0;
    report.force_std_n = hold.std;
    report.force_min_n = hold.min;
    report.force_max_n = hold.max;
  }
  report.contact_lost_count = contact_lost_count_;
  report.orientation_dot = face_count_ > 0 ? min_orientation_dot_ : 0.0;
  if (face_count_ > 0) {
    // The contact point is where the face meets the undeformed surface: the
    // face's pressed-in depth along the normal (force / stiffness) is not a
    // placement error.
    const Vector3 offset = face_sum_ / face_count_ - task_.target;
    report.contact_point_error_m = (offset - offset.dot(inward_) * inward_).norm();
    report.uav_normal_travel_m = body_travel_sum_ / face_count_;
    report.arm_joint_travel_rad = joint_travel_sum_ / face_count_;
  }
  if (touched_element_ >= 0 && static_cast<std::size_t>(touched_element_) < world_.bridge.size()) {
    report.stiffness_true_n_per_m = world_.bridge[static_cast<std::size_t>(touched_element_)].material.stiffness;
    report.surface = world_.bridge[static_cast<std::size_t>(touched_element_)].name;
  }
  report.kappa_m_per_n = hold_kappa_;
  report.stiffness_effective_n_per_m =
      end_count_ > 0 && end_depth_sum_ > 0.0 ? end_force_sum_ / end_depth_sum_ : std::numeric_limits<double>::infinity();
  const double unknown = std::numeric_limits<double>::infinity();
  report.stiffness_estimate_n_per_m = report.stiffness_lower_bound_n_per_m = report.stiffness_upper_bound_n_per_m =
      report.compliance_m_per_n = report.compliance_std_m_per_n = report.pressed_depth_m =
          report.pressed_depth_std_m = unknown;
  if (const auto stiffness = agent.executor().contactSession()->stiffness.estimate()) {
    report.stiffness_estimate_n_per_m = stiffness->stiffness_n_per_m;
    report.stiffness_estimate_kind = stiffness->resolved ? "estimate" : "lower_bound";
    report.stiffness_lower_bound_n_per_m = stiffness->lower_bound_n_per_m;
    report.stiffness_upper_bound_n_per_m = stiffness->upper_bound_n_per_m;
    report.stiffness_settled = stiffness->settled;
    report.compliance_m_per_n = stiffness->compliance_m_per_n;
    report.compliance_std_m_per_n = stiffness->compliance_std_m_per_n;
    report.pressed_depth_m = stiffness->travel_m;
    report.pressed_depth_std_m = stiffness->travel_std_m;
  }
  report.failure = failure;
  return report;
}

}  // namespace bondline::runner
