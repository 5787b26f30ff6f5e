// The journal: WAL (synced by its group commit), everything back after a reopen with
// the ids continuing, foreign and corrupt files refused byte for byte
// untouched, and a writer killed with SIGKILL mid-write leaves a consistent
// file holding every write it acknowledged.
#include <gmock/gmock.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "bondline/behaviors/sensor_mount_mission.hpp"
#include "bondline/core/random.hpp"
#include "bondline/orchestrator/journal.hpp"
#include "bondline/orchestrator/journal_reconciliation.hpp"
#include "bondline/orchestrator/journaling_vehicle_link.hpp"
#include "support/child_process.hpp"
#include "support/scratch_directory.hpp"

namespace bondline::orchestrator {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;
namespace fs = std::filesystem;

class JournalTest : public ::testing::Test {
 protected:
  std::string path(const std::string& name = "journal.db") const { return (directory_ / name).string(); }

  static std::unique_ptr<Journal> openOrFail(const std::string& file) {
    auto opened = Journal::open(file);
    if (!opened) ADD_FAILURE() << opened.message();
    return opened ? std::move(opened.value()) : nullptr;
  }
  static std::string bytes(const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  static void write(const std::string& file, const std::string& content) {
    std::ofstream(file, std::ios::binary) << content;
  }

  const testing::ScratchDirectory directory_;
};

JournalMission mission(const std::string& id) {
  JournalMission stored;
  stored.id = id;
  stored.request = {{"site", "pier-wall"}, {"cure_s", 30}};
  stored.spec = {{"id", id}};
  stored.view = {{"id", id}, {"state", "queued"}};
  return stored;
}

// The snapshot of a started mission whose sprayer has landed and whose
// manipulator still works for it.
json workingSnapshot() {
  class Silent final : public behaviors::SkillDispatcher {
   public:
    std::uint64_t nextGoalId() override { return ++id; }
    void send(const SkillGoal&) override {}
    std::uint64_t id = 0;
  } dispatcher;
  MissionSpec spec;
  spec.id = "m";
  spec.target = Vector3(6.0, 0.0, 3.0);
  spec.force_n = 5.0;
  spec.cure_s = 30.0;
  spec.worklife_s = 300.0;
  spec.sensor_type = "strain";
  spec.sprayer_id = "sprayer";
  spec.manipulator_id = "manipulator";
  auto created = behaviors::SensorMountMission::create(spec, behaviors::MissionPolicy{}, dispatcher);
  EXPECT_TRUE(created) << created.message();
  EXPECT_TRUE(created.value()->start(1.0));
  json snapshot = created.value()->snapshot();
  snapshot["machine"]["context"]["sprayer"]["duty"] = "landed";
  return snapshot;
}

JournalEvent event(const std::string& mission_id, const std::string& type, double time_s) {
  return {0, mission_id, type, time_s, {{"note", type}}};
}

TEST_F(JournalTest, NewJournalRunsInWalModeSyncedByItsGroupCommit) {
  auto journal = openOrFail(path());
  ASSERT_TRUE(journal);
  EXPECT_EQ(journal->journalMode(), "wal");
  EXPECT_EQ(journal->synchronousLevel(), 1);  // NORMAL; waitDurable fsyncs (journal_group_commit_test.cpp)
  const std::string header = bytes(path()).substr(0, 100);
  EXPECT_EQ(header.substr(0, 15), "SQLite format 3");
  EXPECT_EQ(header.substr(68, 4), "BNDL");  // application_id
  EXPECT_FALSE(fs::exists(path() + ".creating." + std::to_string(::getpid())));
}

TEST_F(JournalTest, ReopenShowsEverythingAndContinuesTheIds) {
  {
    auto journal = openOrFail(path());
    ASSERT_TRUE(journal);
    JournalWrite first;
    first.new_missions = {mission("m-1"), mission("m-2")};
    first.events = {event("m-1", "mission.submitted", 0.0), event("m-2", "mission.submitted", 0.5)};
    first.goals = {{41, "manipulator", "take_off", false, 1.0, {{"goal_id", 41}}}};
    const auto ids = journal->commit(first);
    ASSERT_TRUE(ids) << ids.message();
    EXPECT_EQ(ids.value(), (std::vector<std::uint64_t>{1, 2}));
    JournalWrite second;
    second.updates.push_back({"m-1", "cure/hold", "in_progress", "", true, {{"state", "cure/hold"}},
                              {{"format", "snapshot"}}, 9.0});
    second.events = {event("m-1", "mission.state", 9.0)};
    ASSERT_TRUE(journal->commit(second));
  }
  auto journal = openOrFail(path());
  ASSERT_TRUE(journal);
  const std::vector<JournalMission> missions = journal->missions();
  ASSERT_EQ(missions.size(), 2u);
  EXPECT_EQ(missions[0].id, "m-1");
  EXPECT_EQ(missions[0].sequence, 1);
  EXPECT_EQ(missions[0].state, "cure/hold");
  EXPECT_TRUE(missions[0].started);
  EXPECT_EQ(missions[0].snapshot["format"], "snapshot");
  EXPECT_EQ(missions[0].request["site"], "pier-wall");
  EXPECT_EQ(missions[1].sequence, 2);
  EXPECT_TRUE(missions[1].snapshot.is_null());
  const std::vector<JournalEvent> events = journal->events(0, 100);
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[2].type, "mission.state");
  EXPECT_EQ(journal->lastEventId(), 3u);
  EXPECT_EQ(journal->lastGoalId(), 41u);
  EXPECT_EQ(journal->lastMissionSequence(), 2);
  JournalWrite more;
  more.events = {event("m-2", "mission.state", 10.0)};
  EXPECT_EQ(journal->commit(more).value(), std::vector<std::uint64_t>{4});
  EXPECT_EQ(journal->events(3, 10).size(), 1u);
}

TEST_F(JournalTest, TheMissionTimeMarkIsKeptAcrossAReopenAndTheLatestWins) {
  {
    auto journal = openOrFail(path());
    ASSERT_TRUE(journal);
    EXPECT_DOUBLE_EQ(journal->missionTimeMark(), 0.0) << "none yet";
    JournalWrite mark;
    mark.mission_time_mark = 62.5;
    EXPECT_FALSE(mark.empty()) << "a mark alone is a write";
    ASSERT_TRUE(journal->stage(mark));
    mark.mission_time_mark = 72.25;
    ASSERT_TRUE(journal->stage(mark));  // staged, never synced: as serve writes it
    EXPECT_DOUBLE_EQ(journal->missionTimeMark(), 72.25);
  }
  auto reopened = openOrFail(path());
  ASSERT_TRUE(reopened);
  EXPECT_DOUBLE_EQ(reopened->missionTimeMark(), 72.25);
  EXPECT_EQ(reopened->lastEventId(), 0u) << "the mark is no event";
}

TEST_F(JournalTest, FailedWriteStoresNothingAndUsesNoIds) {
  auto journal = openOrFail(path());
  ASSERT_TRUE(journal);
  JournalWrite write;
  write.new_missions = {mission("m-1")};
  write.events = {event("m-1", "mission.submitted", 0.0)};
  ASSERT_TRUE(journal->commit(write));
  JournalWrite broken;
  broken.events = {event("m-1", "mission.state", 1.0)};
  broken.updates.push_back({"m-404", "x", "in_progress", "", false, json::object(), nullptr, 1.0});
  const auto refused = journal->commit(broken);
  EXPECT_FALSE(refused);
  EXPECT_THAT(refused.message(), HasSubstr("m-404"));
  EXPECT_EQ(journal->events(0, 10).size(), 1u);
  JournalWrite duplicate;
  duplicate.new_missions = {mission("m-1")};
  EXPECT_FALSE(journal->commit(duplicate));
  JournalWrite next;
  next.events = {event("m-1", "mission.state", 2.0)};
  EXPECT_EQ(journal->commit(next).value(), std::vector<std::uint64_t>{2});
}

TEST_F(JournalTest, ForeignFilesAreRefusedAndLeftExactlyAsTheyWere) {
  RandomStream random(3, "journal-foreign");
  std::string noise(8192, '\0');
  for (char& c : noise) c = static_cast<char>(random.nextRaw() & 0xFF);
  std::string fake_header = std::string("SQLite format 3") + '\0' + std::string(84, '\0') + std::string(4000, 'x');
  struct Case {
    const char* name;
    std::string content;
    const char* reason;
  };
  const std::vector<Case> cases{
      {"text.db", "mission,state\nm-1,done\n", "too short"},
      {"noise.db", noise, "not an SQLite database"},
      {"empty.db", "", "too short"},
      {"header-only.db", fake_header, "another application"},
  };
  for (const Case& given : cases) {
    SCOPED_TRACE(given.name);
    write(path(given.name), given.content);
    const auto opened = Journal::open(path(given.name));
    ASSERT_FALSE(opened);
    EXPECT_THAT(opened.message(), HasSubstr(given.reason));
    EXPECT_THAT(opened.message(), HasSubstr("not changed"));
    EXPECT_EQ(bytes(path(given.name)), given.content);
    EXPECT_FALSE(fs::exists(path(given.name) + "-wal"));
  }
  // Another program's SQLite database.
  sqlite3* other = nullptr;
  ASSERT_EQ(sqlite3_open(path("other.db").c_str(), &other), SQLITE_OK);
  sqlite3_exec(other, "CREATE TABLE things(x); INSERT INTO things VALUES (1);", nullptr, nullptr, nullptr);
  sqlite3_close(other);
  const std::string before = bytes(path("other.db"));
  const auto refused = Journal::open(path("other.db"));
  ASSERT_FALSE(refused);
  EXPECT_THAT(refused.message(), HasSubstr("application_id 0x00000000"));
  EXPECT_EQ(bytes(path("other.db")), before);
  // Our application id but a newer format, and our id without our tables.
  for (const auto& [name, pragmas] : {std::pair{"newer.db", "PRAGMA application_id = 1112425548; PRAGMA user_version = 7;"},
                                      std::pair{"tables.db", "PRAGMA application_id = 1112425548; PRAGMA user_version = 1;"}}) {
    ASSERT_EQ(sqlite3_open(path(name).c_str(), &other), SQLITE_OK);
    sqlite3_exec(other, pragmas, nullptr, nullptr, nullptr);
    sqlite3_exec(other, "CREATE TABLE things(x);", nullptr, nullptr, nullptr);
    sqlite3_close(other);
    const std::string original = bytes(path(name));
    const auto opened = Journal::open(path(name));
    ASSERT_FALSE(opened) << name;
    EXPECT_THAT(opened.message(), HasSubstr(std::string(name) == "newer.db" ? "format version 7" : "schema"));
    EXPECT_EQ(bytes(path(name)), original) << name;
  }
  EXPECT_FALSE(Journal::open(directory_.string()));  // a directory
}

TEST_F(JournalTest, CorruptJournalIsRefusedAndLeftUntouched) {
  {
    auto journal = openOrFail(path());
    ASSERT_TRUE(journal);
    for (int i = 0; i < 50; ++i) {
      JournalWrite write;
      if (i == 0) write.new_missions = {mission("m-1")};
      write.events = {{0, "m-1", "mission.progress", double(i), {{"padding", std::string(400, 'p')}}}};
      ASSERT_TRUE(journal->commit(write));
    }
  }
  ASSERT_FALSE(fs::exists(path() + "-wal"));  // checkpointed into the file on close
  std::string content = bytes(path());
  ASSERT_GT(content.size(), 4 * 4096u);
  // Scribble over the pages holding the tables (the header stays valid).
  for (std::size_t i = 4096; i < content.size(); i += 7) content[i] = static_cast<char>(0xA5);
  write(path(), content);
  const auto opened = Journal::open(path());
  ASSERT_FALSE(opened);
  EXPECT_THAT(opened.message(), HasSubstr("refused"));
  EXPECT_EQ(bytes(path()), content);
}

TEST_F(JournalTest, SecondOpenOfAJournalInUseIsRefused) {
  auto journal = openOrFail(path());
  ASSERT_TRUE(journal);
  const auto second = Journal::open(path());
  ASSERT_FALSE(second);
  EXPECT_THAT(second.message(), HasSubstr("another process"));
  journal.reset();
  EXPECT_TRUE(Journal::open(path()));
}

TEST_F(JournalTest, WriterKilledMidWriteLeavesEveryAcknowledgedWriteAndAConsistentFile) {
  int acknowledgements[2];
  ASSERT_EQ(::pipe(acknowledgements), 0);
  testing::ChildProcess child = testing::ChildProcess::fork();
  if (child.inChild()) {
    ::close(acknowledgements[0]);
    auto opened = Journal::open(path());
    if (!opened) ::_exit(3);
    Journal& journal = *opened.value();
    for (int i = 1;; ++i) {
      JournalWrite write;
      write.new_missions = {mission("m-" + std::to_string(i))};
      write.events = {event("m-" + std::to_string(i), "mission.submitted", i),
                      {0, "m-" + std::to_string(i), "mission.state", double(i), {{"padding", std::string(2000, 'q')}}}};
      write.goals = {{static_cast<std::uint64_t>(i), "manipulator", "hover", false, double(i), {{"i", i}}}};
      const auto ids = journal.commit(write);
      if (!ids) ::_exit(4);
      const std::uint64_t last = ids.value().back();
      if (::write(acknowledgements[1], &last, sizeof last) != sizeof last) ::_exit(5);
    }
  }
  ::close(acknowledgements[1]);
  std::uint64_t acknowledged = 0;
  std::uint64_t value = 0;
  while (acknowledged < 120 && ::read(acknowledgements[0], &value, sizeof value) == sizeof value) acknowledged = value;
  child.killAndReap();
  const int status = child.waitStatus();
  while (::read(acknowledgements[0], &value, sizeof value) == sizeof value) acknowledged = value;
  ::close(acknowledgements[0]);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the writer stopped by itself with " << WEXITSTATUS(status);
  ASSERT_GE(acknowledged, 120u);

  auto journal = openOrFail(path());
  ASSERT_TRUE(journal);
  const std::vector<JournalEvent> events = journal->events(0, SIZE_MAX);
  const std::vector<JournalMission> missions = journal->missions();
  // Every acknowledged write is there; nothing half-written: each mission has both its events.
  EXPECT_GE(events.size(), acknowledged);
  ASSERT_EQ(events.size(), 2 * missions.size());
  std::set<std::string> mission_ids;
  for (const JournalMission& stored : missions) mission_ids.insert(stored.id);
  for (std::size_t i = 0; i < events.size(); ++i) {
    EXPECT_EQ(events[i].id, i + 1);
    EXPECT_TRUE(mission_ids.contains(events[i].mission_id));
    if (events[i].type == "mission.state") {
      EXPECT_EQ(events[i].data["padding"].get<std::string>().size(), 2000u);
    }
  }
  EXPECT_EQ(journal->lastGoalId(), missions.size());
  JournalWrite after;
  after.events = {event("m-1", "mission.state", 0.0)};
  EXPECT_EQ(journal->commit(after).value(), std::vector<std::uint64_t>{events.size() + 1});
}

TEST_F(JournalTest, ReconciliationMarksUnconfirmedMissionsInterrupted) {
  auto journal = openOrFail(path());
  ASSERT_TRUE(journal);
  JournalWrite write;
  for (const char* id : {"m-done", "m-curing", "m-approaching", "m-queued"}) write.new_missions.push_back(mission(id));
  // Which vehicles a mission still works with is in its snapshot: here the
  // sprayer has gone home and the manipulator works on.
  const json curing = workingSnapshot();
  const json approaching = workingSnapshot();
  write.updates = {{"m-done", "completed", "completed", "", true, json::object(), nullptr, 5.0},
                   {"m-curing", "cure/hold", "in_progress", "", true, json::object(), curing, 5.0},
                   {"m-approaching", "approach", "in_progress", "", true, json::object(), approaching, 5.0}};
  write.goals = {{12, "manipulator", "hold", false, 4.0, json::object()}};
  ASSERT_TRUE(journal->commit(write));
  const std::map<std::string, JournalGoal> goals = journal->lastGoalPerVehicle();
  ASSERT_EQ(goals.at("manipulator").goal_id, 12u);
  VehicleStateMessage still_holding;
  still_holding.vehicle_id = "manipulator";
  still_holding.active_goal_id = 12;
  const std::map<std::string, VehicleStateMessage> states{{"manipulator", still_holding}};
  EXPECT_TRUE(agentsStillRunJournaledGoals(journal->missions()[1], goals, states));
  EXPECT_FALSE(agentsStillRunJournaledGoals(journal->missions()[1], goals, {}));

  const auto outcome = reconcileInFlightMissions(
      *journal, [](const JournalMission& stored) { return stored.id == "m-curing"; }, 0.0);
  ASSERT_TRUE(outcome) << outcome.message();
  EXPECT_EQ(outcome.value().reattach, std::vector<std::string>{"m-curing"});
  EXPECT_EQ(outcome.value().interrupted, std::vector<std::string>{"m-approaching"});
  EXPECT_EQ(outcome.value().requeue, std::vector<std::string>{"m-queued"});
  const auto interrupted = journal->mission("m-approaching");
  ASSERT_TRUE(interrupted);
  EXPECT_EQ(interrupted->outcome, "interrupted");
  EXPECT_EQ(interrupted->view["state"], "interrupted");
  EXPECT_THAT(interrupted->reason, HasSubstr("no agent confirmed"));
  EXPECT_EQ(interrupted->snapshot, approaching);  // kept for the record
  const std::vector<JournalEvent> events = journal->events(0, 10);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].type, "mission.interrupted");
  EXPECT_EQ(events[0].data["from"], "approach");
  EXPECT_EQ(journal->mission("m-curing")->outcome, "in_progress");
}

class CheckingLink final : public VehicleLink {
 public:
  explicit CheckingLink(const Journal& journal) : journal_(journal) {}
  void send(const SkillGoal& goal) override {
    journaled_before_sending = journaled_before_sending && journal_.lastGoalId() == goal.goal_id;
    ++sent;
  }
  LinkInbox poll() override { return {}; }
  const Journal& journal_;
  bool journaled_before_sending = true;
  int sent = 0;
};

TEST_F(JournalTest, GoalsAreJournaledBeforeTheyLeave) {
  auto journal = openOrFail(path());
  ASSERT_TRUE(journal);
  CheckingLink inner(*journal);
  JournalingVehicleLink link(inner, *journal);
  for (std::uint64_t id = 1; id <= 5; ++id) {
    link.setTime(double(id));
    SkillGoal goal;
    goal.vehicle_id = id % 2 ? "sprayer" : "manipulator";
    goal.goal_id = id;
    goal.kind = SkillKind::go_to;
    goal.target = Vector3(1.0, 2.0, double(id));
    link.send(goal);
  }
  EXPECT_EQ(inner.sent, 5);
  EXPECT_TRUE(inner.journaled_before_sending);
  EXPECT_EQ(link.unjournaledGoals(), 0);
  const auto goals = journal->lastGoalPerVehicle();
  EXPECT_EQ(goals.at("sprayer").goal_id, 5u);
  EXPECT_EQ(goals.at("manipulator").goal_id, 4u);
  EXPECT_EQ(goals.at("manipulator").goal["target"], json::array({1.0, 2.0, 4.0}));
  EXPECT_EQ(goals.at("manipulator").kind, "go_to");
}

}  // namespace
}  // namespace bondline::orchestrator
