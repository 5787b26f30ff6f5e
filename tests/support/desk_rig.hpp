#pragma once
// The mission desk over a real Orchestrator and a real SQLite journal, with
// two scripted agents behind the journaling vehicle link, stepped every 0.1 s
// of mission time. A restart opens the same journal, hears from the fleet and
// resumes it (orchestrator::resumeFromJournal, as `bondline serve` does),
// keeping the agents that kept running and the time. The desk tests use it
// as it is; the HTTP-side service tests put the service on top.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bondline/orchestrator/journal.hpp"
#include "bondline/orchestrator/journaling_vehicle_link.hpp"
#include "bondline/orchestrator/mission_desk.hpp"
#include "bondline/orchestrator/orchestrator.hpp"
#include "support/scripted_vehicle_link.hpp"

namespace bondline::testing {

// The pier wall's blob the scripted agents detect (a little off the target).
inline const Vector3 kDeskRigTarget(6.0, 0.0, 3.0);

struct DeskRig {
  // `resume`: a restart (resume the journal's missions); `running`: the agents
  // of the previous rig that kept running (null: fresh scripted agents).
  explicit DeskRig(const std::string& journal_path, bool resume = false, ScriptedVehicleLink* running = nullptr,
                   double start_s = 0.0, orchestrator::MissionDeskOptions desk_options = {});

  void step();
  // Steps until `done` (checked after each step) or `max_s` of mission time.
  bool runUntil(const std::function<bool()>& done, double max_s = 600.0);

  ScriptedVehicleLink own_agents;
  ScriptedVehicleLink& agents;
  std::unique_ptr<orchestrator::Journal> journal;
  std::unique_ptr<orchestrator::JournalingVehicleLink> link;
  std::unique_ptr<orchestrator::Orchestrator> orchestrator;
  std::unique_ptr<orchestrator::MissionDesk> desk;
  double now = 0.0;
  // What the restart did (empty without one).
  std::vector<std::string> interrupted;
  std::vector<std::string> reattached;
};

}  // namespace bondline::testing
