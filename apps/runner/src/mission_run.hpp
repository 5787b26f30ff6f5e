#pragma once
// A scenario with missions: the shared world, one skill agent per vehicle, and
// the orchestrator, all in this process, with Cyclone DDS on a private
// loopback domain between the orchestrator and the agents.
#include "bondline/runner/scenario_run.hpp"

namespace bondline::runner {

RunReport runMissionScenario(const ScenarioParameters& scenario, const RunOptions& options);

}  // namespace bondline::runner
