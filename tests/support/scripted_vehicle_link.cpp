#include "support/scripted_vehicle_link.hpp"

namespace bondline::testing {

ScriptedVehicleLink::ScriptedVehicleLink(Vector3 blob_position, Vector3 blob_normal)
    : durations{{SkillKind::take_off, 3.0}, {SkillKind::go_to, 4.0}, {SkillKind::approach, 5.0},
                {SkillKind::contact, 3.0},  {SkillKind::detach, 2.0}, {SkillKind::land, 3.0},
                {SkillKind::survey, 20.0}},
      blob_position_(std::move(blob_position)),
      blob_normal_(std::move(blob_normal)) {
  sprayer_.id = "sprayer";
  sprayer_.position = Vector3(0.0, -2.0, 0.0);
  manipulator_.id = "manipulator";
  manipulator_.position = Vector3(0.0, 2.0, 0.0);
}

ScriptedVehicleLink::Agent* ScriptedVehicleLink::agent(const std::string& id) {
  if (id == sprayer_.id) return &sprayer_;
  if (id == manipulator_.id) return &manipulator_;
  return nullptr;
}

void ScriptedVehicleLink::send(const SkillGoal& goal) {
  received.push_back(goal);
  unread_.push_back(goal);
}

void ScriptedVehicleLink::status(LinkInbox& inbox, const Agent& agent, SkillState state,
                                 double remaining_s, const std::string& reason) const {
  SkillStatus status;
  status.vehicle_id = agent.id;
  status.goal_id = agent.goal->goal_id;
  status.kind = agent.goal->kind;
  status.state = state;
  status.remaining_s = remaining_s;
  status.agent_time_s = now_s_;
  status.reason = reason;
  inbox.statuses.push_back(status);
}

void ScriptedVehicleLink::execute(LinkInbox& inbox, Agent& agent) {
  if (!agent.goal) return;
  const SkillGoal goal = *agent.goal;
  const double elapsed = now_s_ - agent.started_s;
  const bool timed = goal.kind == SkillKind::spray || goal.kind == SkillKind::hold;
  const double duration = timed ? goal.duration_s : durations.at(goal.kind);
  if (goal.kind == SkillKind::contact) agent.in_contact = elapsed >= duration - 1.0;
  if (goal.kind == SkillKind::survey && elapsed >= 2.0 && now_s_ - last_detection_s_ >= 0.5) {
    last_detection_s_ = now_s_;
    DetectionMessage detection;
    detection.vehicle_id = agent.id;
    detection.time_s = now_s_;
    detection.position = blob_position_;
    detection.normal = blob_normal_;
    detection.radius_m = 0.05;
    detection.track_id = 1;
    detection.locked = true;
    inbox.detections.push_back(detection);
  }
  if (elapsed < duration - 1e-9) {
    status(inbox, agent, SkillState::running, timed ? duration - elapsed : 0.0);
    return;
  }
  if (goal.kind == SkillKind::take_off || goal.kind == SkillKind::go_to) agent.position = goal.target;
  if (goal.kind == SkillKind::approach) agent.position = goal.target + goal.normal * 0.3;
  if (goal.kind == SkillKind::land) {
    agent.position.z() = 0.0;
    agent.armed = false;
  }
  status(inbox, agent, SkillState::succeeded);
  agent.goal.reset();
}

LinkInbox ScriptedVehicleLink::poll() {
  LinkInbox inbox;
  for (const SkillGoal& goal : unread_) {
    Agent* target = agent(goal.vehicle_id);
    if (!target) continue;
    if (goal.cancel) {
      if (target->goal && target->goal->goal_id == goal.goal_id) {
        status(inbox, *target, SkillState::cancelled, 0.0, "cancelled on request");
        target->goal.reset();
      }
      continue;
    }
    target->goal = goal;
    target->started_s = now_s_;
    if (goal.kind == SkillKind::take_off) target->armed = true;
    if (goal.kind == SkillKind::detach) target->in_contact = false;
    status(inbox, *target, SkillState::accepted);
  }
  unread_.clear();
  for (const Agent* current : {&sprayer_, &manipulator_}) {
    VehicleStateMessage state;
    state.vehicle_id = current->id;
    state.time_s = now_s_;
    state.pose.position = current->position;
    state.remaining_flight_time_s = 1500.0;
    state.state_of_charge = 0.9;
    state.in_contact = current->in_contact;
    state.armed = current->armed;
    state.active_skill = current->goal ? current->goal->kind : SkillKind::none;
    state.active_goal_id = current->goal ? current->goal->goal_id : 0;
    inbox.states.push_back(state);
  }
  execute(inbox, sprayer_);
  execute(inbox, manipulator_);
  return inbox;
}

}  // namespace bondline::testing
