#pragma once
// The journal's write statements, prepared once per connection: parsing the
// SQL again for every write cost more than the write itself under load.
// Internal to the journal; finalised before the connection closes.
#include "sqlite_statement.hpp"

namespace bondline::orchestrator::detail {

struct JournalStatements {
  explicit JournalStatements(sqlite3* database)
      : begin(database, "BEGIN IMMEDIATE"),
        commit(database, "COMMIT"),
        insert_mission(database,
                       "INSERT INTO missions(id, sequence, submitted_s, request, spec, state, outcome, reason, started, "
                       "view, snapshot, updated_s) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)"),
        update_mission(database,
                       "UPDATE missions SET state = ?, outcome = ?, reason = ?, started = ?, view = ?, "
                       "snapshot = CASE WHEN ? THEN ? ELSE snapshot END, updated_s = ? WHERE id = ?"),
        insert_event(database, "INSERT INTO events(id, mission_id, type, time_s, data) VALUES (?, ?, ?, ?, ?)"),
        insert_goal(database,
                    "INSERT INTO goals(goal_id, vehicle_id, kind, cancel, time_s, goal) VALUES (?, ?, ?, ?, ?, ?)"),
        mark_mission_time(database,
                          "INSERT INTO meta(key, value) VALUES ('mission_time_mark', ?) "
                          "ON CONFLICT(key) DO UPDATE SET value = excluded.value") {}

  bool prepared() const {
    return begin.prepared() && commit.prepared() && insert_mission.prepared() && update_mission.prepared() &&
           insert_event.prepared() && insert_goal.prepared() && mark_mission_time.prepared();
  }

  SqliteStatement begin;
  SqliteStatement commit;
  SqliteStatement insert_mission;
  SqliteStatement update_mission;
  SqliteStatement insert_event;
  SqliteStatement insert_goal;
  SqliteStatement mark_mission_time;
};

}  // namespace bondline::orchestrator::detail
