#pragma once
// Posting a measured result on a mission, shared by the embedded service's
// measurements (MissionResults) and the two-process one (TruthRecordResults):
// a refusal (the mission gone, its result already set) is logged, not fatal.
#include <string>

#include <nlohmann/json.hpp>

#include "bondline/orchestrator/mission_desk.hpp"

namespace bondline::service {

// True when the desk took the result.
bool postMissionResult(orchestrator::MissionDesk& desk, const std::string& mission_id, nlohmann::json result);

}  // namespace bondline::service
