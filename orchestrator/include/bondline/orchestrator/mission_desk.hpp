#pragma once
// The mission service without HTTP: takes typed missions and commands, runs
// them on the orchestrator, keeps the event log, and journals every change
// before anyone can see it. The HTTP API (api/orchestrator_mission_service.hpp)
// only translates requests to these calls and records to JSON views; the run
// loops of `bondline serve` and in-process code use it directly, typed.
//
// Threads: the HTTP threads call submit/command/records/events..., the run
// loop calls step(now) instead of Orchestrator::update(now). They share the
// orchestrator through ONE MUTEX, not a command queue: a command's answer is
// the state machine's own verdict (done or conflict and the mission as it is
// afterwards), given at once under the lock, whereas a queue would make every
// request wait for the loop's next tick (and hang while the loop is slow or
// stopped). Everything done under the lock is short: the machine's steps,
// non-blocking link writes and one journal commit.
//
// Journal order (write-ahead): a submitted mission is in the journal before
// the orchestrator sees it; goals are committed (durable) before they leave
// (JournalingVehicleLink, which the caller puts between the orchestrator and
// the bus); transitions, commands and progress are journaled, with the
// missions' snapshots, before any caller can see them (in a record, in the
// event log). If the journal fails, submit and command answer `unavailable`,
// health carries the error, and the loop keeps stepping so the vehicles stay
// commanded.
//
// Group commit: under the lock a change is only staged in the journal (no
// fsync); the call then lets go of the lock and waits until the journal has
// synced it (Journal::waitDurable), so the fsync of one batch serves every
// request that waits at the same time. Every call that answers a caller --
// the changes and the reads alike -- waits so before it returns: nothing a
// caller is shown, no 201, no event, is ever lost by a crash. A read waits
// only while writes are being synced (otherwise at once).
//
// Missions the journal knows but the orchestrator does not run (finished, or
// `interrupted` before a restart) are kept as the journal last saw them. The
// desk takes the orchestrator's transition listener for itself; once it exists
// nothing else may call the orchestrator (step() replaces update(), commands go
// through the desk), or the journal and the lock are bypassed.
#include <atomic>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "bondline/behaviors/behavior_result.hpp"
#include "bondline/behaviors/mission_command.hpp"
#include "bondline/behaviors/mission_policy.hpp"
#include "bondline/behaviors/mission_report.hpp"
#include "bondline/core/field_issue.hpp"
#include "bondline/core/mission_spec.hpp"
#include "bondline/orchestrator/fleet_registry.hpp"
#include "bondline/orchestrator/journal.hpp"
#include "bondline/orchestrator/orchestrator.hpp"

namespace bondline::orchestrator {

enum class MissionEventType { submitted, state, command, progress, result, finished, interrupted };

// "mission.submitted", "mission.state", ...: the type as streams and the journal name it.
const char* missionEventTypeName(MissionEventType type);
std::optional<MissionEventType> missionEventTypeFromName(std::string_view name);

// One entry of the desk's event log. Ids strictly increase across the whole
// desk and are never reused (they continue across restarts on one journal).
struct MissionLogEvent {
  std::uint64_t id = 0;
  std::string mission_id;
  MissionEventType type = MissionEventType::state;
  double time_s = 0.0;  // mission time
  nlohmann::json data = nlohmann::json::object();  // what streams and the journal carry
  // type == state: the transition, typed (data has it as text).
  behaviors::MissionStatePath from;
  behaviors::MissionStatePath to;
};

struct MissionEventPage {
  bool found = true;                  // false: no such mission
  std::vector<MissionLogEvent> events;  // id > after_id, oldest first
  // For one mission's events: the mission has ended and `events` reaches its
  // last event.
  bool complete = false;
};

// What the desk knows of one mission.
struct MissionRecord {
  std::string id;
  MissionSpec spec;  // journal-only missions: as journaled (the id alone if that did not read)
  double submitted_s = 0.0;
  bool live = false;  // run by this orchestrator
  // Live: the machine's report (a queued one while it waits). Journal-only:
  // the state, outcome and reason the journal holds.
  behaviors::MissionReport report;
  bool started = false;  // left the queue: its vehicles were allocated
  nlohmann::json request_view;  // the request as clients were shown it, as journaled
  nlohmann::json stored_view;   // journal-only: the view the journal last stored, to show as it was
  nlohmann::json result;        // measured details the run loop posted; null until then
};

// How records look outside the process (the API's views), for the journal's
// request and view columns, which a restarted service shows for missions it
// no longer runs.
class MissionPresenter {
 public:
  virtual ~MissionPresenter() = default;
  virtual nlohmann::json request(const MissionSpec& spec, const std::optional<std::string>& site_name) const = 0;
  virtual nlohmann::json view(const MissionRecord& record) const = 0;
};

struct MissionDeskOptions {
  // The orchestrator's policy, for the check that a cure fits the battery.
  behaviors::MissionPolicy policy;
  // A "mission.progress" event (and a snapshot) at most this often per mission
  // in cure, in mission time.
  double progress_interval_s = 5.0;
  // Null: the journal's request and view columns stay null.
  const MissionPresenter* presenter = nullptr;
};

// Why the desk refused a change (core/result.hpp); the message says why.
enum class DeskCode {
  ok,
  invalid,      // the failure's issues() list each offending field; nothing changed
  not_found,
  conflict,     // an illegal transition or a duplicate id
  unavailable,  // the journal cannot be written
};

// What a change the desk carried out did.
struct DeskChange {
  std::string mission_id;  // the mission it concerns (submit: the id it was given)
  std::optional<MissionRecord> mission;  // the mission right after the change
  // submit and command: the presenter's view of `mission` as the journal
  // stored it with the change (null without a presenter), so that the answer
  // need not build it again.
  nlohmann::json view;
};

struct DeskHealth {
  double now_s = 0.0;
  std::string journal_path;
  std::string journal_error;  // empty: the journal is written
  std::uint64_t last_event_id = 0;
};

// The fleet check a submission answers at once (the full preflight runs when
// the mission starts): the flight still needed from the approach to the
// landing (policy estimates plus the cure) times (1 + battery_margin) must not
// exceed the manipulator's remaining flight time.
[[nodiscard]] std::optional<FieldIssue> checkCureFitsFlightTime(const MissionSpec& spec, double remaining_flight_time_s,
                                                  const behaviors::MissionPolicy& policy);

class MissionDesk {
 public:
  // Loads the journal's missions and events (a caller re-attaches or requeues
  // in-flight missions on the orchestrator first). Fails when the options are
  // not valid or the journal holds what this version cannot read.
  static Result<std::unique_ptr<MissionDesk>, DeskCode> create(Orchestrator& orchestrator, Journal& journal,
                                                               MissionDeskOptions options);
  ~MissionDesk();
  MissionDesk(const MissionDesk&) = delete;
  MissionDesk& operator=(const MissionDesk&) = delete;

  // The run loop: Orchestrator::update(now_s), then journals what changed.
  // Answers what the orchestrator answered (a machine that refused the time);
  // a failed journal write is kept for health() and refuses later changes.
  Status<OrchestratorCode> step(double now_s);
  // Checks the mission (its rules, then the fleet: the vehicles exist once
  // the fleet has reported, the cure fits the manipulator's flight time),
  // journals it and queues it. An empty id is named "m-<n>". `site_name` is
  // the named site the request gave, for the request as shown.
  Result<DeskChange, DeskCode> submit(MissionSpec spec, const std::optional<std::string>& site_name = std::nullopt);
  Result<DeskChange, DeskCode> command(const std::string& mission_id, const behaviors::MissionCommand& command);
  // Takes up a mission a restart cut short (outcome `interrupted`: its world
  // or its agents went away with it): a new mission with its spec (site,
  // vehicles, force, cure, resin), checked and queued as any submission, its
  // request showing `requeued_from`. `new_id` empty: "<id>-r<n>", the first
  // n not taken. Conflict for a mission with any other outcome (a completed,
  // failed or aborted one is submitted afresh, knowingly) or still running.
  Result<DeskChange, DeskCode> requeue(const std::string& mission_id, const std::string& new_id = {});
  // Measured details the run loop adds to a mission (placement_error_m, bond,
  // cure statistics...): kept in its record, journaled as a "mission.result" event.
  Result<DeskChange, DeskCode> setResult(const std::string& mission_id, nlohmann::json result);

  std::optional<MissionRecord> record(const std::string& mission_id) const;
  std::vector<MissionRecord> records() const;  // in submission order
  MissionEventPage events(const std::string& mission_id, std::uint64_t after_id, std::size_t limit) const;
  std::vector<FleetEntry> fleet() const;
  std::optional<FleetEntry> vehicle(const std::string& vehicle_id) const;
  DeskHealth health() const;
  // The journal's error (empty: it is written), without waiting for a sync:
  // for a quick refusal before a request is judged.
  std::string journalError() const;
  // A mission it runs is still queued, under way, or has vehicles out (not
  // yet settled): the world has something to do.
  bool hasWork() const;
  // Changes with every step and every change of a mission: a view cached under
  // an older version is stale.
  std::uint64_t version() const { return version_.load(); }

 private:
  struct Tracked;
  MissionDesk(Orchestrator& orchestrator, Journal& journal, MissionDeskOptions options);
  // The calls' work under the lock; their writes are staged, not yet durable.
  Status<OrchestratorCode> stepStaged(double now_s);
  Result<DeskChange, DeskCode> submitStaged(MissionSpec spec, const std::optional<std::string>& site_name,
                                            const std::string& requeued_from = {});
  Result<DeskChange, DeskCode> commandStaged(const std::string& mission_id, const behaviors::MissionCommand& command);
  Result<DeskChange, DeskCode> setResultStaged(const std::string& mission_id, nlohmann::json result);
  MissionEventPage eventsStaged(const std::string& mission_id, std::uint64_t after_id, std::size_t limit) const;
  // Lets go of `lock` (held on mutex_) and waits until everything staged so far
  // is durable; false (the error kept in journal_error_) when the sync failed.
  [[nodiscard]] bool awaitDurable(std::unique_lock<std::mutex>& lock) const;
  template <typename Value>
  Result<Value, DeskCode> onceDurable(std::unique_lock<std::mutex>& lock, Result<Value, DeskCode> result);
  Status<DeskCode> load();
  MissionRecord recordOf(const std::string& id, const Tracked& tracked) const;
  // Journals the pending transitions, `events` and the touched missions, then
  // publishes the events. False (and the journal error kept) when it failed.
  // `view_of_first`: set to the view journaled for touched.front().
  [[nodiscard]] bool flush(std::vector<JournalEvent> events, const std::vector<std::string>& touched,
                           nlohmann::json* view_of_first = nullptr);
  void publish(const JournalEvent& stored, std::uint64_t id);  // after it is journaled
  std::vector<FieldIssue> fleetIssues(const MissionSpec& spec) const;
  std::string nextMissionId() const;
  nlohmann::json viewOf(const MissionRecord& record) const;

  Orchestrator& orchestrator_;
  Journal& journal_;
  MissionDeskOptions options_;
  mutable std::mutex mutex_;
  double now_s_ = 0.0;
  std::vector<std::string> order_;  // submission order
  std::map<std::string, std::unique_ptr<Tracked>> missions_;
  std::vector<MissionTransitionEvent> pending_transitions_;
  std::uint64_t left_queue_seen_ = 0;  // Orchestrator::leftQueueCount() at the last step
  std::set<std::string> started_live_;  // live missions out of the queue, until settled: what a step looks at
  std::deque<MissionLogEvent> events_;                                  // every event, in id order
  std::map<std::string, std::vector<std::size_t>> events_by_mission_;  // positions in events_
  mutable std::string journal_error_;  // also set by const reads whose sync failed
  std::atomic<std::uint64_t> version_{0};
};

}  // namespace bondline::orchestrator
