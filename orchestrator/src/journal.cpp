// Writing and reading the journal. Each commit is one IMMEDIATE transaction;
// with WAL and synchronous=FULL the WAL is synced before COMMIT returns.
#include <sqlite3.h>

#include "bondline/orchestrator/journal.hpp"
#include "sqlite_statement.hpp"

namespace bondline::orchestrator {
namespace {

using detail::SqliteStatement;

// Journal text was written by us; if it cannot be read back it shows as null
// rather than taking the service down.
nlohmann::json parseStored(const std::string& text) {
  nlohmann::json value = nlohmann::json::parse(text, nullptr, false);
  return value.is_discarded() ? nlohmann::json() : value;
}

std::string dumpStored(const nlohmann::json& value) {
  return value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

constexpr const char* kMissionColumns =
    "id, sequence, submitted_s, request, spec, state, outcome, reason, started, view, snapshot, updated_s";

JournalMission readMission(const SqliteStatement& row) {
  JournalMission mission;
  mission.id = row.text(0);
  mission.sequence = row.integer(1);
  mission.submitted_s = row.real(2);
  mission.request = parseStored(row.text(3));
  mission.spec = parseStored(row.text(4));
  mission.state = row.text(5);
  mission.outcome = row.text(6);
  mission.reason = row.text(7);
  mission.started = row.integer(8) != 0;
  mission.view = parseStored(row.text(9));
  mission.snapshot = parseStored(row.text(10));
  mission.updated_s = row.real(11);
  return mission;
}

}  // namespace

// The boundary the metrics time (a wrapper, so that how commitWrite stores
// the write can change without the measurement changing meaning).
Result<std::vector<std::uint64_t>, JournalCode> Journal::commit(const JournalWrite& write) {
  if (!commit_observer_ || write.empty()) return commitWrite(write);
  const auto start = std::chrono::steady_clock::now();
  auto committed = commitWrite(write);
  commit_observer_(std::chrono::steady_clock::now() - start, committed.ok());
  return committed;
}

Result<std::vector<std::uint64_t>, JournalCode> Journal::commitWrite(const JournalWrite& write) {
  std::lock_guard lock(mutex_);
  if (write.empty()) return std::vector<std::uint64_t>{};
  const auto failed = [&](const std::string& what) {
    const std::string message = "journal " + path_ + ": " + what + ": " + sqlite3_errmsg(database_);
    detail::execute(database_, "ROLLBACK");
    return failure(JournalCode::io_error, message);
  };
  if (const std::string error = detail::execute(database_, "BEGIN IMMEDIATE"); !error.empty()) {
    return failure(JournalCode::io_error, "journal " + path_ + ": cannot begin a write: " + error);
  }
  std::int64_t sequence = last_mission_sequence_;
  {
    SqliteStatement insert(database_, std::string("INSERT INTO missions(") + kMissionColumns +
                                          ") VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    if (!insert.prepared()) return failed("cannot prepare a mission insert");
    for (const JournalMission& mission : write.new_missions) {
      sequence = std::max(sequence + 1, mission.sequence);
      insert.bind(1, mission.id);
      insert.bind(2, sequence);
      insert.bind(3, mission.submitted_s);
      insert.bind(4, dumpStored(mission.request));
      insert.bind(5, dumpStored(mission.spec));
      insert.bind(6, mission.state);
      insert.bind(7, mission.outcome);
      insert.bind(8, mission.reason);
      insert.bind(9, mission.started);
      insert.bind(10, dumpStored(mission.view));
      insert.bind(11, dumpStored(mission.snapshot));
      insert.bind(12, mission.updated_s);
      if (insert.step() != SQLITE_DONE) return failed("cannot store mission '" + mission.id + "'");
      insert.reset();
    }
  }
  {
    SqliteStatement update(database_,
                           "UPDATE missions SET state = ?, outcome = ?, reason = ?, started = ?, view = ?, "
                           "snapshot = CASE WHEN ? THEN ? ELSE snapshot END, updated_s = ? WHERE id = ?");
    if (!update.prepared()) return failed("cannot prepare a mission update");
    for (const JournalMissionUpdate& change : write.updates) {
      update.bind(1, change.state);
      update.bind(2, change.outcome);
      update.bind(3, change.reason);
      update.bind(4, change.started);
      update.bind(5, dumpStored(change.view));
      update.bind(6, !change.snapshot.is_null());
      update.bind(7, dumpStored(change.snapshot));
      update.bind(8, change.updated_s);
      update.bind(9, change.id);
      if (update.step() != SQLITE_DONE) return failed("cannot update mission '" + change.id + "'");
      if (sqlite3_changes(database_) != 1) {
        detail::execute(database_, "ROLLBACK");
        return failure(JournalCode::invalid_write, "journal " + path_ + ": no mission '" + change.id + "' to update");
      }
      update.reset();
    }
  }
  std::vector<std::uint64_t> ids;
  std::uint64_t event_id = last_event_id_;
  {
    SqliteStatement insert(database_, "INSERT INTO events(id, mission_id, type, time_s, data) VALUES (?, ?, ?, ?, ?)");
    if (!insert.prepared()) return failed("cannot prepare an event insert");
    for (const JournalEvent& event : write.events) {
      insert.bind(1, ++event_id);
      insert.bind(2, event.mission_id);
      insert.bind(3, event.type);
      insert.bind(4, event.time_s);
      insert.bind(5, dumpStored(event.data));
      if (insert.step() != SQLITE_DONE) return failed("cannot store an event");
      insert.reset();
      ids.push_back(event_id);
    }
  }
  std::uint64_t goal_id = last_goal_id_;
  {
    SqliteStatement insert(database_,
                           "INSERT INTO goals(goal_id, vehicle_id, kind, cancel, time_s, goal) VALUES (?, ?, ?, ?, ?, ?)");
    if (!insert.prepared()) return failed("cannot prepare a goal insert");
    for (const JournalGoal& goal : write.goals) {
      insert.bind(1, goal.goal_id);
      insert.bind(2, goal.vehicle_id);
      insert.bind(3, goal.kind);
      insert.bind(4, goal.cancel);
      insert.bind(5, goal.time_s);
      insert.bind(6, dumpStored(goal.goal));
      if (insert.step() != SQLITE_DONE) return failed("cannot store goal " + std::to_string(goal.goal_id));
      insert.reset();
      goal_id = std::max(goal_id, goal.goal_id);
    }
  }
  if (const std::string error = detail::execute(database_, "COMMIT"); !error.empty()) {
    detail::execute(database_, "ROLLBACK");
    return failure(JournalCode::io_error, "journal " + path_ + ": the write did not commit: " + error);
  }
  last_event_id_ = event_id;
  last_goal_id_ = goal_id;
  last_mission_sequence_ = sequence;
  return ids;
}

std::vector<JournalMission> Journal::missions() const {
  std::lock_guard lock(mutex_);
  std::vector<JournalMission> missions;
  SqliteStatement query(database_, std::string("SELECT ") + kMissionColumns + " FROM missions ORDER BY sequence");
  if (!query.prepared()) return missions;
  while (query.step() == SQLITE_ROW) missions.push_back(readMission(query));
  return missions;
}

std::optional<JournalMission> Journal::mission(const std::string& id) const {
  std::lock_guard lock(mutex_);
  SqliteStatement query(database_, std::string("SELECT ") + kMissionColumns + " FROM missions WHERE id = ?");
  if (!query.prepared()) return std::nullopt;
  query.bind(1, id);
  if (query.step() != SQLITE_ROW) return std::nullopt;
  return readMission(query);
}

std::vector<JournalEvent> Journal::events(std::uint64_t after_id, std::size_t limit) const {
  std::lock_guard lock(mutex_);
  std::vector<JournalEvent> events;
  SqliteStatement query(database_,
                        "SELECT id, mission_id, type, time_s, data FROM events WHERE id > ? ORDER BY id LIMIT ?");
  if (!query.prepared()) return events;
  query.bind(1, after_id);
  query.bind(2, static_cast<std::int64_t>(std::min<std::size_t>(limit, INT64_MAX)));
  while (query.step() == SQLITE_ROW) {
    JournalEvent event;
    event.id = static_cast<std::uint64_t>(query.integer(0));
    event.mission_id = query.text(1);
    event.type = query.text(2);
    event.time_s = query.real(3);
    event.data = parseStored(query.text(4));
    events.push_back(std::move(event));
  }
  return events;
}

std::uint64_t Journal::lastEventId() const {
  std::lock_guard lock(mutex_);
  return last_event_id_;
}

std::uint64_t Journal::lastGoalId() const {
  std::lock_guard lock(mutex_);
  return last_goal_id_;
}

std::int64_t Journal::lastMissionSequence() const {
  std::lock_guard lock(mutex_);
  return last_mission_sequence_;
}

std::map<std::string, JournalGoal> Journal::lastGoalPerVehicle() const {
  std::lock_guard lock(mutex_);
  std::map<std::string, JournalGoal> goals;
  SqliteStatement query(database_,
                        "SELECT goal_id, vehicle_id, kind, cancel, time_s, goal FROM goals "
                        "WHERE goal_id IN (SELECT MAX(goal_id) FROM goals GROUP BY vehicle_id)");
  if (!query.prepared()) return goals;
  while (query.step() == SQLITE_ROW) {
    JournalGoal goal;
    goal.goal_id = static_cast<std::uint64_t>(query.integer(0));
    goal.vehicle_id = query.text(1);
    goal.kind = query.text(2);
    goal.cancel = query.integer(3) != 0;
    goal.time_s = query.real(4);
    goal.goal = parseStored(query.text(5));
    goals[goal.vehicle_id] = std::move(goal);
  }
  return goals;
}

}  // namespace bondline::orchestrator
