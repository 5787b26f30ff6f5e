#include "bondline/orchestrator/journal_resume.hpp"

#include <map>

#include "bondline/orchestrator/journal_reconciliation.hpp"

namespace bondline::orchestrator {

Result<JournalResumeSummary, JournalCode> resumeFromJournal(Orchestrator& orchestrator, Journal& journal,
                                                            const JournalResumeOptions& options, double now_s) {
  std::map<std::string, VehicleStateMessage> states;
  for (const FleetEntry& entry : orchestrator.fleet().entries()) {
    if (entry.state) states[entry.vehicle_id] = *entry.state;
  }
  const auto goals = journal.lastGoalPerVehicle();
  auto reconciled = reconcileInFlightMissions(
      journal,
      [&](const JournalMission& mission) {
        return options.agents_may_still_run && agentsStillRunJournaledGoals(mission, goals, states);
      },
      now_s, options.interrupted_reason);
  if (!reconciled) {
    return failure(reconciled.code(), "the journal could not be reconciled: " + reconciled.message());
  }
  JournalResumeSummary summary;
  summary.interrupted = reconciled.value().interrupted;
  for (const std::string& id : reconciled.value().reattach) {
    const auto stored = journal.mission(id);
    const Status<OrchestratorCode> adopted = orchestrator.adopt(stored->snapshot, stored->submitted_s);
    if (adopted) {
      summary.reattached.push_back(id);
    } else {
      summary.warnings.push_back("mission " + id + " could not be re-attached: " + adopted.message());
    }
  }
  for (const std::string& id : reconciled.value().requeue) {
    const auto stored = journal.mission(id);
    MissionSpec spec;
    std::vector<FieldIssue> errors = missionSpecFromJson(stored->spec, spec);
    if (errors.empty()) errors = orchestrator.submit(spec, now_s);
    if (errors.empty()) {
      summary.requeued.push_back(id);
    } else {
      summary.warnings.push_back("mission " + id + " could not be queued again: " + joinFieldIssues(errors));
    }
  }
  return summary;
}

}  // namespace bondline::orchestrator
