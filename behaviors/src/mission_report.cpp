#include "bondline/behaviors/mission_report.hpp"

#include <algorithm>
#include <array>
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
    case MissionOutcome::interrupted:
      return "interrupted";
  }
  return "unknown";
}

std::optional<MissionOutcome> missionOutcomeFromName(std::string_view name) {
  for (const MissionOutcome outcome : kMissionOutcomes) {
    if (name == missionOutcomeName(outcome)) return outcome;
  }
  return std::nullopt;
}

namespace {

constexpr std::array<std::pair<DutyStage, const char*>, 8> kDutyNames{{
    {DutyStage::in_mission, "in_mission"},
    {DutyStage::detaching, "detaching"},
    {DutyStage::returning, "returning"},
    {DutyStage::landing, "landing"},
    {DutyStage::landed, "landed"},
    {DutyStage::idle, "idle"},
    {DutyStage::failed, "failed"},
    {DutyStage::lost, "lost"},
}};

}  // namespace

const char* dutyStageName(DutyStage stage) {
  for (const auto& [candidate, name] : kDutyNames) {
    if (candidate == stage) return name;
  }
  return "unknown";
}

std::optional<DutyStage> dutyStageFromName(std::string_view name) {
  for (const auto& [candidate, candidate_name] : kDutyNames) {
    if (name == candidate_name) return candidate;
  }
  return std::nullopt;
}

bool dutySettled(DutyStage stage) {
  return stage == DutyStage::landed || stage == DutyStage::idle || stage == DutyStage::failed ||
         stage == DutyStage::lost;
}

double cureRemaining(const MissionReport& report) {
  return report.cure.start_s ? report.cure.remaining_s : report.cure.cure_s;
}

double cureDoneFraction(const MissionReport& report) {
  const double cure_s = report.cure.cure_s;
  return cure_s > 0.0 ? std::clamp(1.0 - cureRemaining(report) / cure_s, 0.0, 1.0) : 0.0;
}

nlohmann::json toJson(const MissionReport& report) {
  nlohmann::json phases = nlohmann::json::array();
  for (const PhaseRecord& phase : report.phases) phases.push_back(detail::toJson(phase));
  nlohmann::json pauses = nlohmann::json::array();
  for (const PauseRecord& pause : report.pauses) pauses.push_back(detail::toJson(pause));
  nlohmann::json vehicles = nlohmann::json::array();
  for (const VehicleDuty& vehicle : report.vehicles) {
    vehicles.push_back({{"vehicle_id", vehicle.vehicle_id},
                        {"role", toString(vehicle.role)},
                        {"stage", dutyStageName(vehicle.stage)}});
  }
  return {{"id", report.id},
          {"now_s", report.now_s},
          {"state_path", report.state_path.text()},
          {"paused_in", report.paused_in ? report.paused_in->text() : std::string()},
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
