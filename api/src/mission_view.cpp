#include "bondline/api/mission_view.hpp"

#include <algorithm>
#include <array>

namespace bondline::api {
namespace {

using nlohmann::json;

constexpr std::array<const char*, 7> kPhases{"preflight", "spray", "detect", "approach", "contact", "cure", "detach"};
constexpr std::array<const char*, 5> kOutcomes{"in_progress", "completed", "aborted", "failed", "interrupted"};
constexpr std::array<const char*, 4> kGroups{"queued", "paused", "running", "finished"};

json vectorJson(const Vector3& vector) { return json::array({vector.x(), vector.y(), vector.z()}); }

}  // namespace

json missionView(const MissionViewInput& input) {
  const behaviors::MissionReport& report = input.report;
  json report_json = behaviors::toJson(report);
  const std::string& state = report.state_path;
  const std::size_t slash = state.find('/');
  const std::string phase = state.substr(0, slash);
  const std::string step = slash == std::string::npos ? std::string() : state.substr(slash + 1);
  const double cure_s = report.cure.cure_s > 0.0 ? report.cure.cure_s : input.request.value("cure_s", 0.0);
  const double remaining = report.cure.start_s ? report.cure.remaining_s : cure_s;
  json progress = {{"phase", phase},
                   {"step", step},
                   {"cure_s", cure_s},
                   {"cure_remaining_s", remaining},
                   {"cure_done_fraction", cure_s > 0.0 ? std::clamp(1.0 - remaining / cure_s, 0.0, 1.0) : 0.0}};
  json view = {{"id", report.id},
               {"state", state},
               {"outcome", behaviors::missionOutcomeName(report.outcome)},
               {"reason", report.reason},
               {"paused_in", report.paused_in},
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

bool isKnownStateFilter(const std::string& filter) {
  const auto in = [&](const auto& list) {
    return std::any_of(list.begin(), list.end(), [&](const char* name) { return filter == name; });
  };
  return in(kPhases) || in(kOutcomes) || in(kGroups);
}

std::string knownStateFilters() {
  std::string names;
  for (const char* name : kGroups) names += std::string(names.empty() ? "" : ", ") + name;
  for (const char* name : kOutcomes) names += std::string(", ") + name;
  for (const char* name : kPhases) names += std::string(", ") + name;
  return names;
}

bool matchesStateFilter(const json& view, const std::string& filter) {
  if (filter.empty()) return true;
  const std::string state = view.value("state", "");
  const std::string outcome = view.value("outcome", "");
  if (filter == outcome) return true;
  if (filter == "finished") return outcome != "in_progress";
  if (filter == "queued" || filter == "paused") return state == filter;
  if (filter == "running") return outcome == "in_progress" && state != "queued" && state != "paused";
  return state == filter || state.rfind(filter + "/", 0) == 0;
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
