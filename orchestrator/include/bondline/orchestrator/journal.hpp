#pragma once
// The service's durable record: an SQLite file in WAL mode with
// synchronous=FULL. Every mission, every state change, every event and every
// goal sent to a vehicle is committed here before it is acted on or
// acknowledged, so a restarted service shows all of it again and continues the
// event and goal ids.
//
// The file is recognised by its SQLite header (application_id 'BNDL',
// user_version = kJournalFormatVersion) and a schema check; anything else (a
// foreign or corrupt file, another program's database, a newer format) is
// refused with a message saying what is wrong, and never written to. Checks
// run on a read-only connection before the file is opened for writing. A
// journal is held by one process at a time (an exclusive flock on the file).
//
// Thread-safe: every call takes the journal's own mutex.
#include <chrono>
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
  bool empty() const { return new_missions.empty() && updates.empty() && events.empty() && goals.empty(); }
};

// Why a journal call failed (core/result.hpp); the message names the file.
enum class JournalCode {
  ok,
  refused,        // not a journal this build can trust, or another process holds it; the file was not changed
  io_error,       // creating, opening, reading or writing the file failed
  invalid_write,  // the write updates a mission the journal does not hold; nothing was stored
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

  // Durable when it returns success (the WAL is synced). Returns the ids given
  // to write.events, in order. On failure nothing was stored and no id is used.
  Result<std::vector<std::uint64_t>, JournalCode> commit(const JournalWrite& write);

  // Told of every non-empty commit: how long the caller waited for it (from
  // the call to its return, so waiting for the lock, or for a group's sync,
  // counts) and whether it was stored. For the metrics; set it before the
  // journal is shared between threads. The observer must not call the journal.
  using CommitObserver = std::function<void(std::chrono::nanoseconds waited, bool stored)>;
  void observeCommits(CommitObserver observer) { commit_observer_ = std::move(observer); }

  std::vector<JournalMission> missions() const;  // in submission order
  std::optional<JournalMission> mission(const std::string& id) const;
  std::vector<JournalEvent> events(std::uint64_t after_id, std::size_t limit) const;
  std::uint64_t lastEventId() const;
  std::uint64_t lastGoalId() const;
  std::int64_t lastMissionSequence() const;
  // The latest goal journaled for each vehicle (what its agent should be running).
  std::map<std::string, JournalGoal> lastGoalPerVehicle() const;

  // What the connection runs with, for tests and the health endpoint.
  std::string journalMode() const;  // "wal"
  int synchronousLevel() const;     // 2 = FULL
  const std::string& path() const { return path_; }

 private:
  Journal(std::string path, sqlite3* database, int lock_descriptor);
  Status<JournalCode> loadCounters();
  Result<std::vector<std::uint64_t>, JournalCode> commitWrite(const JournalWrite& write);

  std::string path_;
  sqlite3* database_ = nullptr;
  int lock_descriptor_ = -1;
  mutable std::mutex mutex_;
  std::uint64_t last_event_id_ = 0;
  std::uint64_t last_goal_id_ = 0;
  std::int64_t last_mission_sequence_ = 0;
  CommitObserver commit_observer_;
};

}  // namespace bondline::orchestrator
