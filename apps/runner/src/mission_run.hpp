#pragma once
// The orchestrator's side of a mission scenario run in one process: its own
// DDS participant on the run's private loopback domain, the orchestrator over
// the fleet's agents, each mission submitted at its time, the cure force
// sampled from the simulation's truth, and each mission's report entry.
#include <memory>
#include <string>
#include <vector>

#include "bondline/runner/scenario_run.hpp"

namespace bondline::bus {
class BusDomain;
}

namespace bondline::runner {

class SimulatedFleet;

class MissionDriver {
 public:
  // The missions must have passed missionProblems(); the domain and the fleet
  // must outlive the driver.
  MissionDriver(const ScenarioParameters& scenario, const bus::BusDomain& domain, SimulatedFleet& fleet);
  ~MissionDriver();
  MissionDriver(const MissionDriver&) = delete;
  MissionDriver& operator=(const MissionDriver&) = delete;

  // Discovery takes wall time: waits (at most `timeout_s` of it) until every
  // agent and the orchestrator have matched, so that the first states and
  // goals do not go nowhere. False on time-out.
  bool awaitDiscovery(double timeout_s);
  // Every exchange period: submissions due, the orchestrator's step, the cure force.
  void exchange(double now_s);
  // Every mission submitted and finished, and the vehicles given a moment after.
  bool done(double now_s);
  std::string progress() const;
  // Each mission as the orchestrator ended it and as the truth measured it;
  // what went wrong is appended to `problems`.
  std::vector<MissionRunReport> reports(double end_s, std::vector<std::string>& problems) const;
  std::vector<std::string> writeCurePlots(const std::string& directory) const;

 private:
  struct Implementation;
  std::unique_ptr<Implementation> implementation_;
};

}  // namespace bondline::runner
