#include "bondline/api/orchestrator_mission_service.hpp"

#include <filesystem>

#include "bondline/api/mission_view.hpp"
#include "bondline/api/world_view.hpp"

namespace bondline::api {
namespace {

using nlohmann::json;
using orchestrator::DeskChange;
using orchestrator::DeskCode;

ServiceReply failureOf(const Status<DeskCode>& result) {
  switch (result.code()) {
    case DeskCode::invalid: return ServiceReply::failure(ServiceStatus::invalid, result.message(), result.issues());
    case DeskCode::not_found: return ServiceReply::failure(ServiceStatus::not_found, result.message());
    case DeskCode::conflict: return ServiceReply::failure(ServiceStatus::conflict, result.message());
    case DeskCode::unavailable:
    case DeskCode::ok: break;
  }
  return ServiceReply::failure(ServiceStatus::unavailable, result.message());
}

}  // namespace

Result<std::unique_ptr<OrchestratorMissionService>, ApiCode> OrchestratorMissionService::create(
    orchestrator::MissionDesk& desk, OrchestratorServiceOptions options) {
  if (const std::vector<FieldIssue> issues = options.requests.sites.validate(); !issues.empty()) {
    return failure(ApiCode::invalid_option, "mission service: " + joinFieldIssues(issues), issues);
  }
  if (options.requests.sensors) {
    if (const std::vector<FieldIssue> issues = options.requests.sensors->validate(); !issues.empty()) {
      return failure(ApiCode::invalid_option, "mission service: " + joinFieldIssues(issues), issues);
    }
  }
  return std::unique_ptr<OrchestratorMissionService>(new OrchestratorMissionService(desk, std::move(options)));
}

OrchestratorMissionService::OrchestratorMissionService(orchestrator::MissionDesk& desk, OrchestratorServiceOptions options)
    : desk_(desk), options_(std::move(options)) {}

ServiceReply OrchestratorMissionService::submit(const json& request) {
  // A service that cannot journal answers so before judging the request.
  if (const std::string error = desk_.journalError(); !error.empty()) {
    return ServiceReply::failure(ServiceStatus::unavailable, "the journal cannot be written: " + error);
  }
  const ParsedMissionRequest parsed = readMissionRequest(request, options_.requests);
  if (!parsed.errors.empty()) {
    return ServiceReply::failure(ServiceStatus::invalid, "the mission request has invalid fields", parsed.errors);
  }
  if (options_.requests.world_issues) {
    std::vector<FieldIssue> issues = options_.requests.world_issues(parsed.spec);
    if (!issues.empty()) {
      // The request gave the place as a site: its name, or its point and normal.
      for (FieldIssue& issue : issues) {
        if (issue.field == "target" || issue.field == "normal") {
          issue.field = parsed.site_name ? "site" : issue.field == "target" ? "site.point" : "site.normal";
        }
      }
      return ServiceReply::failure(ServiceStatus::invalid, "the mission does not fit the world it would run in", issues);
    }
  }
  const Result<DeskChange, DeskCode> submitted = desk_.submit(parsed.spec, parsed.site_name);
  if (!submitted.ok()) return failureOf(submitted.status());
  // The desk's presenter is missionView: the view it journaled is the answer.
  const DeskChange& change = submitted.value();
  return ServiceReply::success(change.view.is_object() ? change.view : missionView(*change.mission),
                               ServiceStatus::created);
}

ServiceReply OrchestratorMissionService::list(const std::string& state_filter) {
  const std::optional<StateFilter> filter = StateFilter::parse(state_filter);
  if (!filter) {
    return ServiceReply::failure(ServiceStatus::invalid, "unknown state filter",
                                 {{"query.state", "unknown state '" + state_filter + "'"}});
  }
  json missions = json::array();
  for (const orchestrator::MissionRecord& record : desk_.records()) {
    if (filter->matches(record.report.state_path, record.report.outcome)) {
      missions.push_back(missionSummary(missionView(record)));
    }
  }
  return ServiceReply::success({{"missions", std::move(missions)}});
}

ServiceReply OrchestratorMissionService::get(const std::string& mission_id) {
  const std::uint64_t version = desk_.version();
  {
    std::lock_guard lock(cache_mutex_);
    const auto cached = cache_.find(mission_id);
    if (cached != cache_.end() && cached->second.version == version) return ServiceReply::serialized(cached->second.text);
  }
  // Read after the version: the view is at least as new as the version it is kept under.
  const std::optional<orchestrator::MissionRecord> record = desk_.record(mission_id);
  if (!record) return ServiceReply::failure(ServiceStatus::not_found, "no mission '" + mission_id + "'");
  std::string text = missionView(*record).dump(-1, ' ', false, json::error_handler_t::replace);
  std::lock_guard lock(cache_mutex_);
  cache_[mission_id] = {version, text};
  return ServiceReply::serialized(std::move(text));
}

ServiceReply OrchestratorMissionService::command(const std::string& mission_id, const behaviors::MissionCommand& command) {
  const Result<DeskChange, DeskCode> done = desk_.command(mission_id, command);
  if (!done.ok()) return failureOf(done.status());
  return ServiceReply::success(missionView(*done.value().mission));
}

ServiceReply OrchestratorMissionService::requeue(const std::string& mission_id, const std::string& new_id) {
  if (const std::string error = desk_.journalError(); !error.empty()) {
    return ServiceReply::failure(ServiceStatus::unavailable, "the journal cannot be written: " + error);
  }
  // The world this service runs in may not be the one the mission was
  // accepted in (a restart with another scenario): it is checked again.
  if (const auto record = desk_.record(mission_id); record && options_.requests.world_issues) {
    if (std::vector<FieldIssue> issues = options_.requests.world_issues(record->spec); !issues.empty()) {
      return ServiceReply::failure(ServiceStatus::invalid, "the mission no longer fits the world it would run in",
                                   issues);
    }
  }
  const Result<DeskChange, DeskCode> requeued = desk_.requeue(mission_id, new_id);
  if (!requeued.ok()) return failureOf(requeued.status());
  const DeskChange& change = requeued.value();
  return ServiceReply::success(change.view.is_object() ? change.view : missionView(*change.mission),
                               ServiceStatus::created);
}

EventPage OrchestratorMissionService::events(const std::string& mission_id, std::uint64_t after_id, std::size_t limit) {
  const orchestrator::MissionEventPage logged = desk_.events(mission_id, after_id, limit);
  EventPage page;
  page.found = logged.found;
  page.complete = logged.complete;
  page.events.reserve(logged.events.size());
  for (const orchestrator::MissionLogEvent& event : logged.events) {
    page.events.push_back(
        {event.id, event.mission_id, orchestrator::missionEventTypeName(event.type), event.time_s, event.data});
  }
  return page;
}

ServiceReply OrchestratorMissionService::fleet() {
  json vehicles = json::array();
  for (const orchestrator::FleetEntry& entry : desk_.fleet()) vehicles.push_back(vehicleView(entry));
  return ServiceReply::success({{"vehicles", std::move(vehicles)}});
}

ServiceReply OrchestratorMissionService::vehicle(const std::string& vehicle_id) {
  const std::optional<orchestrator::FleetEntry> entry = desk_.vehicle(vehicle_id);
  if (!entry) return ServiceReply::failure(ServiceStatus::not_found, "no vehicle '" + vehicle_id + "'");
  return ServiceReply::success(vehicleView(*entry));
}

ServiceReply OrchestratorMissionService::health() {
  std::map<std::string, int> missions{{"queued", 0}, {"running", 0}, {"paused", 0}, {"finished", 0}};
  const std::vector<orchestrator::MissionRecord> records = desk_.records();
  for (auto& [group, count] : missions) {
    const StateFilter filter = *StateFilter::parse(group);
    for (const orchestrator::MissionRecord& record : records) {
      if (filter.matches(record.report.state_path, record.report.outcome)) ++count;
    }
  }
  std::map<std::string, int> vehicles{{"alive", 0}, {"lost", 0}, {"unknown", 0}};
  for (const orchestrator::FleetEntry& entry : desk_.fleet()) ++vehicles[orchestrator::vehicleHealthName(entry.health)];
  const orchestrator::DeskHealth desk = desk_.health();
  return ServiceReply::success({{"status", desk.journal_error.empty() ? "ok" : "degraded"},
                                {"time_s", desk.now_s},
                                {"missions", missions},
                                {"vehicles", vehicles},
                                {"journal",
                                 // The file's name only: the directory layout of the host is nobody's business.
                                 {{"path", std::filesystem::path(desk.journal_path).filename().string()},
                                  {"last_event_id", desk.last_event_id},
                                  {"error", desk.journal_error}}}});
}

ServiceReply OrchestratorMissionService::sensors() {
  if (!options_.requests.sensors) return MissionService::sensors();
  return ServiceReply::success(sensorCatalogView(*options_.requests.sensors));
}

ServiceReply OrchestratorMissionService::world() {
  if (options_.world.is_null()) return MissionService::world();
  return ServiceReply::success(options_.world);
}

}  // namespace bondline::api
