#pragma once
// A scripted run's dispatcher: the goals of one agent in the same process, no
// bus. Each goal is submitted once the one before it has succeeded, and not
// before its own start time. A goal that fails or is cancelled ends the list:
// the executor has already made the vehicle safe (hover, or back off the
// surface), and once the tool is off the surface the sequence submits its
// recovery goals (fly home, land), so a failed run still ends on the ground.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bondline/core/mission_messages.hpp"

namespace bondline::skills {

class SkillAgent;

struct ScriptedGoal {
  SkillGoal goal;             // vehicle_id and goal_id are the sequence's
  double not_before_s = 0.0;  // agent time before which it is not submitted
};

class GoalSequence {
 public:
  GoalSequence(std::vector<ScriptedGoal> goals, std::vector<ScriptedGoal> recovery);

  // Takes the agent's statuses since the last call and submits what is due at `time_s`.
  void update(SkillAgent& agent, double time_s);

  bool finished() const;  // every goal done, or the recovery after a failure done
  bool failed() const { return failure_.has_value(); }
  // The goal that failed, and why (empty when none failed).
  const std::optional<SkillStatus>& failure() const { return failure_; }
  // "waiting" before the first goal, the running goal's skill, then "landed"
  // (the last goal was a landing), "finished", or "failed".
  std::string phaseName() const;

 private:
  const std::vector<ScriptedGoal>& list() const { return failure_ ? recovery_ : goals_; }

  std::vector<ScriptedGoal> goals_;
  std::vector<ScriptedGoal> recovery_;
  std::size_t next_ = 0;                   // index into list()
  std::optional<std::uint64_t> running_;   // goal id submitted and not yet ended
  std::uint64_t next_goal_id_ = 1;
  std::optional<SkillStatus> failure_;
  bool recovery_failed_ = false;
};

}  // namespace bondline::skills
