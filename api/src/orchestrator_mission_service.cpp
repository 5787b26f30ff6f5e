#include "bondline/api/orchestrator_mission_service.hpp"

#include <algorithm>
#include <set>

#include "bondline/api/mission_view.hpp"

namespace bondline::api {
namespace {

using nlohmann::json;
using orchestrator::JournalEvent;

bool settledStage(const std::string& stage) {
  return stage == "landed" || stage == "idle" || stage == "failed" || stage == "lost";
}

// A finished mission whose vehicles are all down has nothing left to change.
bool settled(const json& view) {
  if (view.value("outcome", "in_progress") == "in_progress") return false;
  if (!view.contains("vehicles") || !view["vehicles"].is_array()) return true;
  return std::all_of(view["vehicles"].begin(), view["vehicles"].end(),
                     [](const json& vehicle) { return settledStage(vehicle.value("stage", "")); });
}

// Interim: the state filter over a stored view (until the service keeps typed records).
bool matchesStateFilter(const json& view, const std::string& filter) {
  const auto parsed = StateFilter::parse(filter);
  const auto state = behaviors::MissionStatePath::fromText(view.value("state", ""));
  const auto outcome = behaviors::missionOutcomeFromName(view.value("outcome", ""));
  return parsed && state && outcome && parsed->matches(*state, *outcome);
}

}  // namespace

behaviors::BehaviorResult<std::unique_ptr<OrchestratorMissionService>> OrchestratorMissionService::create(
    orchestrator::Orchestrator& orchestrator, orchestrator::Journal& journal, OrchestratorServiceOptions options) {
  using Result = behaviors::BehaviorResult<std::unique_ptr<OrchestratorMissionService>>;
  std::vector<FieldIssue> errors = options.sites.validate();
  for (FieldIssue error : behaviors::validateMissionPolicy(options.policy)) {
    error.field = "policy." + error.field;
    errors.push_back(std::move(error));
  }
  if (!(options.progress_interval_s > 0.0)) errors.push_back({"progress_interval_s", "must be > 0"});
  if (!errors.empty()) return Result::failure("mission service: " + joinFieldIssues(errors));
  std::unique_ptr<OrchestratorMissionService> service(
      new OrchestratorMissionService(orchestrator, journal, std::move(options)));
  service->load();
  return Result::success(std::move(service));
}

OrchestratorMissionService::OrchestratorMissionService(orchestrator::Orchestrator& orchestrator,
                                                       orchestrator::Journal& journal,
                                                       OrchestratorServiceOptions options)
    : orchestrator_(orchestrator), journal_(journal), options_(std::move(options)) {
  // Called only from inside orchestrator calls, which all run under mutex_.
  orchestrator_.setTransitionListener(
      [this](const orchestrator::MissionTransitionEvent& event) { pending_transitions_.push_back(event); });
}

OrchestratorMissionService::~OrchestratorMissionService() { orchestrator_.setTransitionListener({}); }

void OrchestratorMissionService::load() {
  std::lock_guard lock(mutex_);
  for (const orchestrator::JournalMission& stored : journal_.missions()) {
    Tracked tracked;
    tracked.request = stored.request;
    tracked.submitted_s = stored.submitted_s;
    tracked.view = stored.view;
    tracked.outcome = stored.outcome;
    tracked.started = stored.started;
    tracked.live = orchestrator_.report(stored.id).has_value();  // re-attached by the caller
    if (tracked.view.is_object() && tracked.view.contains("result")) tracked.result = tracked.view["result"];
    order_.push_back(stored.id);
    missions_[stored.id] = std::move(tracked);
  }
  for (const JournalEvent& stored : journal_.events(0, SIZE_MAX)) {
    publish({stored.id, stored.mission_id, stored.type, stored.time_s, stored.data});
  }
}

void OrchestratorMissionService::publish(MissionEvent event) {
  if (!event.mission_id.empty()) events_by_mission_[event.mission_id].push_back(events_.size());
  events_.push_back(std::move(event));
}

json OrchestratorMissionService::liveView(const std::string& id, Tracked& tracked) const {
  const auto report = orchestrator_.report(id);
  if (!report) return tracked.view;
  return missionView({tracked.request, *report, tracked.submitted_s, tracked.result});
}

std::string OrchestratorMissionService::nextMissionId() const {
  std::size_t number = order_.size() + 1;
  while (missions_.contains("m-" + std::to_string(number))) ++number;
  return "m-" + std::to_string(number);
}

bool OrchestratorMissionService::flush(std::vector<JournalEvent> events, const std::vector<std::string>& touched) {
  ++version_;
  orchestrator::JournalWrite write;
  std::set<std::string> ids(touched.begin(), touched.end());
  // Command events come first: they caused the transitions.
  write.events = std::move(events);
  for (const orchestrator::MissionTransitionEvent& transition : pending_transitions_) {
    write.events.push_back({0, transition.mission_id, "mission.state", transition.time_s,
                            {{"from", transition.from.text()}, {"to", transition.to.text()}}});
    ids.insert(transition.mission_id);
  }
  pending_transitions_.clear();
  std::map<std::string, json> views;
  for (const std::string& id : ids) {
    const auto found = missions_.find(id);
    if (found == missions_.end() || !found->second.live) continue;
    Tracked& tracked = found->second;
    json view = liveView(id, tracked);
    // A change without a transition (a queued mission starting, or aborted in
    // the queue) still shows in the stream.
    const std::string before = tracked.view.value("state", "");
    const std::string after = view.value("state", "");
    const bool transitioned = std::any_of(write.events.begin(), write.events.end(), [&](const JournalEvent& event) {
      return event.mission_id == id && event.type == "mission.state";
    });
    if (before != after && !transitioned) {
      write.events.push_back({0, id, "mission.state", now_s_, {{"from", before}, {"to", after}}});
    }
    const std::string outcome = view.value("outcome", "in_progress");
    const std::optional<json> snapshot = orchestrator_.snapshot(id);
    if (outcome != tracked.outcome && outcome != "in_progress") {
      write.events.push_back({0, id, "mission.finished", now_s_,
                              {{"outcome", outcome}, {"reason", view.value("reason", "")},
                               {"state", view.value("state", "")}}});
    }
    write.updates.push_back({id, view.value("state", ""), outcome, view.value("reason", ""),
                             tracked.started || snapshot.has_value(), view, snapshot.value_or(json()), now_s_});
    views[id] = std::move(view);
  }
  const auto committed = journal_.commit(write);
  if (!committed) {
    journal_error_ = committed.message();
    return false;
  }
  for (std::size_t i = 0; i < write.events.size(); ++i) {
    const JournalEvent& event = write.events[i];
    publish({committed.value()[i], event.mission_id, event.type, event.time_s, event.data});
  }
  for (const auto& update : write.updates) {
    Tracked& tracked = missions_[update.id];
    tracked.view = std::move(views[update.id]);
    tracked.outcome = update.outcome;
    tracked.started = update.started;
  }
  return true;
}

void OrchestratorMissionService::step(double now_s) {
  std::lock_guard lock(mutex_);
  now_s_ = now_s;
  ++version_;
  orchestrator_.update(now_s);
  std::vector<JournalEvent> progress;
  std::vector<std::string> touched;
  for (auto& [id, tracked] : missions_) {
    if (!tracked.live || settled(tracked.view)) continue;
    const json view = liveView(id, tracked);
    const std::string state = view.value("state", "");
    if (state.rfind("cure/", 0) == 0) {
      const double remaining = view["progress"].value("cure_remaining_s", 0.0);
      if (now_s - tracked.last_progress_s >= options_.progress_interval_s &&
          remaining != tracked.last_progress_remaining) {
        tracked.last_progress_s = now_s;
        tracked.last_progress_remaining = remaining;
        progress.push_back({0, id, "mission.progress", now_s,
                            {{"state", state},
                             {"cure_s", view["progress"]["cure_s"]},
                             {"cure_remaining_s", remaining},
                             {"cure_done_fraction", view["progress"]["cure_done_fraction"]}}});
        touched.push_back(id);
      }
    }
    // States that change without a transition (a start from the queue) and
    // vehicle duties (return flights): keep the journal's view current.
    if (view.value("state", "") != tracked.view.value("state", "") ||
        view.value("vehicles", json()) != tracked.view.value("vehicles", json())) {
      touched.push_back(id);
    }
  }
  if (pending_transitions_.empty() && touched.empty()) return;
  // Transitions first, then the progress they led to.
  std::vector<orchestrator::MissionTransitionEvent> transitions = std::move(pending_transitions_);
  pending_transitions_.clear();
  std::vector<JournalEvent> ordered;
  for (const auto& transition : transitions) {
    ordered.push_back({0, transition.mission_id, "mission.state", transition.time_s,
                       {{"from", transition.from.text()}, {"to", transition.to.text()}}});
    touched.push_back(transition.mission_id);
  }
  ordered.insert(ordered.end(), progress.begin(), progress.end());
  flush(std::move(ordered), touched);
}

ServiceReply OrchestratorMissionService::submit(const json& request) {
  std::lock_guard lock(mutex_);
  if (!journal_error_.empty()) {
    return ServiceReply::failure(ServiceStatus::unavailable, "the journal cannot be written: " + journal_error_);
  }
  ParsedMissionRequest parsed = readMissionRequest(
      request, {options_.sites, options_.default_sprayer_id, options_.default_manipulator_id});
  if (parsed.spec.id.empty()) parsed.spec.id = nextMissionId();
  const MissionSpec& spec = parsed.spec;
  const json normalized = missionRequestJson(spec, parsed.site_name);
  if (parsed.errors.empty()) {
    const orchestrator::FleetRegistry& fleet = orchestrator_.fleet();
    const std::vector<orchestrator::FleetEntry> entries = fleet.entries();
    // Only a fleet that has reported can tell a wrong name from a late vehicle.
    if (!entries.empty()) {
      std::string known;
      for (const auto& entry : entries) known += (known.empty() ? "" : ", ") + entry.vehicle_id;
      for (const auto& [field, id] : {std::pair{"sprayer", spec.sprayer_id}, {"manipulator", spec.manipulator_id}}) {
        if (!fleet.find(id)) parsed.errors.push_back({field, "no vehicle '" + id + "' in the fleet (known: " + known + ")"});
      }
    }
    const orchestrator::FleetEntry* manipulator = fleet.find(spec.manipulator_id);
    if (manipulator && manipulator->state) {
      if (auto error = checkCureFitsFlightTime(spec, manipulator->state->remaining_flight_time_s, options_.policy)) {
        parsed.errors.push_back(*error);
      }
    }
  }
  if (!parsed.errors.empty()) {
    return ServiceReply::failure(ServiceStatus::invalid, "the mission request has invalid fields", parsed.errors);
  }
  if (missions_.contains(spec.id)) {
    return ServiceReply::failure(ServiceStatus::conflict, "a mission '" + spec.id + "' exists already");
  }
  behaviors::MissionReport queued;
  queued.id = spec.id;
  queued.now_s = now_s_;
  queued.state_path = behaviors::MissionState::queued;
  queued.cure.cure_s = spec.cure_s;
  queued.cure.remaining_s = spec.cure_s;
  const json initial_view = missionView({normalized, queued, now_s_, nullptr});
  orchestrator::JournalWrite write;
  orchestrator::JournalMission stored;
  stored.id = spec.id;
  stored.sequence = journal_.lastMissionSequence() + 1;
  stored.submitted_s = now_s_;
  stored.request = normalized;
  stored.spec = missionSpecToJson(spec);
  stored.view = initial_view;
  stored.updated_s = now_s_;
  write.new_missions.push_back(stored);
  write.events.push_back({0, spec.id, "mission.submitted", now_s_, {{"request", normalized}}});
  // Write-ahead: the mission is durable before the orchestrator acts on it.
  const auto committed = journal_.commit(write);
  if (!committed) {
    journal_error_ = committed.message();
    return ServiceReply::failure(ServiceStatus::unavailable, "the journal cannot be written: " + journal_error_);
  }
  publish({committed.value()[0], spec.id, "mission.submitted", now_s_, write.events[0].data});
  ++version_;
  Tracked& tracked = missions_[spec.id];
  tracked.request = normalized;
  tracked.submitted_s = now_s_;
  tracked.view = initial_view;
  order_.push_back(spec.id);
  const std::vector<FieldIssue> refused = orchestrator_.submit(spec, now_s_);
  if (!refused.empty()) {
    // Cannot happen with the checks above; if it does, the journal says so.
    const std::string reason = "refused by the orchestrator: " + joinFieldIssues(refused);
    json view = initial_view;
    view["state"] = "failed";
    view["outcome"] = "failed";
    view["reason"] = reason;
    tracked.view = view;
    tracked.outcome = "failed";
    orchestrator::JournalWrite failure;
    failure.updates.push_back({spec.id, "failed", "failed", reason, false, view, nullptr, now_s_});
    failure.events.push_back({0, spec.id, "mission.finished", now_s_, {{"outcome", "failed"}, {"reason", reason}}});
    if (const auto done = journal_.commit(failure)) {
      publish({done.value()[0], spec.id, "mission.finished", now_s_, failure.events[0].data});
    }
    return ServiceReply::failure(ServiceStatus::invalid, reason, refused);
  }
  tracked.live = true;
  if (!flush({}, {spec.id})) {
    return ServiceReply::failure(ServiceStatus::unavailable,
                                 "the mission was accepted but the journal failed afterwards: " + journal_error_);
  }
  return ServiceReply::success(tracked.view, ServiceStatus::created);
}

ServiceReply OrchestratorMissionService::list(const std::string& state_filter) {
  std::lock_guard lock(mutex_);
  if (!state_filter.empty() && !isKnownStateFilter(state_filter)) {
    return ServiceReply::failure(ServiceStatus::invalid, "unknown state filter",
                                 {{"query.state", "unknown state '" + state_filter + "'"}});
  }
  json missions = json::array();
  for (const std::string& id : order_) {
    Tracked& tracked = missions_[id];
    const json view = tracked.live ? liveView(id, tracked) : tracked.view;
    if (matchesStateFilter(view, state_filter)) missions.push_back(missionSummary(view));
  }
  return ServiceReply::success({{"missions", std::move(missions)}});
}

ServiceReply OrchestratorMissionService::get(const std::string& mission_id) {
  std::lock_guard lock(mutex_);
  const auto found = missions_.find(mission_id);
  if (found == missions_.end()) return ServiceReply::failure(ServiceStatus::not_found, "no mission '" + mission_id + "'");
  Tracked& tracked = found->second;
  if (tracked.cached_version != version_) {
    tracked.cached_text = (tracked.live ? liveView(mission_id, tracked) : tracked.view)
                              .dump(-1, ' ', false, json::error_handler_t::replace);
    tracked.cached_version = version_;
  }
  return ServiceReply::serialized(tracked.cached_text);
}

ServiceReply OrchestratorMissionService::command(const std::string& mission_id, const behaviors::MissionCommand& command) {
  std::lock_guard lock(mutex_);
  const auto found = missions_.find(mission_id);
  if (found == missions_.end()) return ServiceReply::failure(ServiceStatus::not_found, "no mission '" + mission_id + "'");
  Tracked& tracked = found->second;
  if (!tracked.live) {
    return ServiceReply::failure(ServiceStatus::conflict, "mission '" + mission_id + "' is " +
                                                              tracked.view.value("state", tracked.outcome) +
                                                              " and no longer run by this service");
  }
  if (!journal_error_.empty()) {
    return ServiceReply::failure(ServiceStatus::unavailable, "the journal cannot be written: " + journal_error_);
  }
  const behaviors::BehaviorStatus done = orchestrator_.command(mission_id, command);
  if (!done) return ServiceReply::failure(ServiceStatus::conflict, done.message());
  const std::string name = behaviors::missionCommandName(command.kind);
  json data = {{"command", name}};
  if (command.kind == behaviors::MissionCommandKind::abort) data["reason"] = command.reason;
  if (!flush({{0, mission_id, "mission.command", now_s_, data}}, {mission_id})) {
    return ServiceReply::failure(ServiceStatus::unavailable,
                                 "the " + name + " was carried out but the journal failed: " + journal_error_);
  }
  return ServiceReply::success(tracked.view);
}

ServiceReply OrchestratorMissionService::setMissionResult(const std::string& mission_id, const json& result) {
  std::lock_guard lock(mutex_);
  const auto found = missions_.find(mission_id);
  if (found == missions_.end()) return ServiceReply::failure(ServiceStatus::not_found, "no mission '" + mission_id + "'");
  found->second.result = result;
  if (!found->second.live) found->second.view["result"] = result;
  if (!flush({{0, mission_id, "mission.result", now_s_, result}}, {mission_id})) {
    return ServiceReply::failure(ServiceStatus::unavailable, "the journal cannot be written: " + journal_error_);
  }
  return ServiceReply::success(found->second.view);
}

EventPage OrchestratorMissionService::events(const std::string& mission_id, std::uint64_t after_id, std::size_t limit) {
  std::lock_guard lock(mutex_);
  EventPage page;
  const Tracked* tracked = nullptr;
  if (!mission_id.empty()) {
    const auto found = missions_.find(mission_id);
    if (found == missions_.end()) {
      page.found = false;
      return page;
    }
    tracked = &found->second;
  }
  if (mission_id.empty()) {
    auto next = std::upper_bound(events_.begin(), events_.end(), after_id,
                                 [](std::uint64_t id, const MissionEvent& event) { return id < event.id; });
    for (; next != events_.end() && page.events.size() < limit; ++next) page.events.push_back(*next);
    return page;
  }
  // One mission's events through its own index: an idle stream costs a lookup, not a scan.
  static const std::vector<std::size_t> kNone;
  const auto indexed = events_by_mission_.find(mission_id);
  const std::vector<std::size_t>& positions = indexed == events_by_mission_.end() ? kNone : indexed->second;
  auto next = std::upper_bound(positions.begin(), positions.end(), after_id,
                               [&](std::uint64_t id, std::size_t position) { return id < events_[position].id; });
  for (; next != positions.end() && page.events.size() < limit; ++next) page.events.push_back(events_[*next]);
  page.complete = tracked->outcome != "in_progress" && next == positions.end();
  return page;
}

ServiceReply OrchestratorMissionService::fleet() {
  std::lock_guard lock(mutex_);
  json vehicles = json::array();
  for (const orchestrator::FleetEntry& entry : orchestrator_.fleet().entries()) vehicles.push_back(vehicleView(entry));
  return ServiceReply::success({{"vehicles", std::move(vehicles)}});
}

ServiceReply OrchestratorMissionService::vehicle(const std::string& vehicle_id) {
  std::lock_guard lock(mutex_);
  const orchestrator::FleetEntry* entry = orchestrator_.fleet().find(vehicle_id);
  if (!entry) return ServiceReply::failure(ServiceStatus::not_found, "no vehicle '" + vehicle_id + "'");
  return ServiceReply::success(vehicleView(*entry));
}

ServiceReply OrchestratorMissionService::health() {
  std::lock_guard lock(mutex_);
  std::map<std::string, int> missions{{"queued", 0}, {"running", 0}, {"paused", 0}, {"finished", 0}};
  for (const std::string& id : order_) {
    Tracked& tracked = missions_[id];
    const json view = tracked.live ? liveView(id, tracked) : tracked.view;
    for (const char* group : {"queued", "running", "paused", "finished"}) {
      if (matchesStateFilter(view, group)) ++missions[group];
    }
  }
  std::map<std::string, int> vehicles{{"alive", 0}, {"lost", 0}, {"unknown", 0}};
  for (const auto& entry : orchestrator_.fleet().entries()) ++vehicles[orchestrator::vehicleHealthName(entry.health)];
  return ServiceReply::success({{"status", journal_error_.empty() ? "ok" : "degraded"},
                                {"time_s", now_s_},
                                {"missions", missions},
                                {"vehicles", vehicles},
                                {"journal",
                                 {{"path", journal_.path()},
                                  {"last_event_id", events_.empty() ? 0 : events_.back().id},
                                  {"error", journal_error_}}}});
}

}  // namespace bondline::api
