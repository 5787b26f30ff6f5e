#include "bondline/agents/skills/goal_sequence.hpp"

#include <algorithm>

#include "bondline/agents/skills/skill_agent.hpp"

namespace bondline::skills {

GoalSequence::GoalSequence(std::vector<ScriptedGoal> goals, std::vector<ScriptedGoal> recovery)
    : goals_(std::move(goals)), recovery_(std::move(recovery)) {}

void GoalSequence::update(SkillAgent& agent, double time_s) {
  for (const SkillStatus& status : agent.takeStatusUpdates()) {
    if (!running_ || status.goal_id != *running_) continue;
    if (status.state == SkillState::succeeded) {
      running_.reset();
      ++next_;
    } else if (status.state == SkillState::failed || status.state == SkillState::cancelled) {
      running_.reset();
      if (failure_) {
        recovery_failed_ = true;  // the recovery itself failed: nothing more to try
        next_ = recovery_.size();
      } else {
        failure_ = status;
        next_ = 0;
      }
    }
  }
  if (running_ || next_ >= list().size() || recovery_failed_) return;
  const ScriptedGoal& scripted = list()[next_];
  if (time_s < scripted.not_before_s) return;
  // After a failure on the surface the executor backs the tool off first.
  if (failure_ && agent.executor().inContact()) return;
  SkillGoal goal = scripted.goal;
  goal.vehicle_id = agent.id();
  goal.goal_id = next_goal_id_++;
  running_ = goal.goal_id;
  agent.submit(goal, time_s);
}

bool GoalSequence::finished() const { return recovery_failed_ || (!running_ && next_ >= list().size()); }

std::string GoalSequence::phaseName() const {
  if (finished()) {
    if (failure_) return "failed";
    return !goals_.empty() && goals_.back().goal.kind == SkillKind::land ? "landed" : "finished";
  }
  if (!running_ && next_ == 0 && !failure_) return "waiting";
  const std::size_t index = running_ ? next_ : next_ - 1;
  return skillKindName(list()[std::min(index, list().size() - 1)].goal.kind);
}

}  // namespace bondline::skills
