#include "bondline/behaviors/mission_report.hpp"

#include <nlohmann/json.hpp>

#include "mission_context.hpp"

namespace bondline::behaviors {

const char* missionOutcomeName(MissionOutcome outcome) {
  switch (outcome) {
    case MissionOutcome::in_progress:
      return "in_progress";
    case MissionOutcome::completed:
      return "completed";
    case MissionOutcome::aborted:
      return "aborted";
    case MissionOutcome::failed:
      return "failed";
  }
  return "unknown";
}

nlohmann::json toJson(const MissionReport& report) {
  nlohmann::json phases = nlohmann::json::array();
  for (const PhaseRecord& phase : report.phases) phases.push_back(detail::toJson(phase));
  nlohmann::json pauses = nlohmann::json::array();
  for (const PauseRecord& pause : report.pauses) pauses.push_back(detail::toJson(pause));
  nlohmann::json vehicles = nlohmann::json::array();
  for (const VehicleDuty& vehicle : report.vehicles) {
    vehicles.push_back({{"vehicle_id", vehicle.vehicle_id}, {"role", vehicle.role}, {"stage", vehicle.stage}});
  }
  return {{"id", report.id},
          {"now_s", report.now_s},
          {"state_path", report.state_path},
          {"paused_in", report.paused_in},
          {"outcome", missionOutcomeName(report.outcome)},
          {"reason", report.reason},
          {"phases", std::move(phases)},
          {"pauses", std::move(pauses)},
          {"cure", detail::toJson(report.cure)},
          {"results", detail::toJson(report.results)},
          {"vehicles", std::move(vehicles)},
          {"warnings", report.warnings},
          {"ignored_messages", report.ignored_messages}};
}

}  // namespace bondline::behaviors
