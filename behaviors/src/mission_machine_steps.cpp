// What the mission's steps do: the goals they send, their deadlines, the
// preflight checks, the blob lock and the cure's bookkeeping.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "bondline/behaviors/sensor_mount_mission.hpp"
#include "mission_machine.hpp"

namespace bondline::behaviors::detail {
namespace {

std::string wholeSeconds(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.0f s", value);
  return text;
}

std::string tenthsOfSeconds(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f s", value);
  return text;
}

}  // namespace

MissionMachine::Role MissionMachine::roleOf(StateId step) const {
  const bool sprayer_step = step == spray_transit_ || step == spraying_ || step == spray_clear_;
  return sprayer_step ? Role::sprayer : Role::manipulator;
}

VehicleContext& MissionMachine::vehicleFor(Role role) {
  return role == Role::sprayer ? context_.sprayer : context_.manipulator;
}

bool MissionMachine::holdsOnPause(StateId step) const { return step == contact_ || step == hold_ || step == recover_; }

void MissionMachine::enterPhase(MissionPhase phase, const Event& cause) {
  if (cause.name == kResumeEvent) return;
  context_.phases.push_back(PhaseRecord{phase, engine_.now(), std::nullopt});
}

void MissionMachine::exitPhase(const Event& cause) {
  if (cause.name == kPauseEvent) return;
  if (!context_.phases.empty() && !context_.phases.back().end_s) context_.phases.back().end_s = engine_.now();
}

void MissionMachine::closeOpenRecords() {
  if (!context_.phases.empty() && !context_.phases.back().end_s) context_.phases.back().end_s = engine_.now();
  if (!context_.pauses.empty() && !context_.pauses.back().end_s) context_.pauses.back().end_s = engine_.now();
}

void MissionMachine::enterStep(StateId step, const Event& cause) {
  const bool resuming = cause.name == kResumeEvent;
  if (resuming && holdsOnPause(step)) {
    resumeHeldStep(step);
    return;
  }
  if (!resuming) context_.step_stage = 0;
  const double now = engine_.now();
  if (step == spraying_ && !resuming) {
    context_.spray_remaining_s.reset();
    if (!context_.results.spray_start_s) {
      context_.results.spray_start_s = now;
      context_.results.worklife_deadline_s = now + spec_.worklife_s;
      engine_.startTimer(kWorklifeExpired, now + spec_.worklife_s, engine_.root());
    }
  }
  if (step == search_) engine_.startTimer(kSearchTimeout, now + policy_.search_timeout_s, search_);
  if (step == lock_) {
    context_.lock_samples.clear();
    engine_.startTimer(kLockTimeout, now + policy_.lock_timeout_s, lock_);
    if (!resuming) {
      // The survey that found the blob keeps running; the detection that got
      // us here is the first sample.
      if (const auto* detection = cause.payloadAs<DetectionMessage>()) addLockSample(*detection);
      return;
    }
  }
  if (step == recover_) startRecoverDeadline();
  issueStepGoal(step);
}

// Resuming contact or cure: the skill ran on through the pause.
void MissionMachine::resumeHeldStep(StateId step) {
  const VehicleContext& manipulator = context_.manipulator;
  const GoalRecord& record = manipulator.goal;
  if (step == recover_) startRecoverDeadline();
  const bool ours = record.sent() && record.goal.goal_id == context_.step_goal_id;
  if (ours && record.live()) {
    startStepDeadline(step, record.goal);
    if (step == hold_) updateContactDebounce();
    return;
  }
  if (ours && (record.state == SkillState::succeeded || record.state == SkillState::failed)) {
    // It finished while paused: act on it now, as if it had just arrived.
    SkillStatus replay;
    replay.vehicle_id = manipulator.id;
    replay.goal_id = record.goal.goal_id;
    replay.kind = record.goal.kind;
    replay.state = *record.state;
    replay.remaining_s = record.remaining_s;
    replay.failure = record.failure;
    replay.reason = record.reason;
    engine_.dispatch(Event(kSkillStatusEvent, replay));
    return;
  }
  issueStepGoal(step);
}

void MissionMachine::issueStepGoal(StateId step) {
  VehicleContext& vehicle = vehicleFor(roleOf(step));
  // From the approach on, the manipulator works on the blob it locked, not on
  // the site the mission was given.
  const auto atBlob = [this](SkillGoal goal) {
    goal.target = blobPosition();
    goal.normal = blobNormal();
    return goal;
  };
  SkillGoal goal;
  if (step == spray_transit_ || step == detect_transit_) {
    if (context_.step_stage == 0 && vehicle.armed) context_.step_stage = 1;
    if (context_.step_stage == 0) {
      goal = goalFor(vehicle, SkillKind::take_off);
      goal.target = vehicle.home_hover.value_or(vehicle.position);
    } else {
      goal = goalFor(vehicle, SkillKind::go_to);
      goal.target = step == spray_transit_ ? sprayStandoff() : detectStandoff();
      goal.yaw = facingYaw();
    }
    // The manipulator's way out names the mission's sensor: on the pad the
    // crew mounts it and the agent takes it into its model; already flying,
    // the agent refuses the goal unless it carries that one.
    if (step == detect_transit_) goal.payload = spec_.sensor_type;
  } else if (step == spraying_) {
    goal = goalFor(vehicle, SkillKind::spray);
    goal.duration_s = context_.spray_remaining_s.value_or(spec_.spray_duration_s);
  } else if (step == spray_clear_) {
    goal = goalFor(vehicle, SkillKind::go_to);
    goal.target = clearPoint();
    goal.yaw = facingYaw();
  } else if (step == search_ || step == lock_) {
    goal = goalFor(vehicle, SkillKind::survey);
  } else if (step == approach_) {
    goal = atBlob(goalFor(vehicle, SkillKind::approach));
    goal.speed = spec_.hints.approach_speed_mps.value_or(0.0);
  } else if (step == contact_ || step == recover_) {
    goal = atBlob(goalFor(vehicle, SkillKind::contact));
  } else if (step == hold_) {
    goal = withBondCheck(atBlob(goalFor(vehicle, SkillKind::hold)));
    goal.duration_s = context_.cure.remaining_s;
  } else if (step == detach_) {
    goal = withBondCheck(atBlob(goalFor(vehicle, SkillKind::detach)));
  } else {
    return;
  }
  context_.step_goal_id = send(vehicle, goal);
  startStepDeadline(step, goal);
}

void MissionMachine::startStepDeadline(StateId step, const SkillGoal& goal) {
  std::optional<double> timeout;
  switch (goal.kind) {
    case SkillKind::take_off:
      timeout = policy_.take_off_timeout_s;
      break;
    case SkillKind::go_to:
      timeout = policy_.transit_timeout_s;
      break;
    case SkillKind::spray:
      timeout = goal.duration_s + policy_.spray_timeout_margin_s;
      break;
    case SkillKind::approach:
      timeout = policy_.approach_timeout_s;
      break;
    case SkillKind::detach:
      timeout = policy_.detach_timeout_s;
      break;
    // Recovering contact is bounded by the out-of-contact budget instead.
    case SkillKind::contact:
      if (step == contact_) timeout = policy_.contact_timeout_s;
      break;
    default:
      break;  // survey: the search timeout; hold: the cure deadline
  }
  if (timeout) {
    engine_.startTimer(kStepDeadline, engine_.now() + *timeout, step);
  } else {
    engine_.cancelTimer(kStepDeadline);
  }
}

void MissionMachine::pauseStep() {
  const StateId step = engine_.historyRecord(active_).value_or(preflight_);
  context_.pauses.push_back(PauseRecord{pathOf(step), engine_.now(), std::nullopt});
  if (step == preflight_ || holdsOnPause(step)) return;
  VehicleContext& vehicle = vehicleFor(roleOf(step));
  const GoalRecord& record = vehicle.goal;
  if (record.goal.goal_id != context_.step_goal_id || !record.live()) return;
  if (step == spraying_) {
    const bool reported = record.state == SkillState::running && record.remaining_s > 0.0;
    context_.spray_remaining_s = reported ? record.remaining_s : record.goal.duration_s;
  }
  sendCancel(vehicle);
}

void MissionMachine::advanceTransitStage(StateId step) {
  context_.step_stage = 1;
  issueStepGoal(step);
}

bool MissionMachine::stepStatusIs(const Event& event, SkillState state) const {
  const auto* status = event.payloadAs<SkillStatus>();
  return status != nullptr && status->goal_id == context_.step_goal_id && status->state == state;
}

MissionStatePath MissionMachine::lastStepPath() const {
  return pathOf(engine_.historyRecord(active_).value_or(engine_.activeLeaf()));
}

std::string MissionMachine::stepFailureReason(const Event& event) const {
  return stepFailureReason(event, lastStepPath());
}

std::string MissionMachine::stepFailureReason(const Event& event, const MissionStatePath& step) const {
  const auto* status = event.payloadAs<SkillStatus>();
  const char* what = status->state == SkillState::failed ? " failed" : " was cancelled by its agent";
  return step.text() + ": " + skillKindName(status->kind) + " on " + status->vehicle_id + what +
         (status->reason.empty() ? std::string() : ": " + status->reason);
}

PreflightVerdict MissionMachine::preflightVerdict() const {
  PreflightVerdict verdict;
  for (const VehicleContext* vehicle : {&context_.sprayer, &context_.manipulator}) {
    const bool fresh = vehicle->has_state && engine_.now() - vehicle->state_received_at_s <= policy_.state_freshness_s;
    if (!fresh) return verdict;  // pending
  }
  const auto fly = [this](const Vector3& from, const Vector3& to) {
    return (to - from).norm() / policy_.cruise_speed_mps;
  };
  const VehicleContext& sprayer = context_.sprayer;
  const VehicleContext& manipulator = context_.manipulator;
  const Vector3 sprayer_home = sprayer.home_hover.value_or(sprayer.position);
  const Vector3 manipulator_home = manipulator.home_hover.value_or(manipulator.position);
  const double sprayer_until_clear = (sprayer.armed ? 0.0 : policy_.take_off_estimate_s) +
                                     fly(sprayer.armed ? sprayer.position : sprayer_home, sprayStandoff()) +
                                     spec_.spray_duration_s + fly(sprayStandoff(), clearPoint());
  const double sprayer_need = sprayer_until_clear + fly(clearPoint(), sprayer_home) + policy_.land_estimate_s;
  const double manipulator_until_contact =
      (manipulator.armed ? 0.0 : policy_.take_off_estimate_s) +
      fly(manipulator.armed ? manipulator.position : manipulator_home, detectStandoff()) + policy_.search_estimate_s +
      policy_.approach_estimate_s + policy_.contact_estimate_s;
  // A manipulator already flying burns its battery while the sprayer works.
  const double manipulator_need = (manipulator.armed ? sprayer_until_clear : 0.0) + manipulator_until_contact +
                                  spec_.cure_s + policy_.detach_estimate_s + fly(detectStandoff(), manipulator_home) +
                                  policy_.land_estimate_s;
  const double worklife_need = spec_.spray_duration_s + fly(sprayStandoff(), clearPoint()) + manipulator_until_contact;
  const double factor = 1.0 + policy_.battery_margin;
  const std::string margin =
      " + " + std::to_string(static_cast<int>(std::lround(policy_.battery_margin * 100))) + " %)";
  verdict.kind = PreflightVerdict::Kind::fail;
  for (const auto& [vehicle, need, role] :
       {std::tuple{&sprayer, sprayer_need, "sprayer"}, std::tuple{&manipulator, manipulator_need, "manipulator"}}) {
    if (vehicle->remaining_flight_time_s < need * factor) {
      verdict.reason = std::string("preflight: ") + role + " " + vehicle->id + " has " +
                       wholeSeconds(vehicle->remaining_flight_time_s) + " of flight left, needs " +
                       wholeSeconds(need * factor) + " (estimate " + wholeSeconds(need) + margin;
      return verdict;
    }
  }
  if (worklife_need * factor > spec_.worklife_s) {
    verdict.reason = "preflight: worklife " + wholeSeconds(spec_.worklife_s) + " is shorter than the " +
                     wholeSeconds(worklife_need * factor) + " needed from spraying to contact (estimate " +
                     wholeSeconds(worklife_need) + margin;
    return verdict;
  }
  verdict.kind = PreflightVerdict::Kind::pass;
  return verdict;
}

bool MissionMachine::usableDetection(const Event& event) const {
  const auto* detection = event.payloadAs<DetectionMessage>();
  if (detection == nullptr || !detection->locked) return false;
  const double length = detection->normal.norm();
  if (length < 1e-6) return false;
  if ((detection->position - spec_.target).norm() > policy_.max_blob_offset_m) return false;
  const double cosine = std::clamp(detection->normal.dot(normal_) / length, -1.0, 1.0);
  return std::acos(cosine) <= policy_.max_blob_normal_error_rad;
}

void MissionMachine::addLockSample(const DetectionMessage& detection) {
  auto& samples = context_.lock_samples;
  samples.push_back(LockSample{detection.position, detection.normal.normalized(), detection.radius_m});
  Vector3 mean_position = Vector3::Zero();
  Vector3 mean_normal = Vector3::Zero();
  double mean_radius = 0.0;
  for (const LockSample& sample : samples) {
    mean_position += sample.position / static_cast<double>(samples.size());
    mean_normal += sample.normal;
    mean_radius += sample.radius_m / static_cast<double>(samples.size());
  }
  const bool agree = std::all_of(samples.begin(), samples.end(), [&](const LockSample& sample) {
    return (sample.position - mean_position).norm() <= policy_.lock_tolerance_m;
  });
  if (!agree) {
    // The estimate moved: start again from the newest detection.
    samples.erase(samples.begin(), samples.end() - 1);
    mean_position = samples.front().position;
    mean_normal = samples.front().normal;
    mean_radius = samples.front().radius_m;
  }
  if (static_cast<int>(samples.size()) < policy_.lock_detections) return;
  context_.results.blob_position = mean_position;
  context_.results.blob_normal = mean_normal.normalized();
  context_.results.blob_radius_m = mean_radius;
  engine_.dispatch(Event(kBlobLockedEvent));
}

void MissionMachine::markContactStart() {
  if (context_.results.contact_start_s) return;
  context_.results.contact_start_s = engine_.now();
  engine_.cancelTimer(kWorklifeExpired);
}

bool MissionMachine::accountResinWindow(const VehicleStateMessage& state) {
  const MissionPolicy::ResinWindow& resin = policy_.resin;
  const bool touched = context_.results.contact_start_s.has_value();
  // Off the surface because the cure was done (the agent's own detach): not an interruption.
  if (state.unattended && state.unattended->after_goal_id == context_.manipulator.goal.goal.goal_id) return false;
  // Paused in contact or the cure, the agent keeps pressing: the resin keeps curing.
  const std::optional<StateId> last_step = engine_.historyRecord(active_);
  const bool pressing_step = engine_.isActive(contact_) || engine_.isActive(cure_) ||
                             (engine_.isActive(paused_) && last_step && holdsOnPause(*last_step));
  if (!touched || !pressing_step || !std::isfinite(resin.max_interruption_s)) {
    context_.resin_window_sample_at_s.reset();
    return false;
  }
  const double now = engine_.now();
  const GoalRecord& goal = context_.manipulator.goal;
  const bool agent_counts = goal.goal.kind == SkillKind::hold && goal.live();
  if (context_.resin_window_sample_at_s && !agent_counts) {
    // A state stands for the time since the one before, up to four times the
    // freshness a state must have: a longer silence measures the link, not the press.
    const double since = std::min(now - *context_.resin_window_sample_at_s, 4.0 * policy_.state_freshness_s);
    const double pressing_n = std::abs(state.filtered_force_world.dot(normal_));
    if (!state.in_contact || pressing_n < resin.force_min_n || pressing_n > resin.force_max_n) {
      context_.resin_window_mission_s += std::max(0.0, since);
      sumResinWindow();
    }
  }
  context_.resin_window_sample_at_s = now;
  return context_.cure.outside_resin_window_s > resin.max_interruption_s;
}

void MissionMachine::sumResinWindow() {
  const GoalRecord& goal = context_.manipulator.goal;
  const double live_hold = goal.goal.kind == SkillKind::hold && goal.live() ? goal.outside_window_s : 0.0;
  context_.cure.outside_resin_window_agent_s = context_.resin_window_ended_holds_s + live_hold;
  context_.cure.outside_resin_window_s = context_.resin_window_mission_s + context_.cure.outside_resin_window_agent_s;
}

void MissionMachine::foldReplacedHold() {
  const GoalRecord& record = context_.manipulator.goal;
  if (record.goal.kind != SkillKind::hold || !record.live()) return;
  context_.resin_window_ended_holds_s += record.outside_window_s;
  context_.replaced_hold_goal_id = record.goal.goal_id;
  context_.replaced_hold_outside_s = record.outside_window_s;
}

bool MissionMachine::lateWordOfReplacedHold(const SkillStatus& status) {
  if (context_.replaced_hold_goal_id == 0 || status.goal_id != context_.replaced_hold_goal_id ||
      status.vehicle_id != context_.manipulator.id || !std::isfinite(status.outside_window_s)) {
    return false;
  }
  if (status.outside_window_s > context_.replaced_hold_outside_s) {
    context_.resin_window_ended_holds_s += status.outside_window_s - context_.replaced_hold_outside_s;
    context_.replaced_hold_outside_s = status.outside_window_s;
    sumResinWindow();
  }
  if (status.state != SkillState::accepted && status.state != SkillState::running) context_.replaced_hold_goal_id = 0;
  ++context_.ignored_messages;  // for the mission's steps it is a stale word, as before
  const bool spoiled = context_.results.contact_start_s && std::isfinite(policy_.resin.max_interruption_s) &&
                       context_.cure.outside_resin_window_s > policy_.resin.max_interruption_s;
  if (spoiled && !finished()) engine_.dispatch(Event(kResinSpoiledEvent));
  return true;
}

bool MissionMachine::takeBondFigures(const SkillStatus& status) {
  GoalRecord& record = context_.manipulator.goal;
  if (record.goal.kind == SkillKind::detach && status.face_overlap >= 0.0) {
    context_.results.release_face_overlap = status.face_overlap;
  }
  if (record.goal.kind != SkillKind::hold) return false;
  if (status.face_overlap >= 0.0) {
    context_.cure.min_face_overlap = std::min(context_.cure.min_face_overlap.value_or(1.0), status.face_overlap);
  }
  // A hold's figure only grows; the one at its end joins the ended holds'.
  record.outside_window_s = std::max(record.outside_window_s, status.outside_window_s);
  if (!record.live()) context_.resin_window_ended_holds_s += record.outside_window_s;
  sumResinWindow();
  return context_.results.contact_start_s && std::isfinite(policy_.resin.max_interruption_s) &&
         context_.cure.outside_resin_window_s > policy_.resin.max_interruption_s;
}

std::string MissionMachine::resinSpoiledReason() const {
  const MissionPolicy::ResinWindow& resin = policy_.resin;
  char text[320];
  std::snprintf(text, sizeof text,
                "cure: the wrist sensor read the pressing force outside the resin's %.1f-%.1f N (or the tool off the "
                "surface, or the glued face off the blob) for %.1f s since the first touch (%.1f s of it counted by "
                "the agent's hold), more than the %.1f s the resin allows: the bond is spoiled",
                resin.force_min_n, resin.force_max_n, context_.cure.outside_resin_window_s,
                context_.cure.outside_resin_window_agent_s, resin.max_interruption_s);
  return text;
}

void MissionMachine::markCureComplete() {
  context_.cure.remaining_s = 0.0;
  if (!context_.cure.end_s) context_.cure.end_s = engine_.now();
  engine_.cancelTimer(kCureDeadline);
}

bool MissionMachine::detachedUnattendedAfterHold(const Event& event) const {
  const auto* state = event.payloadAs<VehicleStateMessage>();
  const GoalRecord& hold = context_.manipulator.goal;
  return state->vehicle_id == spec_.manipulator_id && state->unattended && hold.sent() &&
         hold.goal.kind == SkillKind::hold && state->unattended->after_goal_id == hold.goal.goal_id &&
         state->unattended->after_kind == SkillKind::hold;
}

void MissionMachine::takeUnattendedAccount(const Event& event) {
  const UnattendedDetach& account = *event.payloadAs<VehicleStateMessage>()->unattended;
  // The cure ended when the agent's hold did, not when this state arrived.
  context_.cure.end_s = account.goal_end_s;
  markCureComplete();
  context_.reason = "the cure completed at t = " + tenthsOfSeconds(account.goal_end_s) +
                    "; no orchestrator came back, and the manipulator's agent detached on its own at t = " +
                    tenthsOfSeconds(account.start_s) + (account.released_payload ? ", leaving the sensor on the surface" : "");
}

void MissionMachine::restartCureDeadline() {
  const double deadline = context_.cure.start_s.value_or(engine_.now()) + spec_.cure_s + policy_.cure_margin_s +
                          context_.cure.out_of_contact_s;
  context_.cure.deadline_s = deadline;
  engine_.startTimer(kCureDeadline, deadline, engine_.root());
}

void MissionMachine::startRecoverDeadline() {
  const double lost_at = context_.contact_lost_at_s.value_or(engine_.now());
  const double budget = policy_.max_out_of_contact_s - context_.cure.out_of_contact_s;
  engine_.startTimer(kRecoverDeadline, lost_at + budget, recover_);
}

bool MissionMachine::retryable(const Event& event) const {
  if (!stepStatusIs(event, SkillState::failed)) return false;
  if (static_cast<int>(context_.results.retries.size()) >= policy_.contact_retries) return false;
  const SkillFailure failure = event.payloadAs<SkillStatus>()->failure;
  return failure == SkillFailure::no_contact || failure == SkillFailure::planning ||
         failure == SkillFailure::not_settled;
}

void MissionMachine::beginRetry(const Event& event) {
  // Mid-transition the step left is known by the skill that failed in it.
  const bool approach = event.payloadAs<SkillStatus>()->kind == SkillKind::approach;
  context_.results.retries.push_back(stepFailureReason(event, pathOf(approach ? approach_ : contact_)));
  context_.lock_samples.clear();
  context_.results.blob_position.reset();
  context_.results.blob_normal.reset();
  context_.results.blob_radius_m.reset();
}

void MissionMachine::beginRecovery() {
  // Without a state that showed the loss, the hold's failure dates it (it may
  // have come in during a pause).
  const double lost_at = context_.contact_lost_at_s.value_or(context_.manipulator.goal.last_status_at_s);
  context_.contact_lost_at_s = lost_at;
  ++context_.cure.contact_lost_count;
  // The agent's hold may have counted on after contact was gone: that time did
  // not cure, so it is owed back, from the last state that still reported
  // contact (the loss happened somewhere after it; erring long is harmless).
  const double owed_from = std::min(lost_at, context_.manipulator.last_in_contact_at_s.value_or(lost_at));
  if (context_.cure_status_at_s > owed_from) {
    context_.cure.remaining_s =
        std::min(spec_.cure_s, context_.cure.remaining_s + (context_.cure_status_at_s - owed_from));
  }
}

void MissionMachine::endRecovery() {
  const double lost_at = context_.contact_lost_at_s.value_or(engine_.now());
  context_.cure.out_of_contact_s += engine_.now() - lost_at;
  context_.contact_lost_at_s.reset();
  restartCureDeadline();
}

void MissionMachine::updateContactDebounce() {
  if (context_.manipulator.in_contact) {
    engine_.cancelTimer(kContactDebounce);
    context_.contact_lost_at_s.reset();
    return;
  }
  if (!context_.contact_lost_at_s) context_.contact_lost_at_s = engine_.now();
  if (!engine_.timerDeadline(kContactDebounce)) {
    engine_.startTimer(kContactDebounce, *context_.contact_lost_at_s + policy_.contact_debounce_s, hold_);
  }
}

bool MissionMachine::holdFailedForContactLoss(const Event& event) const {
  if (!stepStatusIs(event, SkillState::failed)) return false;
  return event.payloadAs<SkillStatus>()->failure == SkillFailure::contact_lost;
}

void MissionMachine::enterTerminal(MissionOutcome outcome) {
  context_.outcome = outcome;
  closeOpenRecords();
  engine_.cancelTimer(kWorklifeExpired);
  engine_.cancelTimer(kCureDeadline);
  const StateId last = engine_.historyRecord(active_).value_or(preflight_);
  const bool touching = last == hold_ || last == recover_ || last == detach_ ||
                        (last == contact_ && (context_.manipulator.in_contact || context_.results.contact_start_s));
  startReturn(context_.sprayer, false);
  startReturn(context_.manipulator, outcome != MissionOutcome::completed && touching);
}

Vector3 MissionMachine::sprayStandoff() const {
  return spec_.target + normal_ * spec_.hints.spray_standoff_m.value_or(policy_.spray_standoff_m);
}

Vector3 MissionMachine::clearPoint() const {
  const Vector3 standoff = sprayStandoff();
  Vector3 clear = standoff + normal_ * policy_.clear_distance_m;
  // A face that looks down sends the retreat toward the ground: stop above it.
  clear.z() = std::max(clear.z(), std::min(policy_.min_altitude_m, standoff.z()));
  return clear;
}

Vector3 MissionMachine::detectStandoff() const {
  return spec_.target + normal_ * spec_.hints.detect_standoff_m.value_or(policy_.detect_standoff_m);
}

double MissionMachine::facingYaw() const {
  // Face the surface; a face straight above or below leaves the yaw free.
  if (std::hypot(normal_.x(), normal_.y()) < 1e-6) return 0.0;
  return std::atan2(-normal_.y(), -normal_.x());
}

}  // namespace bondline::behaviors::detail
