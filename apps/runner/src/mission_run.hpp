#pragma once
// A scenario with missions: the shared world, one skill agent per vehicle, and
// the orchestrator, all in this process, with Cyclone DDS on a private
// loopback domain between the orchestrator and the agents.
#include "bondline/runner/scenario_run.hpp"

namespace bondline::runner {

RunReport runMissionScenario(const ScenarioParameters& scenario, const RunOptions& options);

// The mission as the orchestrator takes it (behaviors::MissionSpec's JSON
// form), from the scenario file's section; behaviors validates the ranges.
std::string missionSpecJson(const MissionSetup& mission);

}  // namespace bondline::runner
