#include "bondline/agents/skills/skill_executor.hpp"

#include <cmath>

#include "bondline/core/logging.hpp"

#include "bondline/agents/skills/approach_skill.hpp"
#include "bondline/agents/skills/flight_skills.hpp"
#include "bondline/agents/skills/spray_skill.hpp"
#include "bondline/agents/skills/survey_skill.hpp"

namespace bondline::skills {
namespace {

bool finite(const Vector3& vector) { return vector.allFinite(); }

// The resin's window (hold) and the locked blob (hold, detach): SkillGoal.
std::optional<std::string> validateBondCheck(const SkillGoal& goal) {
  const auto figure = [](double value) { return std::to_string(value); };
  if (!std::isfinite(goal.window_min_n) || !std::isfinite(goal.window_max_n) || !std::isfinite(goal.blob_radius_m) ||
      !std::isfinite(goal.required_overlap)) {
    return "window_min_n, window_max_n, blob_radius_m and required_overlap: must be finite";
  }
  const bool windowed = goal.window_min_n != 0.0 || goal.window_max_n != 0.0;
  if (windowed && goal.kind != SkillKind::hold) return "window_min_n, window_max_n: only for hold";
  if (windowed && !(goal.window_min_n >= 0.0 && goal.window_max_n > goal.window_min_n)) {
    return "window_min_n, window_max_n: need 0 <= min < max, got " + figure(goal.window_min_n) + " and " +
           figure(goal.window_max_n);
  }
  const bool blob = goal.blob_radius_m != 0.0 || goal.required_overlap != 0.0;
  if (blob && goal.kind != SkillKind::hold && goal.kind != SkillKind::detach) {
    return "blob_radius_m, required_overlap: only for hold and detach";
  }
  if (blob && !(goal.blob_radius_m > 0.0)) return "blob_radius_m: must be > 0, got " + figure(goal.blob_radius_m);
  if (blob && !(goal.required_overlap > 0.0 && goal.required_overlap <= 1.0)) {
    return "required_overlap: must be in (0, 1], got " + figure(goal.required_overlap);
  }
  return std::nullopt;
}

}  // namespace

SkillExecutor::SkillExecutor(const VehicleParameters& vehicle, const ControllerParameters& controller, double gravity,
                             const SkillParameters& parameters, const VehicleSimulationFactory* copies,
                             ComputeWorker& planner)
    : vehicle_(vehicle), controller_(controller), gravity_(gravity), parameters_(parameters), copies_(copies),
      planner_(planner) {
  if (vehicle.arm) {
    kinematics_ = std::make_shared<const ArmKinematics>(*vehicle.arm);
    session_.emplace(kinematics_, controller.contact, vehicle.totalMass(), gravity);
  }
}

std::optional<std::string> SkillExecutor::validate(const SkillGoal& goal) const {
  if (goal.cancel) return std::nullopt;
  if (!finite(goal.target)) return "target: must be finite";
  if (!finite(goal.normal) || goal.normal.norm() < 1e-6) return "normal: must be a finite, non-zero vector";
  if (!std::isfinite(goal.force_n) || !std::isfinite(goal.duration_s) || !std::isfinite(goal.speed) ||
      !std::isfinite(goal.yaw)) {
    return "force_n, duration_s, speed and yaw: must be finite";
  }
  if (goal.duration_s < 0.0) return "duration_s: must be >= 0, got " + std::to_string(goal.duration_s);
  if (goal.speed < 0.0) return "speed: must be >= 0, got " + std::to_string(goal.speed);
  const bool needs_arm = goal.kind == SkillKind::approach || goal.kind == SkillKind::contact ||
                         goal.kind == SkillKind::hold || goal.kind == SkillKind::detach;
  if (needs_arm && !vehicle_.arm) return std::string(skillKindName(goal.kind)) + ": the vehicle has no arm";
  if ((goal.kind == SkillKind::contact || goal.kind == SkillKind::hold) && !(goal.force_n > 0.0)) {
    return "force_n: must be > 0 for " + std::string(skillKindName(goal.kind)) + ", got " + std::to_string(goal.force_n);
  }
  if (goal.kind == SkillKind::hold && !session_->established) return "hold: the tool is not in contact";
  // Without a surface the detach would back off from the session's unset
  // planned point, the world origin.
  if (goal.kind == SkillKind::detach && !session_->sought) {
    return "detach: no contact was sought (no surface to back off from)";
  }
  if (goal.camera_on && goal.kind != SkillKind::go_to && goal.kind != SkillKind::hover) {
    return "camera_on: only for go_to and hover (survey streams on its own)";
  }
  if (goal.camera_on && !vehicle_.camera) return "camera_on: the vehicle has no camera";
  if (goal.spray_on && goal.kind != SkillKind::hover) return "spray_on: only for hover (spray aims on its own)";
  if (goal.spray_on && !vehicle_.sprayer) return "spray_on: the vehicle has no nozzle";
  if (goal.spray_on && !(goal.duration_s > 0.0)) return "spray_on: the hover needs a duration_s > 0";
  if (goal.keep_payload && goal.kind != SkillKind::detach) return "keep_payload: only for detach";
  if (const auto problem = validateBondCheck(goal)) return problem;
  switch (goal.kind) {
    case SkillKind::take_off:
    case SkillKind::go_to:
    case SkillKind::hover:
    case SkillKind::approach:
    case SkillKind::contact:
    case SkillKind::hold:
    case SkillKind::detach:
    case SkillKind::land:
      return std::nullopt;
    case SkillKind::spray:
      if (!vehicle_.sprayer) return "spray: the vehicle has no nozzle";
      if (!(goal.duration_s > 0.0)) return "duration_s: must be > 0 for spray, got " + std::to_string(goal.duration_s);
      return std::nullopt;
    case SkillKind::survey:
      if (!vehicle_.camera) return "survey: the vehicle has no camera";
      return std::nullopt;
    case SkillKind::none:
      break;
  }
  return "kind: unknown skill";
}

Vector3 SkillExecutor::holdJoints(const control::VehicleEstimate& estimate) const {
  return vehicle_.arm ? estimate.joint_positions : Vector3::Zero();
}

std::unique_ptr<Skill> SkillExecutor::safeBehaviour(const control::VehicleEstimate& estimate) {
  if (session_ && session_->established) return std::make_unique<DetachSkill>(*session_, false, parameters_.contact);
  return std::make_unique<HoverSkill>(estimate.pose.position, eulerFromQuaternion(estimate.pose.orientation).yaw, 0.0,
                                      holdJoints(estimate));
}

std::unique_ptr<Skill> SkillExecutor::makeSkill(const SkillGoal& goal, const control::VehicleEstimate& estimate) {
  const FlightSkillParameters& flight = parameters_.flight;
  const double speed = goal.speed > 0.0 ? goal.speed : flight.cruise_speed;
  const Vector3 arm_pose = vehicle_.arm ? vehicle_.arm->home_pose : Vector3::Zero();
  switch (goal.kind) {
    case SkillKind::take_off: {
      const double altitude = goal.target.z() > 0.0 ? goal.target.z() : estimate.pose.position.z() + flight.takeoff_altitude;
      const Vector3 target(estimate.pose.position.x(), estimate.pose.position.y(), altitude);
      const flight::SegmentLimits limits{goal.speed > 0.0 ? goal.speed : flight.vertical_speed,
                                         std::min(flight.cruise_acceleration, 1.0), 0.6, 0.6};
      return std::make_unique<SegmentSkill>(target, std::nullopt, limits, flight, arm_pose, false);
    }
    case SkillKind::go_to: {
      const flight::SegmentLimits limits{speed, flight.cruise_acceleration, 0.6, 0.6};
      return std::make_unique<SegmentSkill>(goal.target, goal.yaw, limits, flight,
                                            vehicle_.arm && estimate.pose.position.z() > 0.5 ? holdJoints(estimate)
                                                                                              : arm_pose);
    }
    case SkillKind::hover:
      return std::make_unique<HoverSkill>(goal.duration_s, holdJoints(estimate));
    case SkillKind::approach:
      return std::make_unique<ApproachSkill>(vehicle_, kinematics_, controller_, gravity_, copies_, goal.target,
                                             goal.normal, parameters_, planner_);
    case SkillKind::contact:
      return std::make_unique<ContactSkill>(*session_, goal.target, goal.normal, goal.force_n, parameters_.contact);
    case SkillKind::hold:
      return std::make_unique<HoldSkill>(*session_, goal.force_n, goal.duration_s, parameters_.contact,
                                         BondCheck::fromGoal(goal));
    case SkillKind::detach:
      return std::make_unique<DetachSkill>(*session_, !goal.keep_payload, parameters_.contact,
                                           BondCheck::fromGoal(goal));
    case SkillKind::land:
      return std::make_unique<LandSkill>(flight, arm_pose);
    case SkillKind::survey:
      return std::make_unique<SurveySkill>(goal.target, goal.normal, parameters_.survey,
                                           vehicle_.arm ? vehicle_.arm->home_pose : Vector3::Zero());
    case SkillKind::spray:
      return std::make_unique<SpraySkill>(*vehicle_.sprayer, gravity_, goal.target, goal.normal, goal.duration_s, flight);
    default:
      return nullptr;
  }
}

void SkillExecutor::emit(const ActiveGoal& goal, SkillState state, double time_s, SkillFailure failure,
                         std::string reason) {
  SkillStatus status;
  status.vehicle_id = vehicle_.id;
  status.goal_id = goal.goal_id;
  status.kind = goal.kind;
  status.state = state;
  status.agent_time_s = time_s;
  status.failure = failure;
  status.reason = std::move(reason);
  // A refused goal never had a skill: the one running is another goal's.
  if (skill_ && active_ && active_->goal_id == goal.goal_id) {
    status.progress = skill_->progress();
    status.remaining_s = skill_->remainingSeconds();
    status.outside_window_s = skill_->outsideWindowSeconds();
    status.face_overlap = skill_->faceOverlap();
  }
  if (state == SkillState::succeeded) status.progress = 1.0;
  statuses_.push_back(std::move(status));
  if (active_ && active_->goal_id == goal.goal_id && state != SkillState::accepted && state != SkillState::running) {
    active_->final_state = state;
    active_->ended_s = time_s;
  }
}

void SkillExecutor::refuse(const SkillGoal& goal, double time_s, std::string reason) {
  emit(ActiveGoal{goal.goal_id, goal.kind, true, time_s}, SkillState::failed, time_s, SkillFailure::rejected,
       "rejected: " + reason);
}

void SkillExecutor::setVehicleModel(bool geometry_changed) {
  if (!vehicle_.arm) return;
  if (geometry_changed || !session_) {
    kinematics_ = std::make_shared<const ArmKinematics>(*vehicle_.arm);
    session_.emplace(kinematics_, controller_.contact, vehicle_.totalMass(), gravity_);
    return;
  }
  session_->motion.setVehicleMass(vehicle_.totalMass());
  session_->motion.setToolLoadMass(vehicle_.arm->tool_mass + vehicle_.arm->sensor.mass_kg);
}

void SkillExecutor::submit(const SkillGoal& goal, double time_s, const control::VehicleEstimate& estimate) {
  if (const auto problem = validate(goal)) {
    emit(ActiveGoal{goal.goal_id, goal.kind, true, time_s}, SkillState::failed, time_s, SkillFailure::rejected,
         "rejected: " + *problem);
    return;
  }
  if (active_ && !active_->final_reported) {
    emit(*active_, SkillState::cancelled, time_s, goal.cancel ? SkillFailure::cancelled : SkillFailure::preempted,
         goal.cancel ? "cancelled" : "pre-empted by goal " + std::to_string(goal.goal_id));
  }
  if (goal.cancel) {
    active_.reset();
    pending_.reset();
    unattended_skill_ = false;
    // Only a flying vehicle needs the safe behaviour. Landed, or before the
    // first odometry, "hover where it is" would spin the rotors up on the pad
    // (or fly to the origin of an unknown pose): it stays idle instead.
    if (tick_.command.armed) {
      skill_ = safeBehaviour(estimate);
    } else {
      skill_.reset();
    }
    return;
  }
  active_ = ActiveGoal{goal.goal_id, goal.kind, false, time_s, goal.camera_on, goal.spray_on};
  emit(*active_, SkillState::accepted, time_s);
  if (unattended_skill_ && goal.kind == SkillKind::detach) {
    // The agent is detaching (or has detached) on its own: the goal takes that
    // detach over. A fresh one would start again from the surface.
    pending_.reset();
    return;
  }
  // Any other goal: the orchestrator has read the account and moved on.
  unattended_skill_ = false;
  unattended_.reset();
  // A skill starts from where the vehicle is: before the first odometry
  // sample that is unknown, so the goal waits for it.
  skill_.reset();
  pending_ = goal;
  if (estimate.valid) startPending(estimate);
}

void SkillExecutor::startPending(const control::VehicleEstimate& estimate) {
  skill_ = makeSkill(*pending_, estimate);
  pending_.reset();
}

void SkillExecutor::absorbForce(const ForceTorqueSample& sample, const control::VehicleEstimate& estimate) {
  if (!session_) return;
  if (!skill_ || !skill_->usesForceSensor()) {
    force_filtering_ = false;
    idle_force_ = IdleForceReading{sample.force_tool, estimate.pose.orientation, estimate.joint_positions};
    return;
  }
  if (!force_filtering_) session_->motion.restartForceFiltering();
  force_filtering_ = true;
  session_->absorbForce(sample, estimate);
}

Vector3 SkillExecutor::filteredForce() const {
  if (!session_) return Vector3::Zero();
  if (force_filtering_) return session_->motion.measuredForce();
  if (!idle_force_) return Vector3::Zero();
  return session_->motion.rawForceWorld(idle_force_->force_tool, idle_force_->body_orientation, idle_force_->joints);
}

void SkillExecutor::setpointRejected(double time_s, const std::string& reason, const control::FlightSetpoint& flown,
                                     const control::VehicleEstimate& estimate) {
  kept_setpoint_ = flown;
  if (!active_ || active_->final_reported) return;  // the safe behaviour itself: the agent's counter shows it
  emit(*active_, SkillState::failed, time_s, SkillFailure::invalid_setpoint, reason);
  active_->final_reported = true;
  skill_ = safeBehaviour(estimate);
  unattended_skill_ = false;
}

void SkillExecutor::detachIfUnattended(double time_s) {
  if (supervised_ || unattended_skill_ || !active_ || !active_->final_reported ||
      active_->final_state != SkillState::succeeded || !session_ || !session_->established) {
    return;
  }
  if (active_->kind != SkillKind::hold && active_->kind != SkillKind::contact) return;
  if (time_s - active_->ended_s < parameters_.contact.unattended_margin_s) return;
  // A completed hold made the bond: the sensor stays on the surface. After a
  // bare contact nothing is bonded: the sensor comes away with the rod.
  const bool release = active_->kind == SkillKind::hold;
  skill_ = std::make_unique<DetachSkill>(*session_, release, parameters_.contact);
  unattended_skill_ = true;
  unattended_ = UnattendedDetach{active_->goal_id, active_->kind, active_->ended_s, time_s, std::nullopt, release};
  logging::logger(logging::Component::agents)
      .warn("no orchestrator " + logging::fixed(time_s - active_->ended_s) + " s after goal " +
                std::to_string(active_->goal_id) + " (" + skillKindName(active_->kind) + ") ended on the surface: " +
                "detaching on its own" + (release ? ", leaving the sensor" : ", keeping the sensor"),
            {{}, vehicle_.id});
}

const SkillTick& SkillExecutor::update(double time_s, const control::VehicleEstimate& estimate) {
  if (pending_ && estimate.valid) startPending(estimate);
  detachIfUnattended(time_s);
  if (!skill_) {
    tick_ = SkillTick{};  // disarmed where it stands, the arm folded
    if (vehicle_.arm) tick_.command.joints = vehicle_.arm->home_pose;
    kept_setpoint_.reset();
    return tick_;
  }
  if (force_filtering_) session_->absorbPose(estimate);
  const control::FlightSetpoint* flown = nullptr;
  if (tick_.command.armed) flown = kept_setpoint_ ? &*kept_setpoint_ : &tick_.command.setpoint;
  // `flown` may point into tick_: the skill has returned before tick_ is overwritten.
  tick_ = skill_->update(SkillInputs{time_s, estimate, flown});
  kept_setpoint_.reset();
  if (unattended_skill_ && unattended_ && !unattended_->end_s && skill_->phase() == SkillPhase::succeeded) {
    unattended_->end_s = time_s;
  }
  // The goal's equipment runs with its skill, and stops when the skill ends
  // (a hover that has held its time keeps hovering, not spraying).
  if (active_ && !active_->final_reported && skill_->phase() == SkillPhase::running) {
    tick_.camera_enabled = tick_.camera_enabled || active_->camera_on;
    tick_.spray_on = tick_.spray_on || active_->spray_on;
  }
  if (active_ && !active_->final_reported) {
    switch (skill_->phase()) {
      case SkillPhase::running:
        if (time_s - active_->last_report_s >= running_report_period_s) {
          emit(*active_, SkillState::running, time_s);
          active_->last_report_s = time_s;
        }
        break;
      case SkillPhase::succeeded:
        emit(*active_, SkillState::succeeded, time_s);
        active_->final_reported = true;
        break;
      case SkillPhase::failed:
        emit(*active_, SkillState::failed, time_s, skill_->failure(), skill_->reason());
        active_->final_reported = true;
        skill_ = safeBehaviour(estimate);
        unattended_skill_ = false;
        break;
    }
  }
  return tick_;
}

std::vector<SkillStatus> SkillExecutor::takeStatusUpdates() {
  std::vector<SkillStatus> updates;
  updates.swap(statuses_);
  return updates;
}

}  // namespace bondline::skills
