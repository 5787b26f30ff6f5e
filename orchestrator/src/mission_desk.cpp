#include "bondline/orchestrator/mission_desk.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <sstream>
#include <tuple>

#include "bondline/core/logging.hpp"

namespace bondline::orchestrator {
namespace {

const logging::Logger kLog(logging::Component::orchestrator);

// A journaled event as the log shows it: an end at info, submissions,
// commands, progress and results (their data) at debug. Transitions are the
// orchestrator's lines (it logs every one, with or without a desk).
void logEvent(const JournalEvent& event, std::uint64_t id) {
  if (event.type == missionEventTypeName(MissionEventType::state)) return;
  const logging::Context context{event.mission_id, {}};
  const std::string prefix = "event " + std::to_string(id) + " " + event.type;
  if (event.type == missionEventTypeName(MissionEventType::finished) && event.data.is_object()) {
    const std::string reason = event.data.value("reason", "");
    kLog.info(prefix + ": " + event.data.value("outcome", "") + (reason.empty() ? "" : " (" + reason + ")"), context);
  } else if (kLog.enabled(logging::Level::debug)) {
    kLog.debug(prefix + " " + event.data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), context);
  }
}

void logJournalFailure(const std::string& message) { kLog.error("the journal cannot be written: " + message); }

using behaviors::MissionOutcome;
using behaviors::MissionState;
using behaviors::MissionStatePath;
using nlohmann::json;

constexpr std::array<std::pair<MissionEventType, const char*>, 7> kEventTypeNames{{
    {MissionEventType::submitted, "mission.submitted"},
    {MissionEventType::state, "mission.state"},
    {MissionEventType::command, "mission.command"},
    {MissionEventType::progress, "mission.progress"},
    {MissionEventType::result, "mission.result"},
    {MissionEventType::finished, "mission.finished"},
    {MissionEventType::interrupted, "mission.interrupted"},
}};

std::string number(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

JournalEvent journalEvent(const std::string& mission_id, MissionEventType type, double time_s, json data) {
  return {0, mission_id, missionEventTypeName(type), time_s, std::move(data)};
}

JournalEvent stateEvent(const std::string& mission_id, double time_s, MissionStatePath from, MissionStatePath to) {
  return journalEvent(mission_id, MissionEventType::state, time_s, {{"from", from.text()}, {"to", to.text()}});
}

bool sameDuties(const std::vector<behaviors::VehicleDuty>& a, const std::vector<behaviors::VehicleDuty>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const auto& x, const auto& y) {
    return x.vehicle_id == y.vehicle_id && x.role == y.role && x.stage == y.stage;
  });
}

}  // namespace

const char* missionEventTypeName(MissionEventType type) {
  for (const auto& [candidate, name] : kEventTypeNames) {
    if (candidate == type) return name;
  }
  return "";
}

std::optional<MissionEventType> missionEventTypeFromName(std::string_view name) {
  for (const auto& [type, candidate] : kEventTypeNames) {
    if (name == candidate) return type;
  }
  return std::nullopt;
}

std::optional<FieldIssue> checkCureFitsFlightTime(const MissionSpec& spec, double remaining_flight_time_s,
                                                  const behaviors::MissionPolicy& policy) {
  if (!std::isfinite(remaining_flight_time_s)) return std::nullopt;
  const double needed = (policy.approach_estimate_s + policy.contact_estimate_s + spec.cure_s +
                         policy.detach_estimate_s + policy.land_estimate_s) *
                        (1.0 + policy.battery_margin);
  if (needed <= remaining_flight_time_s) return std::nullopt;
  return FieldIssue{"cure_s", "a cure of " + number(spec.cure_s) + " s needs about " + number(std::round(needed)) +
                                  " s of flight with the approach, detach, landing and margin; manipulator '" +
                                  spec.manipulator_id + "' has " + number(std::round(remaining_flight_time_s)) +
                                  " s left"};
}

// One mission as the desk keeps it: what was asked, and what the journal
// holds of it (the last commit), which is all there is of a journal-only one.
struct MissionDesk::Tracked {
  MissionSpec spec;
  std::optional<std::string> site_name;  // the named site the request gave (none: coordinates)
  json request_view;
  double submitted_s = 0.0;
  bool live = false;
  bool started = false;
  MissionStatePath journaled_state = MissionState::queued;
  MissionOutcome journaled_outcome = MissionOutcome::in_progress;
  std::string journaled_reason;
  std::vector<behaviors::VehicleDuty> journaled_vehicles;
  json stored_view;  // journal-only missions
  double last_progress_s = -1e300;
  double last_progress_remaining = -1.0;
  json result;

  // A finished mission whose vehicles are all down has nothing left to change.
  bool settled() const {
    return journaled_outcome != MissionOutcome::in_progress &&
           std::all_of(journaled_vehicles.begin(), journaled_vehicles.end(),
                       [](const behaviors::VehicleDuty& duty) { return behaviors::dutySettled(duty.stage); });
  }
};

Result<std::unique_ptr<MissionDesk>, DeskCode> MissionDesk::create(Orchestrator& orchestrator, Journal& journal,
                                                                   MissionDeskOptions options) {
  std::vector<FieldIssue> issues = prefixFieldIssues(behaviors::validateMissionPolicy(options.policy), "policy");
  if (!(options.progress_interval_s > 0.0)) issues.push_back({"progress_interval_s", "must be > 0"});
  if (!issues.empty()) return failure(DeskCode::invalid, "mission service: " + joinFieldIssues(issues), issues);
  std::unique_ptr<MissionDesk> desk(new MissionDesk(orchestrator, journal, std::move(options)));
  if (Status<DeskCode> loaded = desk->load(); !loaded) return loaded;
  return desk;
}

MissionDesk::MissionDesk(Orchestrator& orchestrator, Journal& journal, MissionDeskOptions options)
    : orchestrator_(orchestrator), journal_(journal), options_(std::move(options)) {
  // Called only from inside orchestrator calls, which all run under mutex_.
  orchestrator_.setTransitionListener(
      [this](const MissionTransitionEvent& event) { pending_transitions_.push_back(event); });
}

MissionDesk::~MissionDesk() { orchestrator_.setTransitionListener({}); }

Status<DeskCode> MissionDesk::load() {
  std::lock_guard lock(mutex_);
  for (const JournalMission& stored : journal_.missions()) {
    auto tracked = std::make_unique<Tracked>();
    if (!missionSpecFromJson(stored.spec, tracked->spec).empty()) tracked->spec.id = stored.id;
    tracked->request_view = stored.request;
    // The journaled request names the site as the client gave it ({"name": ...}, null for coordinates).
    const json* site = stored.request.is_object() && stored.request.contains("site") ? &stored.request["site"] : nullptr;
    if (site && site->is_object() && site->contains("name") && (*site)["name"].is_string()) {
      tracked->site_name = (*site)["name"].get<std::string>();
    }
    tracked->submitted_s = stored.submitted_s;
    tracked->stored_view = stored.view;
    tracked->started = stored.started;
    tracked->journaled_reason = stored.reason;
    const auto state = MissionStatePath::fromText(stored.state);
    const auto outcome = behaviors::missionOutcomeFromName(stored.outcome);
    if (!state || !outcome) {
      return failure(DeskCode::unavailable, "journal " + journal_.path() + ": mission '" + stored.id +
                                            "' has a state or outcome this version does not know ('" +
                                            stored.state + "', '" + stored.outcome + "')");
    }
    tracked->journaled_state = *state;
    tracked->journaled_outcome = *outcome;
    tracked->live = orchestrator_.report(stored.id).has_value();  // re-attached or requeued by the caller
    if (tracked->live && tracked->started) started_live_.insert(stored.id);
    order_.push_back(stored.id);
    missions_[stored.id] = std::move(tracked);
  }
  for (const JournalEvent& stored : journal_.events(0, SIZE_MAX)) {
    if (!missionEventTypeFromName(stored.type)) {
      return failure(DeskCode::unavailable, "journal " + journal_.path() + ": event " + std::to_string(stored.id) +
                                            " has a type this version does not know ('" + stored.type + "')");
    }
    publish(stored, stored.id);
    // The latest result of a mission is its result.
    const auto found = missions_.find(stored.mission_id);
    if (found != missions_.end() && stored.type == missionEventTypeName(MissionEventType::result)) {
      found->second->result = stored.data;
    }
  }
  return {};
}

void MissionDesk::publish(const JournalEvent& stored, std::uint64_t id) {
  MissionLogEvent event;
  event.id = id;
  event.mission_id = stored.mission_id;
  event.type = missionEventTypeFromName(stored.type).value_or(MissionEventType::state);
  event.time_s = stored.time_s;
  event.data = stored.data;
  if (event.type == MissionEventType::state && event.data.is_object()) {
    event.from = MissionStatePath::fromText(event.data.value("from", "")).value_or(MissionStatePath());
    event.to = MissionStatePath::fromText(event.data.value("to", "")).value_or(MissionStatePath());
  }
  if (!event.mission_id.empty()) events_by_mission_[event.mission_id].push_back(events_.size());
  events_.push_back(std::move(event));
}

MissionRecord MissionDesk::recordOf(const std::string& id, const Tracked& tracked) const {
  MissionRecord record;
  record.id = id;
  record.spec = tracked.spec;
  record.submitted_s = tracked.submitted_s;
  record.live = tracked.live;
  record.started = tracked.started;
  record.request_view = tracked.request_view;
  record.result = tracked.result;
  if (tracked.live) {
    if (auto report = orchestrator_.report(id)) {
      record.report = std::move(*report);
      return record;
    }
  }
  record.report.id = id;
  record.report.now_s = now_s_;
  record.report.state_path = tracked.journaled_state;
  record.report.outcome = tracked.journaled_outcome;
  record.report.reason = tracked.journaled_reason;
  record.report.vehicles = tracked.journaled_vehicles;
  record.stored_view = tracked.stored_view;
  return record;
}

json MissionDesk::viewOf(const MissionRecord& record) const {
  return options_.presenter ? options_.presenter->view(record) : json();
}

std::string MissionDesk::nextMissionId() const {
  std::size_t number = order_.size() + 1;
  while (missions_.contains("m-" + std::to_string(number))) ++number;
  return "m-" + std::to_string(number);
}

bool MissionDesk::flush(std::vector<JournalEvent> events, const std::vector<std::string>& touched,
                        json* view_of_first) {
  ++version_;
  JournalWrite write;
  std::set<std::string> ids(touched.begin(), touched.end());
  // Command events come first: they caused the transitions.
  write.events = std::move(events);
  for (const MissionTransitionEvent& transition : pending_transitions_) {
    write.events.push_back(stateEvent(transition.mission_id, transition.time_s, transition.from, transition.to));
    ids.insert(transition.mission_id);
  }
  pending_transitions_.clear();
  std::vector<std::pair<Tracked*, behaviors::MissionReport>> changed;
  for (const std::string& id : ids) {
    const auto found = missions_.find(id);
    if (found == missions_.end() || !found->second->live) continue;
    Tracked& tracked = *found->second;
    MissionRecord record = recordOf(id, tracked);
    const behaviors::MissionReport& report = record.report;
    // A change without a transition (a queued mission starting, or aborted in
    // the queue) still shows in the log.
    const bool transitioned = std::any_of(write.events.begin(), write.events.end(), [&](const JournalEvent& event) {
      return event.mission_id == id && event.type == missionEventTypeName(MissionEventType::state);
    });
    if (report.state_path != tracked.journaled_state && !transitioned) {
      write.events.push_back(stateEvent(id, now_s_, tracked.journaled_state, report.state_path));
    }
    const std::optional<json> snapshot = orchestrator_.snapshot(id);
    if (report.outcome != tracked.journaled_outcome && report.outcome != MissionOutcome::in_progress) {
      write.events.push_back(journalEvent(id, MissionEventType::finished, now_s_,
                                          {{"outcome", behaviors::missionOutcomeName(report.outcome)},
                                           {"reason", report.reason},
                                           {"state", report.state_path.text()}}));
    }
    record.started = tracked.started || snapshot.has_value();
    write.updates.push_back({id, report.state_path.text(), behaviors::missionOutcomeName(report.outcome), report.reason,
                             record.started, viewOf(record), snapshot.value_or(json()), now_s_});
    changed.emplace_back(&tracked, report);
  }
  const auto staged = journal_.stage(write);
  if (!staged) {
    journal_error_ = staged.message();
    logJournalFailure(journal_error_);
    return false;
  }
  for (std::size_t i = 0; i < write.events.size(); ++i) {
    publish(write.events[i], staged.value().event_ids[i]);
    logEvent(write.events[i], staged.value().event_ids[i]);
  }
  for (std::size_t i = 0; i < changed.size(); ++i) {
    Tracked& tracked = *changed[i].first;
    const behaviors::MissionReport& report = changed[i].second;
    tracked.journaled_state = report.state_path;
    tracked.journaled_outcome = report.outcome;
    tracked.journaled_reason = report.reason;
    tracked.journaled_vehicles = report.vehicles;
    tracked.started = write.updates[i].started;
    if (tracked.started && tracked.live) started_live_.insert(write.updates[i].id);
    if (view_of_first && !touched.empty() && write.updates[i].id == touched.front()) {
      *view_of_first = std::move(write.updates[i].view);
    }
  }
  return true;
}

bool MissionDesk::awaitDurable(std::unique_lock<std::mutex>& lock) const {
  const std::uint64_t ticket = journal_.stagedTicket();
  lock.unlock();
  const Status<JournalCode> durable = journal_.waitDurable(ticket);
  if (durable) return true;
  lock.lock();
  if (journal_error_.empty()) journal_error_ = durable.message();
  lock.unlock();
  return false;
}

template <typename Value>
Result<Value, DeskCode> MissionDesk::onceDurable(std::unique_lock<std::mutex>& lock, Result<Value, DeskCode> result) {
  if (awaitDurable(lock)) return result;
  std::lock_guard relock(mutex_);
  return failure(DeskCode::unavailable, "the journal could not make the change durable: " + journal_error_);
}

Status<OrchestratorCode> MissionDesk::step(double now_s) {
  std::unique_lock lock(mutex_);
  const std::uint64_t staged_before = journal_.stagedTicket();  // every write is staged under this lock
  Status<OrchestratorCode> updated = stepStaged(now_s);
  // The loop goes on once its own writes are durable, as before group commit;
  // the HTTP threads are not held up meanwhile (the lock is free).
  if (journal_.stagedTicket() != staged_before) std::ignore = awaitDurable(lock);
  return updated;
}

Status<OrchestratorCode> MissionDesk::stepStaged(double now_s) {
  now_s_ = now_s;
  ++version_;
  Status<OrchestratorCode> updated = orchestrator_.update(now_s);
  std::vector<JournalEvent> progress;
  std::vector<std::string> touched;
  // A mission still queued changes only by leaving the queue: while nothing
  // left it, the queued ones need no look (thousands may wait).
  const bool queue_moved = orchestrator_.leftQueueCount() != left_queue_seen_;
  left_queue_seen_ = orchestrator_.leftQueueCount();
  const auto look = [&](const std::string& id, Tracked& tracked_mission) {
    Tracked* tracked = &tracked_mission;
    const std::optional<behaviors::MissionReport> report = orchestrator_.report(id);
    if (!report) return;
    if (report->state_path.in(behaviors::MissionPhase::cure)) {
      const double remaining = behaviors::cureRemaining(*report);
      if (now_s - tracked->last_progress_s >= options_.progress_interval_s &&
          remaining != tracked->last_progress_remaining) {
        tracked->last_progress_s = now_s;
        tracked->last_progress_remaining = remaining;
        progress.push_back(journalEvent(id, MissionEventType::progress, now_s,
                                        {{"state", report->state_path.text()},
                                         {"cure_s", report->cure.cure_s},
                                         {"cure_remaining_s", remaining},
                                         {"cure_done_fraction", behaviors::cureDoneFraction(*report)}}));
        touched.push_back(id);
      }
    }
    // States that change without a transition (a start from the queue) and
    // vehicle duties (return flights): keep the journal's record current.
    if (report->state_path != tracked->journaled_state || !sameDuties(report->vehicles, tracked->journaled_vehicles)) {
      touched.push_back(id);
    }
  };
  if (queue_moved) {
    for (auto& [id, tracked] : missions_) {
      if (tracked->live && !tracked->settled()) look(id, *tracked);
    }
  } else {
    // Both in id order, so the progress events come in the same order either way.
    for (auto next = started_live_.begin(); next != started_live_.end();) {
      Tracked& tracked = *missions_.at(*next);
      if (tracked.settled()) {
        next = started_live_.erase(next);  // nothing left to change
        continue;
      }
      look(*next, tracked);
      ++next;
    }
  }
  if (pending_transitions_.empty() && touched.empty()) return updated;
  // Transitions first, then the progress they led to.
  std::vector<JournalEvent> ordered;
  for (const MissionTransitionEvent& transition : pending_transitions_) {
    ordered.push_back(stateEvent(transition.mission_id, transition.time_s, transition.from, transition.to));
    touched.push_back(transition.mission_id);
  }
  pending_transitions_.clear();
  ordered.insert(ordered.end(), progress.begin(), progress.end());
  // A failed write is kept in journal_error_: health() shows it and every later change is refused with it.
  std::ignore = flush(std::move(ordered), touched);
  return updated;
}

std::vector<FieldIssue> MissionDesk::fleetIssues(const MissionSpec& spec) const {
  std::vector<FieldIssue> issues;
  const FleetRegistry& fleet = orchestrator_.fleet();
  const std::vector<FleetEntry> entries = fleet.entries();
  // Only a fleet that has reported can tell a wrong name from a late vehicle.
  if (!entries.empty()) {
    std::string known;
    for (const FleetEntry& entry : entries) known += (known.empty() ? "" : ", ") + entry.vehicle_id;
    for (const auto& [field, id] : {std::pair{"sprayer", spec.sprayer_id}, {"manipulator", spec.manipulator_id}}) {
      if (!fleet.find(id)) issues.push_back({field, "no vehicle '" + id + "' in the fleet (known: " + known + ")"});
    }
  }
  const FleetEntry* manipulator = fleet.find(spec.manipulator_id);
  if (manipulator && manipulator->state) {
    if (auto issue = checkCureFitsFlightTime(spec, manipulator->state->remaining_flight_time_s, options_.policy)) {
      issues.push_back(*issue);
    }
  }
  return issues;
}

Result<DeskChange, DeskCode> MissionDesk::submit(MissionSpec spec, const std::optional<std::string>& site_name) {
  std::unique_lock lock(mutex_);
  return onceDurable(lock, submitStaged(std::move(spec), site_name));
}

Result<DeskChange, DeskCode> MissionDesk::requeue(const std::string& mission_id, const std::string& new_id) {
  std::unique_lock lock(mutex_);
  const auto found = missions_.find(mission_id);
  if (found == missions_.end()) return failure(DeskCode::not_found, "no mission '" + mission_id + "'");
  const Tracked& interrupted = *found->second;
  const MissionRecord record = recordOf(mission_id, interrupted);
  if (record.report.outcome != MissionOutcome::interrupted) {
    return failure(DeskCode::conflict, "only an interrupted mission can be re-queued; '" + mission_id + "' is " +
                                           (record.report.outcome == MissionOutcome::in_progress
                                                ? std::string("still in progress")
                                                : std::string(behaviors::missionOutcomeName(record.report.outcome))));
  }
  MissionSpec spec = record.spec;
  spec.id = new_id;
  if (spec.id.empty()) {
    for (int attempt = 1; spec.id.empty() || missions_.contains(spec.id); ++attempt) {
      spec.id = mission_id + "-r" + std::to_string(attempt);
    }
  }
  return onceDurable(lock, submitStaged(std::move(spec), interrupted.site_name, mission_id));
}

Result<DeskChange, DeskCode> MissionDesk::submitStaged(MissionSpec spec, const std::optional<std::string>& site_name,
                                                       const std::string& requeued_from) {
  if (!journal_error_.empty()) return failure(DeskCode::unavailable, "the journal cannot be written: " + journal_error_);
  if (spec.id.empty()) spec.id = nextMissionId();
  std::vector<FieldIssue> issues = validateMissionSpec(spec);
  if (issues.empty()) issues = fleetIssues(spec);
  if (!issues.empty()) return failure(DeskCode::invalid, "the mission request has invalid fields", std::move(issues));
  const std::string id = spec.id;
  if (missions_.contains(id)) return failure(DeskCode::conflict, "a mission '" + id + "' exists already");

  auto owned = std::make_unique<Tracked>();
  Tracked& tracked = *owned;
  tracked.spec = spec;
  tracked.site_name = site_name;
  tracked.request_view = options_.presenter ? options_.presenter->request(spec, site_name) : json();
  if (!requeued_from.empty() && tracked.request_view.is_object()) tracked.request_view["requeued_from"] = requeued_from;
  tracked.submitted_s = now_s_;
  // The mission as it waits in the queue, for the journal's first view of it.
  MissionRecord queued;
  queued.id = id;
  queued.spec = spec;
  queued.submitted_s = now_s_;
  queued.live = true;
  queued.request_view = tracked.request_view;
  queued.report.id = id;
  queued.report.now_s = now_s_;
  queued.report.state_path = MissionState::queued;
  queued.report.cure.cure_s = spec.cure_s;
  queued.report.cure.remaining_s = spec.cure_s;

  JournalWrite write;
  JournalMission stored;
  stored.id = id;
  stored.sequence = journal_.lastMissionSequence() + 1;
  stored.submitted_s = now_s_;
  stored.request = tracked.request_view;
  stored.spec = missionSpecToJson(spec);
  stored.view = viewOf(queued);
  stored.updated_s = now_s_;
  write.new_missions.push_back(std::move(stored));
  write.events.push_back(journalEvent(id, MissionEventType::submitted, now_s_, {{"request", tracked.request_view}}));
  // Write-ahead: the mission is in the journal before the orchestrator acts
  // on it. It is durable before anything leaves the process: before the answer
  // (submit waits), before any reader is answered (they wait too), before any
  // goal is sent (a goal is committed, and the WAL is synced in order).
  const auto staged = journal_.stage(write);
  if (!staged) {
    journal_error_ = staged.message();
    logJournalFailure(journal_error_);
    return failure(DeskCode::unavailable, "the journal cannot be written: " + journal_error_);
  }
  publish(write.events[0], staged.value().event_ids[0]);
  logEvent(write.events[0], staged.value().event_ids[0]);
  ++version_;
  order_.push_back(id);
  missions_[id] = std::move(owned);

  const std::vector<FieldIssue> refused = orchestrator_.submit(spec, now_s_);
  if (!refused.empty()) {
    // Cannot happen with the checks above; if it does, the journal says so.
    const std::string reason = "refused by the orchestrator: " + joinFieldIssues(refused);
    MissionRecord failed = queued;
    failed.report.state_path = MissionState::failed;
    failed.report.outcome = MissionOutcome::failed;
    failed.report.reason = reason;
    tracked.stored_view = viewOf(failed);
    tracked.journaled_state = MissionState::failed;
    tracked.journaled_outcome = MissionOutcome::failed;
    tracked.journaled_reason = reason;
    JournalWrite failure_write;
    failure_write.updates.push_back({id, "failed", "failed", reason, false, tracked.stored_view, nullptr, now_s_});
    failure_write.events.push_back(journalEvent(id, MissionEventType::finished, now_s_,
                                                {{"outcome", "failed"}, {"reason", reason}}));
    if (const auto done = journal_.stage(failure_write)) {
      publish(failure_write.events[0], done.value().event_ids[0]);
      logEvent(failure_write.events[0], done.value().event_ids[0]);
    } else {
      journal_error_ = done.message();  // as any failed write: the health endpoint and later changes see it
      logJournalFailure(journal_error_);
    }
    return failure(DeskCode::invalid, reason, refused);
  }
  tracked.live = true;
  if (orchestrator_.queued(id) && pending_transitions_.empty()) {
    // Still waiting in the queue: the journaled row and view are the mission
    // as it is (the common case under load: no second write, no second view).
    return DeskChange{id, recordOf(id, tracked), std::move(write.new_missions.front().view)};
  }
  json view;
  if (!flush({}, {id}, &view)) {
    return failure(DeskCode::unavailable, "the mission was accepted but the journal failed afterwards: " + journal_error_);
  }
  return DeskChange{id, recordOf(id, tracked), std::move(view)};
}

Result<DeskChange, DeskCode> MissionDesk::command(const std::string& mission_id, const behaviors::MissionCommand& command) {
  std::unique_lock lock(mutex_);
  return onceDurable(lock, commandStaged(mission_id, command));
}

Result<DeskChange, DeskCode> MissionDesk::commandStaged(const std::string& mission_id,
                                                        const behaviors::MissionCommand& command) {
  const auto found = missions_.find(mission_id);
  if (found == missions_.end()) return failure(DeskCode::not_found, "no mission '" + mission_id + "'");
  Tracked& tracked = *found->second;
  if (!tracked.live) {
    const std::string state = tracked.journaled_state.text();
    return failure(DeskCode::conflict, "mission '" + mission_id + "' is " +
                                           (state.empty() ? behaviors::missionOutcomeName(tracked.journaled_outcome) : state) +
                                           " and no longer run by this service");
  }
  if (!journal_error_.empty()) {
    return failure(DeskCode::unavailable, "the journal cannot be written: " + journal_error_);
  }
  // Whatever the orchestrator refuses (the mission exists: checked above) is a conflict with its state.
  const Status<OrchestratorCode> done = orchestrator_.command(mission_id, command);
  if (!done) return failure(DeskCode::conflict, done.message());
  const std::string name = behaviors::missionCommandName(command.kind);
  json data = {{"command", name}};
  if (command.kind == behaviors::MissionCommandKind::abort) data["reason"] = command.reason;
  json view;
  if (!flush({journalEvent(mission_id, MissionEventType::command, now_s_, data)}, {mission_id}, &view)) {
    return failure(DeskCode::unavailable, "the " + name + " was carried out but the journal failed: " + journal_error_);
  }
  return DeskChange{mission_id, recordOf(mission_id, tracked), std::move(view)};
}

Result<DeskChange, DeskCode> MissionDesk::setResult(const std::string& mission_id, json result) {
  std::unique_lock lock(mutex_);
  return onceDurable(lock, setResultStaged(mission_id, std::move(result)));
}

Result<DeskChange, DeskCode> MissionDesk::setResultStaged(const std::string& mission_id, json result) {
  const auto found = missions_.find(mission_id);
  if (found == missions_.end()) return failure(DeskCode::not_found, "no mission '" + mission_id + "'");
  found->second->result = result;
  if (!flush({journalEvent(mission_id, MissionEventType::result, now_s_, std::move(result))}, {mission_id})) {
    return failure(DeskCode::unavailable, "the journal cannot be written: " + journal_error_);
  }
  return DeskChange{mission_id, recordOf(mission_id, *found->second), nullptr};
}

std::optional<MissionRecord> MissionDesk::record(const std::string& mission_id) const {
  std::unique_lock lock(mutex_);
  std::optional<MissionRecord> record;
  if (const auto found = missions_.find(mission_id); found != missions_.end()) record = recordOf(mission_id, *found->second);
  std::ignore = awaitDurable(lock);  // what it shows is durable before anyone sees it (a failure shows in health)
  return record;
}

std::vector<MissionRecord> MissionDesk::records() const {
  std::unique_lock lock(mutex_);
  std::vector<MissionRecord> records;
  records.reserve(order_.size());
  for (const std::string& id : order_) records.push_back(recordOf(id, *missions_.at(id)));
  std::ignore = awaitDurable(lock);
  return records;
}

MissionEventPage MissionDesk::events(const std::string& mission_id, std::uint64_t after_id, std::size_t limit) const {
  std::unique_lock lock(mutex_);
  MissionEventPage page = eventsStaged(mission_id, after_id, limit);
  std::ignore = awaitDurable(lock);
  return page;
}

MissionEventPage MissionDesk::eventsStaged(const std::string& mission_id, std::uint64_t after_id,
                                           std::size_t limit) const {
  MissionEventPage page;
  if (mission_id.empty()) {
    auto next = std::upper_bound(events_.begin(), events_.end(), after_id,
                                 [](std::uint64_t id, const MissionLogEvent& event) { return id < event.id; });
    for (; next != events_.end() && page.events.size() < limit; ++next) page.events.push_back(*next);
    return page;
  }
  const auto found = missions_.find(mission_id);
  if (found == missions_.end()) {
    page.found = false;
    return page;
  }
  // One mission's events through its own index: an idle stream costs a lookup, not a scan.
  static const std::vector<std::size_t> kNone;
  const auto indexed = events_by_mission_.find(mission_id);
  const std::vector<std::size_t>& positions = indexed == events_by_mission_.end() ? kNone : indexed->second;
  auto next = std::upper_bound(positions.begin(), positions.end(), after_id,
                               [&](std::uint64_t id, std::size_t position) { return id < events_[position].id; });
  for (; next != positions.end() && page.events.size() < limit; ++next) page.events.push_back(events_[*next]);
  page.complete = found->second->journaled_outcome != MissionOutcome::in_progress && next == positions.end();
  return page;
}

std::vector<FleetEntry> MissionDesk::fleet() const {
  std::lock_guard lock(mutex_);
  return orchestrator_.fleet().entries();
}

std::optional<FleetEntry> MissionDesk::vehicle(const std::string& vehicle_id) const {
  std::lock_guard lock(mutex_);
  const FleetEntry* entry = orchestrator_.fleet().find(vehicle_id);
  if (!entry) return std::nullopt;
  return *entry;
}

DeskHealth MissionDesk::health() const {
  std::unique_lock lock(mutex_);
  DeskHealth health{now_s_, journal_.path(), journal_error_, events_.empty() ? 0 : events_.back().id};
  if (!awaitDurable(lock)) {
    std::lock_guard relock(mutex_);
    health.journal_error = journal_error_;
  }
  return health;
}

bool MissionDesk::hasWork() const {
  std::lock_guard lock(mutex_);
  return std::any_of(missions_.begin(), missions_.end(),
                     [](const auto& entry) { return entry.second->live && !entry.second->settled(); });
}

std::string MissionDesk::journalError() const {
  std::lock_guard lock(mutex_);
  return journal_error_;
}

}  // namespace bondline::orchestrator
