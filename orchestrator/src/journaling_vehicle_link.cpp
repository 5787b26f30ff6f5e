#include "bondline/orchestrator/journaling_vehicle_link.hpp"

namespace bondline::orchestrator {

JournalGoal journalGoal(const SkillGoal& goal, double now_s) {
  JournalGoal record;
  record.goal_id = goal.goal_id;
  record.vehicle_id = goal.vehicle_id;
  record.kind = skillKindName(goal.kind);
  record.cancel = goal.cancel;
  record.time_s = now_s;
  record.goal = {{"vehicle_id", goal.vehicle_id},
                 {"goal_id", goal.goal_id},
                 {"kind", skillKindName(goal.kind)},
                 {"cancel", goal.cancel},
                 {"target", {goal.target.x(), goal.target.y(), goal.target.z()}},
                 {"normal", {goal.normal.x(), goal.normal.y(), goal.normal.z()}},
                 {"yaw", goal.yaw},
                 {"force_n", goal.force_n},
                 {"duration_s", goal.duration_s},
                 {"speed", goal.speed}};
  return record;
}

void JournalingVehicleLink::send(const SkillGoal& goal) {
  JournalWrite write;
  write.goals.push_back(journalGoal(goal, now_s_));
  const auto committed = journal_.commit(write);
  if (!committed) {
    ++unjournaled_goals_;
    last_error_ = committed.message();
  }
  inner_.send(goal);
}

}  // namespace bondline::orchestrator
