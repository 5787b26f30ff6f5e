#pragma once
// The service's durable record: an SQLite file in WAL mode. Every mission,
// every state change, every event and every goal sent to a vehicle is made
// durable here before it is acted on or acknowledged, so a restarted service
// shows all of it again and continues the event and goal ids.
//
// Durability by group commit: a write is first staged (one SQLite transaction
// with synchronous=NORMAL, so its COMMIT appends to the WAL without an fsync),
// then made durable by waitDurable(), which fsyncs the WAL. Callers waiting at
// the same time share one fsync: the first becomes the leader and syncs
// everything staged so far, the others wait for it, and those who arrive while
// it syncs form the next batch. At low load a lone writer syncs at once (no
// timer, no added latency). The WAL is one file written in order, so a synced
// write makes every write staged before it durable as well. commit() is stage
// then waitDurable: the contract of synchronous=FULL, at a shared cost.
// A staged write survives the death of the process (it is in the kernel's page
// cache) but not a power cut until it is synced; SQLite's own checkpoints
// sync the WAL before copying it into the database (synchronous=NORMAL in WAL
// mode), so a checkpoint never weakens this.
//
// The file is recognised by its SQLite header (application_id 'BNDL',
// user_version = kJournalFormatVersion) and a schema check; anything else (a
// foreign or corrupt file, another program's database, a newer format) is
// refused with a message saying what is wrong, and never written to. Checks
// run on a read-only connection before the file is opened for writing. A
// journal is held by one process at a time (an exclusive flock on the file).
//
// Thread-safe: every call takes the journal's own mutex; waitDurable() waits
// without it (staging goes on while a batch is synced).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bondline/core/result.hpp"

struct sqlite3;

namespace bondline::orchestrator {

namespace detail {
struct JournalStatements;  // journal_statements.hpp (internal)
}  // namespace detail

inline constexpr std::uint32_t kJournalApplicationId = 0x424E444C;  // "BNDL"
inline constexpr int kJournalFormatVersion = 1;

// A mission as the journal keeps it: what was asked, where it is, and what a
// restart needs to continue it (the state machine's snapshot).
struct JournalMission {
  std::string id;
  std::int64_t sequence = 0;  // submission order, from 1
  double submitted_s = 0.0;   // mission time of the submission
  nlohmann::json request;     // the accepted request, as the API shows it
  nlohmann::json spec;        // missionSpecToJson(MissionSpec)
  std::string state = "queued";       // the state path as text (behaviors::MissionStatePath::text())
  std::string outcome = "in_progress";  // in_progress | completed | aborted | failed | interrupted
  std::string reason;
  bool started = false;       // left the queue: its vehicles were allocated
  nlohmann::json view;        // the latest mission view (GET /v1/missions/{id}); null until the first update
  nlohmann::json snapshot;    // SensorMountMission::snapshot(); null before the start
  double updated_s = 0.0;
};

// A change to a stored mission. The snapshot is kept as it was when null.
struct JournalMissionUpdate {
  std::string id;
  std::string state;
  std::string outcome;
  std::string reason;
  bool started = false;
  nlohmann::json view;
  nlohmann::json snapshot;
  double updated_s = 0.0;
};

struct JournalEvent {
  std::uint64_t id = 0;  // assigned by the journal: strictly increasing, never reused
  std::string mission_id;  // empty for service-wide events
  std::string type;        // e.g. "mission.submitted", "mission.state"
  double time_s = 0.0;     // mission time
  nlohmann::json data = nlohmann::json::object();
};

struct JournalGoal {
  std::uint64_t goal_id = 0;
  std::string vehicle_id;
  std::string kind;  // skillKindName
  bool cancel = false;
  double time_s = 0.0;
  nlohmann::json goal;  // every field of the SkillGoal
};

// One atomic write: all of it is stored, or none.
struct JournalWrite {
  std::vector<JournalMission> new_missions;
  std::vector<JournalMissionUpdate> updates;
  std::vector<JournalEvent> events;  // their ids are ignored and assigned in order
  std::vector<JournalGoal> goals;
  // The mission time no restart may start below (Journal::missionTimeMark):
  // written ahead of the time the service shows, so a killed service that comes
  // back never shows an earlier one.
  std::optional<double> mission_time_mark;
  bool empty() const {
    return new_missions.empty() && updates.empty() && events.empty() && goals.empty() && !mission_time_mark;
  }
};

// Why a journal call failed (core/result.hpp); the message names the file.
enum class JournalCode {
  ok,
  refused,        // not a journal this build can trust, or another process holds it; the file was not changed
  io_error,       // creating, opening, reading or writing the file failed
  invalid_write,  // the write updates a mission the journal does not hold; nothing was stored
};

// A staged write: its event ids (as commit() returns them) and its ticket for
// waitDurable(). Tickets increase by one per staged write.
struct StagedWrite {
  std::vector<std::uint64_t> event_ids;
  std::uint64_t ticket = 0;
};

// How the group commit has gone so far, for metrics and the benchmarks.
struct JournalSyncStatistics {
  std::uint64_t syncs = 0;           // WAL fsyncs done by waitDurable
  std::uint64_t synced_writes = 0;   // staged writes those fsyncs made durable
  std::uint64_t largest_batch = 0;   // most writes made durable by one fsync
  std::uint64_t last_batch = 0;      // writes made durable by the latest fsync
  double total_sync_s = 0.0;         // wall time spent in those fsyncs
  double last_sync_s = 0.0;
  double longest_sync_s = 0.0;
};

class Journal {
 public:
  // Creates the file when it does not exist (atomically: built beside it and
  // linked into place, so a crash never leaves half a journal under the name),
  // otherwise checks it and opens it. Refuses anything it cannot trust.
  static Result<std::unique_ptr<Journal>, JournalCode> open(const std::string& path);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  // Durable when it returns success (the WAL is synced): stage() then
  // waitDurable(). Returns the ids given to write.events, in order. On failure
  // nothing was stored and no id is used.
  Result<std::vector<std::uint64_t>, JournalCode> commit(const JournalWrite& write);
  // Applies the write in one transaction without syncing it: readers of this
  // journal see it at once, a crash of the process keeps it, a power cut may
  // lose it until waitDurable(ticket) has returned. Ids as commit(). On failure
  // nothing was stored, no id and no ticket is used.
  Result<StagedWrite, JournalCode> stage(const JournalWrite& write);
  // Returns once every write staged up to `ticket` is durable (0: at once).
  // Fails when an fsync failed: then nothing staged since the last good sync
  // may be trusted, and every later wait fails too (the error is kept).
  Status<JournalCode> waitDurable(std::uint64_t ticket);
  // The ticket of the latest staged write: waitDurable(stagedTicket()) makes
  // everything this journal shows durable.
  std::uint64_t stagedTicket() const { return staged_ticket_.load(std::memory_order_acquire); }
  std::uint64_t durableTicket() const;
  JournalSyncStatistics syncStatistics() const;

  // Told of every wait for durability (waitDurable, which commit uses): how
  // long the caller waited for its batch's sync (a group's sync led by
  // another caller counts) and whether it became durable. For the metrics; set it before the
  // journal is shared between threads. The observer must not call the journal.
  using CommitObserver = std::function<void(std::chrono::nanoseconds waited, bool stored)>;
  void observeCommits(CommitObserver observer) { commit_observer_ = std::move(observer); }

  std::vector<JournalMission> missions() const;  // in submission order
  std::optional<JournalMission> mission(const std::string& id) const;
  std::vector<JournalEvent> events(std::uint64_t after_id, std::size_t limit) const;
  std::uint64_t lastEventId() const;
  std::uint64_t lastGoalId() const;
  std::int64_t lastMissionSequence() const;
  // The latest JournalWrite::mission_time_mark stored (0 when none was).
  double missionTimeMark() const;
  // The latest goal journaled for each vehicle (what its agent should be running).
  std::map<std::string, JournalGoal> lastGoalPerVehicle() const;

  // What the connection runs with, for tests and the health endpoint.
  std::string journalMode() const;  // "wal"
  int synchronousLevel() const;     // 1 = NORMAL: durability comes from waitDurable's fsync of the WAL
  const std::string& path() const { return path_; }

 private:
  Journal(std::string path, sqlite3* database, int lock_descriptor);
  Status<JournalCode> loadCounters();
  Result<std::vector<std::uint64_t>, JournalCode> commitWrite(const JournalWrite& write);
  Status<JournalCode> openWriteAheadLog();
  Status<JournalCode> waitDurableUnobserved(std::uint64_t ticket);

  std::string path_;
  sqlite3* database_ = nullptr;
  int lock_descriptor_ = -1;
  mutable std::mutex mutex_;
  std::unique_ptr<detail::JournalStatements> statements_;  // prepared at the first write
  std::uint64_t last_event_id_ = 0;
  std::uint64_t last_goal_id_ = 0;
  std::int64_t last_mission_sequence_ = 0;
  CommitObserver commit_observer_;

  // Group commit. staged_ticket_ moves under mutex_ (after SQLite's COMMIT
  // returned); the rest under sync_mutex_.
  int wal_descriptor_ = -1;  // the -wal file, for fdatasync
  std::atomic<std::uint64_t> staged_ticket_{0};
  mutable std::mutex sync_mutex_;
  std::condition_variable synced_;
  bool sync_in_progress_ = false;
  std::uint64_t durable_ticket_ = 0;
  std::string sync_error_;
  JournalSyncStatistics statistics_;
};

}  // namespace bondline::orchestrator
