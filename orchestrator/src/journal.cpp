// Writing and reading the journal. Each staged write is one IMMEDIATE
// transaction (WAL, synchronous=NORMAL: COMMIT appends to the WAL without
// syncing it); waitDurable() syncs the WAL for everyone waiting at the time
// (group commit, journal.hpp).
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "bondline/orchestrator/journal.hpp"
#include "journal_statements.hpp"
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

Result<std::vector<std::uint64_t>, JournalCode> Journal::commit(const JournalWrite& write) { return commitWrite(write); }

Result<std::vector<std::uint64_t>, JournalCode> Journal::commitWrite(const JournalWrite& write) {
  auto staged = stage(write);
  if (!staged) return std::move(staged).status();
  if (Status<JournalCode> durable = waitDurable(staged.value().ticket); !durable) return durable;
  return std::move(staged.value().event_ids);
}

// The boundary the metrics time: every caller that waits for its write to be
// durable (commit, and the desk's submissions after they staged) passes here,
// so the observer sees each caller's wait for its batch's sync.
Status<JournalCode> Journal::waitDurable(std::uint64_t ticket) {
  if (!commit_observer_) return waitDurableUnobserved(ticket);
  const auto start = std::chrono::steady_clock::now();
  Status<JournalCode> durable = waitDurableUnobserved(ticket);
  commit_observer_(std::chrono::steady_clock::now() - start, durable.ok());
  return durable;
}

Status<JournalCode> Journal::waitDurableUnobserved(std::uint64_t ticket) {
  std::unique_lock lock(sync_mutex_);
  for (;;) {
    if (!sync_error_.empty()) return failure(JournalCode::io_error, sync_error_);
    if (durable_ticket_ >= ticket) return {};
    if (!sync_in_progress_) break;
    synced_.wait(lock);  // a leader is syncing: its batch may hold this ticket, else the next one will
  }
  // The leader: everything staged by now goes into this fsync.
  sync_in_progress_ = true;
  const std::uint64_t target = staged_ticket_.load(std::memory_order_acquire);
  const std::uint64_t batch = target - durable_ticket_;
  lock.unlock();
  const auto started = std::chrono::steady_clock::now();
  const int synced = ::fdatasync(wal_descriptor_);
  const int sync_errno = errno;
  const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  lock.lock();
  sync_in_progress_ = false;
  if (synced != 0) {
    // After a failed fsync the kernel may have dropped the dirty pages: no
    // later sync can vouch for them, so the journal stays failed.
    sync_error_ = "journal " + path_ + ": syncing the write-ahead log failed: " + std::strerror(sync_errno);
  } else {
    durable_ticket_ = std::max(durable_ticket_, target);
    ++statistics_.syncs;
    statistics_.synced_writes += batch;
    statistics_.largest_batch = std::max(statistics_.largest_batch, batch);
    statistics_.last_batch = batch;
    statistics_.total_sync_s += took_s;
    statistics_.last_sync_s = took_s;
    statistics_.longest_sync_s = std::max(statistics_.longest_sync_s, took_s);
  }
  synced_.notify_all();
  if (!sync_error_.empty()) return failure(JournalCode::io_error, sync_error_);
  return {};
}

std::uint64_t Journal::durableTicket() const {
  std::lock_guard lock(sync_mutex_);
  return durable_ticket_;
}

JournalSyncStatistics Journal::syncStatistics() const {
  std::lock_guard lock(sync_mutex_);
  return statistics_;
}

Result<StagedWrite, JournalCode> Journal::stage(const JournalWrite& write) {
  std::lock_guard lock(mutex_);
  if (write.empty()) return StagedWrite{{}, 0};
  {
    std::lock_guard sync_lock(sync_mutex_);
    if (!sync_error_.empty()) return failure(JournalCode::io_error, sync_error_);
  }
  if (!statements_) {
    auto prepared = std::make_unique<detail::JournalStatements>(database_);
    if (!prepared->prepared()) {
      return failure(JournalCode::io_error, "journal " + path_ + ": cannot prepare its writes: " + sqlite3_errmsg(database_));
    }
    statements_ = std::move(prepared);
  }
  detail::JournalStatements& sql = *statements_;
  const auto failed = [&](const std::string& what) {
    const std::string message = "journal " + path_ + ": " + what + ": " + sqlite3_errmsg(database_);
    detail::execute(database_, "ROLLBACK");
    return failure(JournalCode::io_error, message);
  };
  sql.begin.reset();
  if (sql.begin.step() != SQLITE_DONE) {
    return failure(JournalCode::io_error, "journal " + path_ + ": cannot begin a write: " + sqlite3_errmsg(database_));
  }
  std::int64_t sequence = last_mission_sequence_;
  for (const JournalMission& mission : write.new_missions) {
    detail::SqliteStatement& insert = sql.insert_mission;
    insert.reset();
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
  }
  for (const JournalMissionUpdate& change : write.updates) {
    detail::SqliteStatement& update = sql.update_mission;
    update.reset();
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
  }
  std::vector<std::uint64_t> ids;
  ids.reserve(write.events.size());
  std::uint64_t event_id = last_event_id_;
  for (const JournalEvent& event : write.events) {
    detail::SqliteStatement& insert = sql.insert_event;
    insert.reset();
    insert.bind(1, ++event_id);
    insert.bind(2, event.mission_id);
    insert.bind(3, event.type);
    insert.bind(4, event.time_s);
    insert.bind(5, dumpStored(event.data));
    if (insert.step() != SQLITE_DONE) return failed("cannot store an event");
    ids.push_back(event_id);
  }
  std::uint64_t goal_id = last_goal_id_;
  for (const JournalGoal& goal : write.goals) {
    detail::SqliteStatement& insert = sql.insert_goal;
    insert.reset();
    insert.bind(1, goal.goal_id);
    insert.bind(2, goal.vehicle_id);
    insert.bind(3, goal.kind);
    insert.bind(4, goal.cancel);
    insert.bind(5, goal.time_s);
    insert.bind(6, dumpStored(goal.goal));
    if (insert.step() != SQLITE_DONE) return failed("cannot store goal " + std::to_string(goal.goal_id));
    goal_id = std::max(goal_id, goal.goal_id);
  }
  if (write.mission_time_mark) {
    detail::SqliteStatement& mark = sql.mark_mission_time;
    mark.reset();
    char text[40];
    std::snprintf(text, sizeof text, "%.17g", *write.mission_time_mark);
    mark.bind(1, std::string(text));
    if (mark.step() != SQLITE_DONE) return failed("cannot store the mission time mark");
  }
  sql.commit.reset();
  if (sql.commit.step() != SQLITE_DONE) {
    const std::string error = sqlite3_errmsg(database_);
    detail::execute(database_, "ROLLBACK");
    return failure(JournalCode::io_error, "journal " + path_ + ": the write did not commit: " + error);
  }
  // Statements keep no row or lock between writes.
  for (detail::SqliteStatement* statement :
       {&sql.begin, &sql.commit, &sql.insert_mission, &sql.update_mission, &sql.insert_event, &sql.insert_goal,
        &sql.mark_mission_time}) {
    statement->reset();
  }
  last_event_id_ = event_id;
  last_goal_id_ = goal_id;
  last_mission_sequence_ = sequence;
  const std::uint64_t ticket = staged_ticket_.load(std::memory_order_relaxed) + 1;
  staged_ticket_.store(ticket, std::memory_order_release);
  return StagedWrite{std::move(ids), ticket};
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

double Journal::missionTimeMark() const {
  std::lock_guard lock(mutex_);
  SqliteStatement query(database_, "SELECT value FROM meta WHERE key = 'mission_time_mark'");
  if (!query.prepared() || query.step() != SQLITE_ROW) return 0.0;
  const double mark = std::strtod(query.text(0).c_str(), nullptr);
  return std::isfinite(mark) ? mark : 0.0;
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
