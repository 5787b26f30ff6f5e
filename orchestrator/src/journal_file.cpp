// Opening a journal: creating a new one safely, and refusing any file that is
// not a sound Bondline journal before anything could write to it.
#include <fcntl.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <set>

#include "bondline/orchestrator/journal.hpp"
#include "journal_statements.hpp"
#include "sqlite_statement.hpp"

namespace bondline::orchestrator {
namespace {

using detail::SqliteStatement;

constexpr const char* kSchema = R"sql(
CREATE TABLE meta(key TEXT PRIMARY KEY NOT NULL, value TEXT NOT NULL);
CREATE TABLE missions(id TEXT PRIMARY KEY NOT NULL, sequence INTEGER NOT NULL UNIQUE, submitted_s REAL NOT NULL,
  request TEXT NOT NULL, spec TEXT NOT NULL, state TEXT NOT NULL, outcome TEXT NOT NULL, reason TEXT NOT NULL,
  started INTEGER NOT NULL, view TEXT NOT NULL, snapshot TEXT NOT NULL, updated_s REAL NOT NULL);
CREATE TABLE events(id INTEGER PRIMARY KEY NOT NULL, mission_id TEXT NOT NULL, type TEXT NOT NULL,
  time_s REAL NOT NULL, data TEXT NOT NULL);
CREATE INDEX events_by_mission ON events(mission_id, id);
CREATE TABLE goals(goal_id INTEGER PRIMARY KEY NOT NULL, vehicle_id TEXT NOT NULL, kind TEXT NOT NULL,
  cancel INTEGER NOT NULL, time_s REAL NOT NULL, goal TEXT NOT NULL);
INSERT INTO meta(key, value) VALUES ('format', 'bondline.journal/1');
)sql";

struct TableShape {
  const char* name;
  std::set<std::string> columns;
};

const std::array<TableShape, 4>& expectedTables() {
  static const std::array<TableShape, 4> tables{{
      {"meta", {"key", "value"}},
      {"missions",
       {"id", "sequence", "submitted_s", "request", "spec", "state", "outcome", "reason", "started", "view",
        "snapshot", "updated_s"}},
      {"events", {"id", "mission_id", "type", "time_s", "data"}},
      {"goals", {"goal_id", "vehicle_id", "kind", "cancel", "time_s", "goal"}},
  }};
  return tables;
}

std::string refused(const std::string& path, const std::string& why) {
  return "journal " + path + " refused: " + why + " (the file was not changed)";
}

std::uint32_t bigEndian32(const unsigned char* bytes) {
  return (std::uint32_t{bytes[0]} << 24) | (std::uint32_t{bytes[1]} << 16) | (std::uint32_t{bytes[2]} << 8) |
         std::uint32_t{bytes[3]};
}

// The SQLite header says whose file this is without SQLite touching it.
Status<JournalCode> checkHeader(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) return failure(JournalCode::refused, refused(path, std::string("cannot read it: ") + std::strerror(errno)));
  std::array<unsigned char, 100> header{};
  const std::size_t read = std::fread(header.data(), 1, header.size(), file);
  std::fclose(file);
  if (read < header.size()) {
    return failure(JournalCode::refused, refused(path, "not a Bondline journal (" + std::to_string(read) +
                                                           " bytes: too short for an SQLite database)"));
  }
  static constexpr char kMagic[] = "SQLite format 3";  // and its terminating NUL
  if (std::memcmp(header.data(), kMagic, sizeof kMagic) != 0) {
    return failure(JournalCode::refused, refused(path, "not a Bondline journal (not an SQLite database)"));
  }
  const std::uint32_t application_id = bigEndian32(header.data() + 68);
  if (application_id != kJournalApplicationId) {
    char text[96];
    std::snprintf(text, sizeof text, "an SQLite database of another application (application_id 0x%08X)",
                  application_id);
    return failure(JournalCode::refused, refused(path, text));
  }
  const std::uint32_t version = bigEndian32(header.data() + 60);
  if (version != kJournalFormatVersion) {
    return failure(JournalCode::refused, refused(path, "journal format version " + std::to_string(version) +
                                                           ", this build reads version " +
                                                           std::to_string(kJournalFormatVersion)));
  }
  return {};
}

// Integrity and schema on a read-only connection: a read-only connection never
// checkpoints or rewrites the file when it closes.
Status<JournalCode> checkContents(const std::string& path) {
  sqlite3* database = nullptr;
  const int opened = sqlite3_open_v2(path.c_str(), &database, SQLITE_OPEN_READONLY, nullptr);
  struct Closer {
    sqlite3* database;
    ~Closer() { sqlite3_close(database); }
  } closer{database};
  if (opened != SQLITE_OK) {
    return failure(JournalCode::refused, refused(path, std::string("SQLite cannot open it: ") + sqlite3_errmsg(database)));
  }
  {
    SqliteStatement check(database, "PRAGMA quick_check");
    if (!check.prepared()) return failure(JournalCode::refused, refused(path, "corrupt: " + check.error()));
    std::string verdict;
    int rows = 0;
    int step = SQLITE_ROW;
    while ((step = check.step()) == SQLITE_ROW) {
      if (rows++ < 3) verdict += (verdict.empty() ? "" : "; ") + check.text(0);
    }
    if (step != SQLITE_DONE) return failure(JournalCode::refused, refused(path, "corrupt: " + check.error()));
    if (rows != 1 || verdict != "ok") return failure(JournalCode::refused, refused(path, "corrupt: " + verdict));
  }
  for (const TableShape& table : expectedTables()) {
    SqliteStatement columns(database, std::string("PRAGMA table_info(") + table.name + ")");
    if (!columns.prepared()) return failure(JournalCode::refused, refused(path, "corrupt: " + columns.error()));
    std::set<std::string> found;
    while (columns.step() == SQLITE_ROW) found.insert(columns.text(1));
    if (found != table.columns) {
      return failure(JournalCode::refused, refused(
          path, std::string("its schema is not a Bondline journal's (table '") + table.name +
                    (found.empty() ? "' is missing)" : "' has other columns)")));
    }
  }
  SqliteStatement format(database, "SELECT value FROM meta WHERE key = 'format'");
  if (!format.prepared() || format.step() != SQLITE_ROW || format.text(0) != "bondline.journal/1") {
    return failure(JournalCode::refused, refused(path, "its format record is missing or unknown"));
  }
  return {};
}

// Builds a fresh journal beside `path` and links it into place: link() fails
// when the name exists, so a file that appeared meanwhile is never replaced.
Status<JournalCode> createJournal(const std::string& path) {
  const std::string building = path + ".creating." + std::to_string(::getpid());
  ::unlink(building.c_str());
  sqlite3* database = nullptr;
  if (sqlite3_open_v2(building.c_str(), &database, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    const std::string message = sqlite3_errmsg(database);
    sqlite3_close(database);
    return failure(JournalCode::io_error, "journal " + path + ": cannot create it: " + message);
  }
  const std::string settings = "PRAGMA application_id = " + std::to_string(kJournalApplicationId) +
                               "; PRAGMA user_version = " + std::to_string(kJournalFormatVersion) + ";";
  std::string error = detail::execute(database, settings.c_str());
  if (error.empty()) error = detail::execute(database, "BEGIN; ");
  if (error.empty()) error = detail::execute(database, kSchema);
  if (error.empty()) error = detail::execute(database, "COMMIT; PRAGMA journal_mode = WAL;");
  sqlite3_close(database);
  if (error.empty()) {
    const int durable = ::open(building.c_str(), O_RDONLY);
    if (durable >= 0) {
      ::fsync(durable);
      ::close(durable);
    }
    if (::link(building.c_str(), path.c_str()) != 0) {
      error = errno == EEXIST ? "a file of that name appeared while the journal was being created"
                              : std::string("cannot link it into place: ") + std::strerror(errno);
    }
  }
  ::unlink(building.c_str());
  ::unlink((building + "-wal").c_str());
  ::unlink((building + "-shm").c_str());
  if (!error.empty()) return failure(JournalCode::io_error, "journal " + path + ": cannot create it: " + error);
  return {};
}

}  // namespace

Journal::Journal(std::string path, sqlite3* database, int lock_descriptor)
    : path_(std::move(path)), database_(database), lock_descriptor_(lock_descriptor) {}

Journal::~Journal() {
  statements_.reset();  // finalised first: a connection with live statements does not close
  sqlite3_close(database_);
  if (wal_descriptor_ >= 0) ::close(wal_descriptor_);
  // After SQLite has let go: closing another descriptor of the file earlier
  // would drop SQLite's own POSIX locks.
  if (lock_descriptor_ >= 0) ::close(lock_descriptor_);
}

Result<std::unique_ptr<Journal>, JournalCode> Journal::open(const std::string& path) {
  if (path.empty()) return failure(JournalCode::refused, "journal: no path given");
  struct stat status {};
  if (::stat(path.c_str(), &status) != 0) {
    if (errno != ENOENT) return failure(JournalCode::io_error, "journal " + path + ": " + std::strerror(errno));
    if (Status<JournalCode> created = createJournal(path); !created) return created;
  } else if (!S_ISREG(status.st_mode)) {
    return failure(JournalCode::refused, refused(path, "not a regular file"));
  }
  // One process at a time: a second service on the same journal would
  // interleave ids. flock is separate from SQLite's own fcntl locks.
  const int lock_descriptor = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (lock_descriptor < 0) return failure(JournalCode::refused, refused(path, std::string("cannot open it: ") + std::strerror(errno)));
  if (::flock(lock_descriptor, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock_descriptor);
    return failure(JournalCode::refused, "journal " + path + " refused: another process has it open");
  }
  Status<JournalCode> checked = checkHeader(path);
  if (checked) checked = checkContents(path);
  if (!checked) {
    ::close(lock_descriptor);
    return checked;
  }
  sqlite3* database = nullptr;
  if (sqlite3_open_v2(path.c_str(), &database, SQLITE_OPEN_READWRITE | SQLITE_OPEN_FULLMUTEX, nullptr) != SQLITE_OK) {
    const std::string message = sqlite3_errmsg(database);
    sqlite3_close(database);
    ::close(lock_descriptor);
    return failure(JournalCode::io_error, "journal " + path + ": cannot open it for writing: " + message);
  }
  std::unique_ptr<Journal> journal(new Journal(path, database, lock_descriptor));
  // NORMAL: SQLite's COMMIT does not fsync; waitDurable() does, once per batch.
  std::string error = detail::execute(database, "PRAGMA journal_mode = WAL; PRAGMA synchronous = NORMAL;");
  if (error.empty() && journal->journalMode() != "wal") error = "the file system does not support WAL mode";
  if (error.empty() && journal->synchronousLevel() != 1) error = "synchronous = NORMAL could not be set";
  if (!error.empty()) return failure(JournalCode::io_error, "journal " + path + ": " + error);
  if (Status<JournalCode> loaded = journal->loadCounters(); !loaded) return loaded;
  if (Status<JournalCode> wal = journal->openWriteAheadLog(); !wal) return wal;
  return journal;
}

// The WAL exists once the connection has read the database (loadCounters).
// It stays in place while the connection is open (SQLite restarts it from the
// top after a checkpoint, never deletes or truncates it then), so one
// descriptor serves every fdatasync; fsync works on any descriptor of the file.
Status<JournalCode> Journal::openWriteAheadLog() {
  const std::string wal_path = path_ + "-wal";
  wal_descriptor_ = ::open(wal_path.c_str(), O_RDONLY | O_CLOEXEC);
  if (wal_descriptor_ < 0) {
    return failure(JournalCode::io_error, "journal " + path_ + ": cannot open its write-ahead log " + wal_path +
                                              ": " + std::strerror(errno));
  }
  // The log's name must survive a power cut too: sync it and its directory once.
  const std::size_t slash = path_.find_last_of('/');
  const std::string directory = slash == std::string::npos ? "." : (slash == 0 ? "/" : path_.substr(0, slash));
  const int directory_descriptor = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  const bool synced = ::fdatasync(wal_descriptor_) == 0 && directory_descriptor >= 0 && ::fsync(directory_descriptor) == 0;
  const int sync_errno = errno;
  if (directory_descriptor >= 0) ::close(directory_descriptor);
  if (!synced) {
    return failure(JournalCode::io_error, "journal " + path_ + ": cannot sync its write-ahead log or its folder: " +
                                              std::strerror(sync_errno));
  }
  return {};
}

std::string Journal::journalMode() const {
  std::lock_guard lock(mutex_);
  SqliteStatement mode(database_, "PRAGMA journal_mode");
  return mode.prepared() && mode.step() == SQLITE_ROW ? mode.text(0) : std::string();
}

int Journal::synchronousLevel() const {
  std::lock_guard lock(mutex_);
  SqliteStatement level(database_, "PRAGMA synchronous");
  return level.prepared() && level.step() == SQLITE_ROW ? static_cast<int>(level.integer(0)) : -1;
}

Status<JournalCode> Journal::loadCounters() {
  std::lock_guard lock(mutex_);
  const auto maximum = [&](const char* sql, std::int64_t& out) {
    SqliteStatement query(database_, sql);
    if (!query.prepared() || query.step() != SQLITE_ROW) return false;
    out = query.integer(0);
    return true;
  };
  std::int64_t events = 0;
  std::int64_t goals = 0;
  std::int64_t sequence = 0;
  if (!maximum("SELECT COALESCE(MAX(id), 0) FROM events", events) ||
      !maximum("SELECT COALESCE(MAX(goal_id), 0) FROM goals", goals) ||
      !maximum("SELECT COALESCE(MAX(sequence), 0) FROM missions", sequence)) {
    return failure(JournalCode::io_error, "journal " + path_ + ": cannot read it: " + sqlite3_errmsg(database_));
  }
  last_event_id_ = static_cast<std::uint64_t>(events);
  last_goal_id_ = static_cast<std::uint64_t>(goals);
  last_mission_sequence_ = sequence;
  return {};
}

}  // namespace bondline::orchestrator
