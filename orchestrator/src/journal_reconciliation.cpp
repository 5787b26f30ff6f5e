#include "bondline/orchestrator/journal_reconciliation.hpp"

#include "bondline/behaviors/sensor_mount_mission.hpp"

namespace bondline::orchestrator {

Result<ReconciliationOutcome, JournalCode> reconcileInFlightMissions(
    Journal& journal, const std::function<bool(const JournalMission&)>& agents_confirm, double now_s,
    const std::string& reason) {
  ReconciliationOutcome outcome;
  JournalWrite write;
  for (const JournalMission& mission : journal.missions()) {
    if (mission.outcome != "in_progress") continue;
    if (!mission.started) {
      outcome.requeue.push_back(mission.id);
      continue;
    }
    if (agents_confirm && agents_confirm(mission)) {
      outcome.reattach.push_back(mission.id);
      continue;
    }
    nlohmann::json view = mission.view.is_object() ? mission.view : nlohmann::json::object();
    view["state"] = "interrupted";
    view["outcome"] = "interrupted";
    view["reason"] = reason;
    // The journaled view was last written at its last event; the restart's
    // time is later than any the service showed (Journal::missionTimeMark).
    view["now_s"] = now_s;
    write.updates.push_back({mission.id, "interrupted", "interrupted", reason, true, view, nullptr, now_s});
    write.events.push_back({0, mission.id, "mission.interrupted", now_s,
                            {{"mission_id", mission.id}, {"from", mission.state}, {"reason", reason}}});
    outcome.interrupted.push_back(mission.id);
  }
  if (auto committed = journal.commit(write); !committed) return std::move(committed).status();
  return outcome;
}

bool agentsStillRunJournaledGoals(const JournalMission& mission,
                                  const std::map<std::string, JournalGoal>& last_goals,
                                  const std::map<std::string, VehicleStateMessage>& latest_states) {
  const auto report = behaviors::SensorMountMission::reportFromSnapshot(mission.snapshot);
  if (!report) return false;
  int working = 0;
  for (const behaviors::VehicleDuty& vehicle : report.value().vehicles) {
    if (vehicle.stage != behaviors::DutyStage::in_mission && vehicle.stage != behaviors::DutyStage::detaching) continue;
    const std::string& id = vehicle.vehicle_id;
    const auto goal = last_goals.find(id);
    const auto state = latest_states.find(id);
    if (goal == last_goals.end() || state == latest_states.end()) return false;
    if (goal->second.cancel || state->second.active_goal_id != goal->second.goal_id) return false;
    ++working;
  }
  return working > 0;
}

}  // namespace bondline::orchestrator
