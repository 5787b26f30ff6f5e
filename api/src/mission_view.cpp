#include "bondline/api/mission_view.hpp"

#include "bondline/api/mission_request.hpp"

#include <algorithm>
#include <array>

namespace bondline::api {
namespace {

using nlohmann::json;

constexpr std::array<const char*, 4> kGroups{"queued", "paused", "running", "finished"};

json vectorJson(const Vector3& vector) { return json::array({vector.x(), vector.y(), vector.z()}); }

}  // namespace

json missionView(const MissionViewInput& input) {
  const behaviors::MissionReport& report = input.report;
  json report_json = behaviors::toJson(report);
  const behaviors::MissionStatePath state = report.state_path;
  // Outside a phase (queued, paused, ended) the state itself stands in for the phase.
  const std::string phase = state.phase() ? behaviors::missionPhaseName(*state.phase()) : state.text();
  json progress = {{"phase", phase},
                   {"step", std::string(state.step())},
                   {"cure_s", report.cure.cure_s},
                   {"cure_remaining_s", behaviors::cureRemaining(report)},
                   {"cure_done_fraction", behaviors::cureDoneFraction(report)}};
  json view = {{"id", report.id},
               {"state", state.text()},
               {"outcome", behaviors::missionOutcomeName(report.outcome)},
               {"reason", report.reason},
               {"paused_in", report.paused_in ? report.paused_in->text() : std::string()},
               {"submitted_s", input.submitted_s},
               {"now_s", report.now_s},
               {"request", input.request},
               {"progress", std::move(progress)}};
  for (const char* key : {"phases", "pauses", "cure", "results", "vehicles", "warnings"}) {
    view[key] = std::move(report_json[key]);
  }
  view["result"] = input.result;
  return view;
}

json missionView(const orchestrator::MissionRecord& record) {
  if (record.live) return missionView({record.request_view, record.report, record.submitted_s, record.result});
  json view = record.stored_view;
  if (view.is_object() && !record.result.is_null()) view["result"] = record.result;
  return view;
}

namespace {

class ApiMissionPresenter final : public orchestrator::MissionPresenter {
 public:
  json request(const MissionSpec& spec, const std::optional<std::string>& site_name) const override {
    return missionRequestJson(spec, site_name);
  }
  json view(const orchestrator::MissionRecord& record) const override { return missionView(record); }
};

}  // namespace

const orchestrator::MissionPresenter& missionPresenter() {
  static const ApiMissionPresenter presenter;
  return presenter;
}

json missionSummary(const json& view) {
  json site = nullptr;
  if (view.contains("request") && view["request"].is_object() && view["request"].contains("site")) {
    const json& given = view["request"]["site"];
    site = given.is_object() && given.contains("name") && !given["name"].is_null() ? given["name"] : given;
  }
  double remaining = 0.0;
  if (view.contains("progress") && view["progress"].is_object()) {
    remaining = view["progress"].value("cure_remaining_s", 0.0);
  }
  return {{"id", view.value("id", "")},
          {"state", view.value("state", "")},
          {"outcome", view.value("outcome", "")},
          {"reason", view.value("reason", "")},
          {"site", site},
          {"submitted_s", view.value("submitted_s", 0.0)},
          {"cure_remaining_s", remaining}};
}

std::optional<StateFilter> StateFilter::parse(const std::string& text) {
  StateFilter filter;
  if (text.empty()) return filter;
  if (const auto outcome = behaviors::missionOutcomeFromName(text)) {
    filter.kind_ = Kind::outcome;
    filter.outcome_ = *outcome;
    return filter;
  }
  if (const auto phase = behaviors::missionPhaseFromName(text)) {
    filter.kind_ = Kind::phase;
    filter.phase_ = *phase;
    return filter;
  }
  constexpr std::array<Kind, 4> kGroupKinds{Kind::queued, Kind::paused, Kind::running, Kind::finished};
  for (std::size_t i = 0; i < kGroups.size(); ++i) {
    if (text == kGroups[i]) {
      filter.kind_ = kGroupKinds[i];
      return filter;
    }
  }
  return std::nullopt;
}

bool StateFilter::matches(behaviors::MissionStatePath state, behaviors::MissionOutcome outcome) const {
  using behaviors::MissionOutcome;
  using behaviors::MissionState;
  switch (kind_) {
    case Kind::all: return true;
    case Kind::queued: return state == MissionState::queued;
    case Kind::paused: return state == MissionState::paused;
    case Kind::running:
      return outcome == MissionOutcome::in_progress && state != MissionState::queued && state != MissionState::paused;
    case Kind::finished: return outcome != MissionOutcome::in_progress;
    case Kind::outcome: return outcome == outcome_;
    case Kind::phase: return state.in(phase_);
  }
  return false;
}

bool isKnownStateFilter(const std::string& filter) { return StateFilter::parse(filter).has_value(); }

std::string knownStateFilters() {
  std::string names;
  for (const char* name : kGroups) names += std::string(names.empty() ? "" : ", ") + name;
  for (const auto outcome : behaviors::kMissionOutcomes) names += std::string(", ") + behaviors::missionOutcomeName(outcome);
  for (const auto phase : behaviors::kMissionPhases) names += std::string(", ") + behaviors::missionPhaseName(phase);
  return names;
}

json vehicleView(const orchestrator::FleetEntry& entry) {
  json view = {{"vehicle_id", entry.vehicle_id},
               {"health", orchestrator::vehicleHealthName(entry.health)},
               {"allocated_to", entry.allocated_to.empty() ? json() : json(entry.allocated_to)},
               {"last_heard_s", entry.last_heard_s >= 0.0 ? json(entry.last_heard_s) : json()},
               {"state", nullptr}};
  if (entry.state) {
    const VehicleStateMessage& state = *entry.state;
    const Quaternion& q = state.pose.orientation;
    view["state"] = {
        {"time_s", state.time_s},
        {"pose", {{"position", vectorJson(state.pose.position)}, {"orientation_wxyz", {q.w(), q.x(), q.y(), q.z()}}}},
        {"velocity", vectorJson(state.twist.linear)},
        {"battery",
         {{"state_of_charge", state.state_of_charge}, {"remaining_flight_time_s", state.remaining_flight_time_s}}},
        {"armed", state.armed},
        {"in_contact", state.in_contact},
        {"active_skill", skillKindName(state.active_skill)},
        {"active_goal_id", state.active_goal_id},
        {"joint_positions", vectorJson(state.joint_positions)},
        {"filtered_force_world", vectorJson(state.filtered_force_world)}};
  }
  return view;
}

json eventJson(const MissionEvent& event) {
  return {{"id", event.id},
          {"mission_id", event.mission_id},
          {"type", event.type},
          {"time_s", event.time_s},
          {"data", event.data}};
}

}  // namespace bondline::api
