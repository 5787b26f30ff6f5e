#pragma once
// What a restarted service does with the missions its journal shows in
// progress. A mission that had started is either re-attached (its agents still
// run the goals the journal last sent them: the caller restores it from its
// snapshot) or marked `interrupted` with a reason; a mission that never left
// the queue is handed back to be queued again.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "bondline/core/mission_messages.hpp"
#include "bondline/orchestrator/journal.hpp"

namespace bondline::orchestrator {

struct ReconciliationOutcome {
  std::vector<std::string> reattach;     // started, confirmed: restore from JournalMission::snapshot
  std::vector<std::string> interrupted;  // started, not confirmed: now outcome "interrupted"
  std::vector<std::string> requeue;      // never started: submit again in sequence order
};

// Asks `agents_confirm` about every started mission in progress. The ones it
// does not confirm get state and outcome "interrupted", the reason, and a
// "mission.interrupted" event, in one journal commit. Nothing changes when the
// commit fails (the failure is returned).
Result<ReconciliationOutcome, JournalCode> reconcileInFlightMissions(
    Journal& journal, const std::function<bool(const JournalMission&)>& agents_confirm, double now_s,
    const std::string& reason = "the service restarted and no agent confirmed the mission's goals");

// A ready-made confirmation: every vehicle the mission still works with (in
// its journaled snapshot, the vehicles in_mission or detaching) reports, in
// its latest state, the goal id the journal last sent to it as its active goal.
bool agentsStillRunJournaledGoals(const JournalMission& mission,
                                  const std::map<std::string, JournalGoal>& last_goals,
                                  const std::map<std::string, VehicleStateMessage>& latest_states);

}  // namespace bondline::orchestrator
