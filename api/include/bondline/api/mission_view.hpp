#pragma once
// The JSON shapes clients see (docs/API.md), built in one place so that every
// MissionService implementation answers alike.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "bondline/api/mission_service.hpp"
#include "bondline/behaviors/mission_report.hpp"
#include "bondline/orchestrator/fleet_registry.hpp"
#include "bondline/orchestrator/mission_desk.hpp"

namespace bondline::api {

struct MissionViewInput {
  nlohmann::json request;  // ParsedMissionRequest::normalized
  behaviors::MissionReport report;
  double submitted_s = 0.0;
  // Measured outcome details the run loop adds when a mission ends (e.g.
  // placement_error_m, orientation_dot, bond, cure statistics); null until then.
  nlohmann::json result;
};

// GET /v1/missions/{id}:
// {"id", "state", "outcome", "reason", "paused_in", "submitted_s", "now_s",
//  "request", "progress": {"phase", "step", "cure_s", "cure_remaining_s", "cure_done_fraction"},
//  "phases", "pauses", "cure", "results", "vehicles", "warnings", "result"}
nlohmann::json missionView(const MissionViewInput& input);
// The view of one of the desk's records: built from its report while the
// service runs it, else the view the journal last stored (with its result).
nlohmann::json missionView(const orchestrator::MissionRecord& record);
// The API's request and mission views, for the desk to journal.
const orchestrator::MissionPresenter& missionPresenter();
// One entry of GET /v1/missions: {"id", "state", "outcome", "reason", "site", "submitted_s", "cure_remaining_s"}.
nlohmann::json missionSummary(const nlohmann::json& view);

// ?state= accepts an outcome (in_progress, completed, aborted, failed,
// interrupted), "queued", "paused", "running" (in progress, neither queued nor
// paused), "finished" (any end), or a phase (preflight, spray, detect,
// approach, contact, cure, detach) which matches its steps too ("cure" matches
// cure/hold). Read once from the query; missions are matched on their typed state.
class StateFilter {
 public:
  // "" is every mission; nullopt for a text that is none of the above.
  static std::optional<StateFilter> parse(const std::string& text);
  bool matches(behaviors::MissionStatePath state, behaviors::MissionOutcome outcome) const;

 private:
  enum class Kind { all, queued, paused, running, finished, outcome, phase };
  Kind kind_ = Kind::all;
  behaviors::MissionOutcome outcome_ = behaviors::MissionOutcome::in_progress;
  behaviors::MissionPhase phase_ = behaviors::MissionPhase::preflight;
};
bool isKnownStateFilter(const std::string& filter);
std::string knownStateFilters();

// GET /v1/fleet/{vehicle}: {"vehicle_id", "health", "allocated_to", "last_heard_s",
//  "state": null | {"time_s", "pose": {"position", "orientation_wxyz"}, "velocity",
//  "battery": {"state_of_charge", "remaining_flight_time_s"}, "armed", "in_contact",
//  "active_skill", "active_goal_id", "joint_positions", "filtered_force_world"}}
nlohmann::json vehicleView(const orchestrator::FleetEntry& entry);

// The SSE data of one event: {"id", "mission_id", "type", "time_s", "data"}.
nlohmann::json eventJson(const MissionEvent& event);

}  // namespace bondline::api
