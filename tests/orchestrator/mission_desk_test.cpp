// The mission desk without HTTP: typed missions and commands over a real
// Orchestrator, a real journal and two scripted agents. What a caller can see
// (records, the event log) has been committed to the journal first; a journal
// that cannot be written shows nothing new; ids continue across a reload.
#include "bondline/orchestrator/mission_desk.hpp"

#include <gmock/gmock.h>
#include <sqlite3.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <thread>

#include "support/desk_rig.hpp"
#include "support/scratch_directory.hpp"
#include "support/scripted_vehicle_link.hpp"

namespace bondline::testing {
namespace {

using ::testing::HasSubstr;
using behaviors::MissionCommand;
using behaviors::MissionOutcome;
using behaviors::MissionState;
using behaviors::MissionStatePath;
using orchestrator::DeskChange;
using orchestrator::DeskCode;
using orchestrator::MissionEventType;
namespace fs = std::filesystem;

const Vector3 kTarget = kDeskRigTarget;

MissionSpec mission(const std::string& id = {}, double cure_s = 20.0) {
  MissionSpec spec;
  spec.id = id;
  spec.target = kTarget;
  spec.normal = -Vector3::UnitX();
  spec.force_n = 5.0;
  spec.cure_s = cure_s;
  spec.worklife_s = 300.0;
  spec.sensor_type = "strain";
  spec.sprayer_id = "sprayer";
  spec.manipulator_id = "manipulator";
  return spec;
}

// The desk rig with the typed views the desk tests read.
struct DeskHarness : DeskRig {
  using DeskRig::DeskRig;
  MissionStatePath state(const std::string& id) const { return desk->record(id)->report.state_path; }
  bool reaches(const std::string& id, MissionStatePath path, double max_s = 600.0) {
    return runUntil([&] { return state(id) == path; }, max_s);
  }
  std::vector<orchestrator::MissionLogEvent> events(const std::string& mission_id = {}) const {
    return desk->events(mission_id, 0, SIZE_MAX).events;
  }
};

// Holds SQLite's write lock on the journal from a second connection, as a
// stuck writer or a full disk would: every commit of the desk fails meanwhile.
class JournalBlocker {
 public:
  explicit JournalBlocker(const std::string& path) {
    if (sqlite3_open_v2(path.c_str(), &database_, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK ||
        sqlite3_exec(database_, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr) != SQLITE_OK) {
      throw std::runtime_error("cannot take the journal's write lock");
    }
  }
  ~JournalBlocker() {
    sqlite3_exec(database_, "ROLLBACK", nullptr, nullptr, nullptr);
    sqlite3_close(database_);
  }

 private:
  sqlite3* database_ = nullptr;
};

class MissionDeskTest : public ::testing::Test {
 protected:
  std::string journalPath() const { return (directory_ / "journal.db").string(); }
  const ScratchDirectory directory_;
};

// What the desk shows and what the journal holds, event for event.
void expectLogIsJournaled(const DeskHarness& harness) {
  const std::vector<orchestrator::MissionLogEvent> shown = harness.events();
  const std::vector<orchestrator::JournalEvent> stored = harness.journal->events(0, SIZE_MAX);
  ASSERT_EQ(shown.size(), stored.size()) << "at t = " << harness.now;
  for (std::size_t i = 0; i < shown.size(); ++i) {
    EXPECT_EQ(shown[i].id, stored[i].id);
    EXPECT_EQ(orchestrator::missionEventTypeName(shown[i].type), stored[i].type);
    EXPECT_EQ(shown[i].data, stored[i].data);
  }
}

TEST(CureFitsFlightTime, GivenTheManipulatorsRemainingFlightTimeThenALongerCureIsRefusedNamingIt) {
  MissionSpec spec = mission("m", 300.0);
  const behaviors::MissionPolicy policy;
  // (30 + 15 + 300 + 10 + 10) * 1.25 = 456.25 s
  EXPECT_FALSE(orchestrator::checkCureFitsFlightTime(spec, 456.25, policy));
  const auto refused = orchestrator::checkCureFitsFlightTime(spec, 456.0, policy);
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->field, "cure_s");
  EXPECT_THAT(refused->reason, HasSubstr("needs about 456 s"));
  EXPECT_THAT(refused->reason, HasSubstr("manipulator 'manipulator' has 456 s left"));
}

TEST_F(MissionDeskTest, GivenATypedMissionThenItRunsToTheEndAndEverythingShownIsJournaledFirst) {
  DeskHarness harness(journalPath());
  harness.step();  // the fleet reports in
  const Result<DeskChange, DeskCode> submitted = harness.desk->submit(mission());
  ASSERT_TRUE(submitted.ok()) << submitted.message() << joinFieldIssues(submitted.issues());
  EXPECT_EQ(submitted.value().mission_id, "m-1");
  ASSERT_TRUE(submitted.value().mission);
  EXPECT_EQ(submitted.value().mission->report.state_path, MissionState::preflight);
  expectLogIsJournaled(harness);
  // At every step: what a caller can see of the mission is what the journal holds.
  while (harness.desk->record("m-1")->report.outcome == MissionOutcome::in_progress && harness.now < 600.0) {
    harness.step();
    const orchestrator::MissionRecord record = *harness.desk->record("m-1");
    EXPECT_EQ(harness.journal->mission("m-1")->state, record.report.state_path.text()) << "t = " << harness.now;
    expectLogIsJournaled(harness);
  }
  EXPECT_EQ(harness.desk->record("m-1")->report.outcome, MissionOutcome::completed);

  std::vector<MissionStatePath> entered;
  std::vector<MissionEventType> types;
  for (const orchestrator::MissionLogEvent& event : harness.events("m-1")) {
    types.push_back(event.type);
    if (event.type == MissionEventType::state) entered.push_back(event.to);
  }
  ASSERT_FALSE(types.empty());
  EXPECT_EQ(types.front(), MissionEventType::submitted);
  EXPECT_EQ(types.back(), MissionEventType::finished);
  EXPECT_THAT(types, ::testing::Contains(MissionEventType::progress));
  for (const MissionState state : {MissionState::preflight, MissionState::spray_spraying, MissionState::detect_search,
                                   MissionState::approach, MissionState::contact, MissionState::cure_hold,
                                   MissionState::detach, MissionState::completed}) {
    EXPECT_THAT(entered, ::testing::Contains(MissionStatePath(state))) << MissionStatePath(state).text();
  }
  EXPECT_TRUE(harness.desk->events("m-1", harness.events("m-1").back().id, 10).complete);
  EXPECT_EQ(harness.journal->mission("m-1")->snapshot["format"], "bondline.sensor_mount_mission/1");
  EXPECT_EQ(harness.journal->lastGoalId(), harness.agents.received.back().goal_id);
}

TEST_F(MissionDeskTest, GivenAJournalThatCannotBeWrittenThenNothingNewIsShownAndSubmitIsUnavailable) {
  DeskHarness harness(journalPath());
  harness.step();
  ASSERT_TRUE(harness.desk->submit(mission("first")).ok());
  ASSERT_TRUE(harness.reaches("first", MissionState::spray_transit));
  const std::size_t shown_before = harness.events().size();
  {
    JournalBlocker blocker(journalPath());
    // The machine goes on (the vehicles stay commanded), but nothing it did is
    // shown: no event the journal does not hold.
    for (int i = 0; i < 100; ++i) harness.step();
    expectLogIsJournaled(harness);
    EXPECT_EQ(harness.events().size(), shown_before);
    EXPECT_THAT(harness.desk->health().journal_error, HasSubstr("journal"));
    const Result<DeskChange, DeskCode> refused = harness.desk->submit(mission("second"));
    EXPECT_EQ(refused.code(), DeskCode::unavailable);
    EXPECT_FALSE(harness.desk->record("second"));
    const Result<DeskChange, DeskCode> command = harness.desk->command("first", MissionCommand::pause());
    EXPECT_EQ(command.code(), DeskCode::unavailable);
  }
  EXPECT_FALSE(harness.journal->mission("second"));
  EXPECT_EQ(harness.desk->records().size(), 1u);
}

TEST_F(MissionDeskTest, GivenConcurrentSubmissionsThenEachIsDurableWhenAcceptedAndTheyShareFsyncs) {
  DeskHarness harness(journalPath());
  harness.step();
  constexpr int kClients = 8;
  constexpr int kEach = 15;
  std::atomic<int> refused{0};
  std::atomic<int> answered_before_durable{0};
  std::vector<std::thread> clients;
  for (int client = 0; client < kClients; ++client) {
    clients.emplace_back([&, client] {
      for (int i = 0; i < kEach; ++i) {
        const std::uint64_t staged_before = harness.journal->stagedTicket();
        const auto submitted = harness.desk->submit(mission(std::string("c").append(std::to_string(client)).append("-").append(std::to_string(i))));
        if (!submitted.ok()) {
          ++refused;
          continue;
        }
        // Its writes were staged after staged_before: accepted means durable past it.
        if (harness.journal->durableTicket() <= staged_before) ++answered_before_durable;
      }
    });
  }
  for (std::thread& client : clients) client.join();
  EXPECT_EQ(refused.load(), 0);
  EXPECT_EQ(answered_before_durable.load(), 0);
  EXPECT_EQ(harness.desk->records().size(), std::size_t{kClients * kEach});
  EXPECT_EQ(harness.journal->missions().size(), std::size_t{kClients * kEach});
  EXPECT_EQ(harness.journal->durableTicket(), harness.journal->stagedTicket());
  const orchestrator::JournalSyncStatistics statistics = harness.journal->syncStatistics();
  EXPECT_GT(statistics.largest_batch, 1u) << statistics.syncs << " fsyncs for " << statistics.synced_writes << " writes";
  expectLogIsJournaled(harness);
}

TEST_F(MissionDeskTest, GivenTypedCommandsThenTheMachineCarriesThemOutAndTheLogNamesThem) {
  DeskHarness harness(journalPath());
  harness.step();
  ASSERT_TRUE(harness.desk->submit(mission("m", 30.0)).ok());
  ASSERT_TRUE(harness.desk->submit(mission("waiting")).ok());
  ASSERT_TRUE(harness.reaches("m", MissionState::cure_hold));
  EXPECT_EQ(harness.desk->command("m", MissionCommand::resume()).code(), DeskCode::conflict);
  const Result<DeskChange, DeskCode> paused = harness.desk->command("m", MissionCommand::pause());
  ASSERT_TRUE(paused.ok()) << paused.message();
  EXPECT_EQ(paused.value().mission->report.state_path, MissionState::paused);
  EXPECT_EQ(paused.value().mission->report.paused_in, MissionStatePath(MissionState::cure_hold));
  const Result<DeskChange, DeskCode> resumed = harness.desk->command("m", MissionCommand::resume());
  ASSERT_TRUE(resumed.ok()) << resumed.message();
  EXPECT_EQ(resumed.value().mission->report.state_path, MissionState::cure_hold);
  // A queued mission can only be aborted; its reason is kept.
  EXPECT_EQ(harness.desk->command("waiting", MissionCommand::pause()).code(), DeskCode::conflict);
  const Result<DeskChange, DeskCode> cancelled = harness.desk->command("waiting", MissionCommand::abort("site closed"));
  ASSERT_TRUE(cancelled.ok()) << cancelled.message();
  EXPECT_EQ(cancelled.value().mission->report.outcome, MissionOutcome::aborted);
  EXPECT_EQ(cancelled.value().mission->report.reason, "site closed");
  const Result<DeskChange, DeskCode> aborted = harness.desk->command("m", MissionCommand::abort("gusts over 8 m/s"));
  ASSERT_TRUE(aborted.ok()) << aborted.message();
  EXPECT_EQ(aborted.value().mission->report.outcome, MissionOutcome::aborted);
  EXPECT_EQ(aborted.value().mission->report.reason, "gusts over 8 m/s");
  EXPECT_EQ(harness.desk->command("m", MissionCommand::abort("twice")).code(), DeskCode::conflict);
  EXPECT_EQ(harness.desk->command("nope", MissionCommand::pause()).code(), DeskCode::not_found);

  std::vector<nlohmann::json> commands;
  for (const orchestrator::MissionLogEvent& event : harness.events("m")) {
    if (event.type == MissionEventType::command) commands.push_back(event.data);
  }
  EXPECT_EQ(commands, (std::vector<nlohmann::json>{{{"command", "pause"}},
                                                   {{"command", "resume"}},
                                                   {{"command", "abort"}, {"reason", "gusts over 8 m/s"}}}));
  EXPECT_EQ(harness.journal->mission("m")->outcome, "aborted");
  expectLogIsJournaled(harness);
}

TEST_F(MissionDeskTest, GivenABadMissionThenEveryProblemIsNamedAndNothingIsJournaled) {
  DeskHarness harness(journalPath());
  harness.step();
  MissionSpec bad = mission("bad");
  bad.force_n = 80.0;
  bad.sprayer_id = "sprayer-9";
  const Result<DeskChange, DeskCode> invalid = harness.desk->submit(bad);
  EXPECT_EQ(invalid.code(), DeskCode::invalid);
  EXPECT_EQ(joinFieldIssues(invalid.issues()), "force_n: must be within [0.1, 50] N, got 80");
  bad.force_n = 5.0;
  const Result<DeskChange, DeskCode> unknown = harness.desk->submit(bad);
  EXPECT_EQ(unknown.code(), DeskCode::invalid);
  EXPECT_THAT(joinFieldIssues(unknown.issues()), HasSubstr("sprayer: no vehicle 'sprayer-9' in the fleet"));
  const Result<DeskChange, DeskCode> too_long = harness.desk->submit(mission("long", 1500.0));
  EXPECT_THAT(joinFieldIssues(too_long.issues()), HasSubstr("cure_s: a cure of 1500 s"));
  EXPECT_TRUE(harness.journal->missions().empty());
  EXPECT_EQ(harness.journal->lastEventId(), 0u);
  EXPECT_TRUE(harness.desk->records().empty());
  ASSERT_TRUE(harness.desk->submit(mission("once")).ok());
  EXPECT_EQ(harness.desk->submit(mission("once")).code(), DeskCode::conflict);
}

TEST_F(MissionDeskTest, GivenAReloadThenTheLogComesBackTypedAndIdsAndNamesContinue) {
  std::uint64_t last_event = 0;
  std::vector<orchestrator::MissionLogEvent> before;
  {
    DeskHarness harness(journalPath());
    harness.step();
    ASSERT_TRUE(harness.desk->submit(mission()).ok());
    ASSERT_TRUE(harness.runUntil([&] { return harness.desk->record("m-1")->report.outcome != MissionOutcome::in_progress; }));
    ASSERT_TRUE(harness.desk->setResult("m-1", {{"bond", "formed"}}).ok());
    ASSERT_TRUE(harness.desk->submit(mission()).ok());
    ASSERT_TRUE(harness.reaches("m-2", MissionState::cure_hold));
    before = harness.events();
    last_event = before.back().id;
  }  // gone without a word, as after SIGKILL
  DeskHarness reloaded(journalPath(), true);
  const std::vector<orchestrator::MissionLogEvent> after = reloaded.events();
  ASSERT_EQ(after.size(), before.size() + 1);  // every event, then the interruption
  for (std::size_t i = 0; i < before.size(); ++i) {
    EXPECT_EQ(after[i].id, before[i].id);
    EXPECT_EQ(after[i].type, before[i].type);
    EXPECT_EQ(after[i].from, before[i].from);
    EXPECT_EQ(after[i].to, before[i].to);
  }
  EXPECT_EQ(after.back().type, MissionEventType::interrupted);
  EXPECT_EQ(after.back().mission_id, "m-2");

  const orchestrator::MissionRecord first = *reloaded.desk->record("m-1");
  EXPECT_FALSE(first.live);
  EXPECT_EQ(first.report.outcome, MissionOutcome::completed);
  EXPECT_EQ(first.result, (nlohmann::json{{"bond", "formed"}}));
  EXPECT_EQ(first.spec.cure_s, 20.0) << "the journaled spec reads back typed";
  const orchestrator::MissionRecord second = *reloaded.desk->record("m-2");
  EXPECT_EQ(second.report.state_path, MissionState::interrupted);
  EXPECT_EQ(second.report.outcome, MissionOutcome::interrupted);
  EXPECT_EQ(reloaded.desk->command("m-2", MissionCommand::pause()).code(), DeskCode::conflict);

  reloaded.step();
  const Result<DeskChange, DeskCode> third = reloaded.desk->submit(mission());
  ASSERT_TRUE(third.ok()) << third.message();
  EXPECT_EQ(third.value().mission_id, "m-3");
  EXPECT_GT(reloaded.events().back().id, last_event + 1);
  expectLogIsJournaled(reloaded);
}

TEST_F(MissionDeskTest, GivenAMissionARestartInterruptedThenOneRequeueQueuesItsSpecAgainAndOnlyAnInterruptedOne) {
  {
    DeskHarness harness(journalPath());
    harness.step();
    ASSERT_TRUE(harness.desk->submit(mission("done")).ok());
    ASSERT_TRUE(harness.runUntil([&] { return harness.desk->record("done")->report.outcome != MissionOutcome::in_progress; }));
    MissionSpec cut = mission("cut", 25.0);
    cut.force_n = 6.5;
    ASSERT_TRUE(harness.desk->submit(cut).ok());
    ASSERT_TRUE(harness.reaches("cut", MissionState::cure_hold));
  }  // the world went away with the process
  DeskHarness reloaded(journalPath(), true);
  reloaded.step();
  ASSERT_EQ(reloaded.desk->record("cut")->report.outcome, MissionOutcome::interrupted);
  const std::uint64_t events_before = reloaded.events().size();

  // Only an interrupted mission: a completed one, a live one and an unknown
  // id are refused, and nothing is journaled for them.
  const Result<DeskChange, DeskCode> completed = reloaded.desk->requeue("done");
  EXPECT_EQ(completed.code(), DeskCode::conflict);
  EXPECT_THAT(completed.message(), HasSubstr("'done' is completed"));
  EXPECT_EQ(reloaded.desk->requeue("nobody").code(), DeskCode::not_found);
  EXPECT_EQ(reloaded.events().size(), events_before);

  const Result<DeskChange, DeskCode> again = reloaded.desk->requeue("cut");
  ASSERT_TRUE(again.ok()) << again.message();
  EXPECT_EQ(again.value().mission_id, "cut-r1");
  const orchestrator::MissionRecord requeued = *reloaded.desk->record("cut-r1");
  EXPECT_TRUE(requeued.live);
  EXPECT_EQ(requeued.spec.cure_s, 25.0) << "the interrupted mission's own spec";
  EXPECT_EQ(requeued.spec.force_n, 6.5);
  EXPECT_EQ(requeued.spec.target, reloaded.desk->record("cut")->spec.target);
  const std::vector<orchestrator::MissionLogEvent> after = reloaded.events();
  ASSERT_GT(after.size(), events_before);
  EXPECT_EQ(after[events_before].type, MissionEventType::submitted);
  EXPECT_EQ(after[events_before].mission_id, "cut-r1");
  EXPECT_EQ(reloaded.desk->record("cut")->report.outcome, MissionOutcome::interrupted) << "the original stays as it was";
  // A live mission is no interrupted one; a second requeue takes the next name,
  // or the one given.
  EXPECT_EQ(reloaded.desk->requeue("cut-r1").code(), DeskCode::conflict);
  const Result<DeskChange, DeskCode> named = reloaded.desk->requeue("cut", "pier-again");
  ASSERT_TRUE(named.ok()) << named.message();
  EXPECT_EQ(named.value().mission_id, "pier-again");
  EXPECT_EQ(reloaded.desk->requeue("cut", "pier-again").code(), DeskCode::conflict) << "the id is taken";
  EXPECT_EQ(reloaded.desk->requeue("cut").value().mission_id, "cut-r2");
  // The requeued mission runs to its end like any other.
  ASSERT_TRUE(reloaded.runUntil([&] { return reloaded.desk->record("cut-r1")->report.outcome != MissionOutcome::in_progress; }));
  EXPECT_EQ(reloaded.desk->record("cut-r1")->report.outcome, MissionOutcome::completed);
  expectLogIsJournaled(reloaded);
}

TEST_F(MissionDeskTest, GivenAgentsThatKeptRunningThenTheReloadedDeskCarriesTheMissionOn) {
  ScriptedVehicleLink agents(kTarget + Vector3(0.0, 0.02, -0.01), -Vector3::UnitX());
  double killed_at = 0.0;
  std::uint64_t last_event = 0;
  {
    DeskHarness harness(journalPath(), false, &agents);
    harness.step();
    ASSERT_TRUE(harness.desk->submit(mission("m", 30.0)).ok());
    ASSERT_TRUE(harness.reaches("m", MissionState::cure_hold));
    for (int i = 0; i < 80; ++i) harness.step();
    killed_at = harness.now;
    last_event = harness.events().back().id;
  }
  DeskHarness reloaded(journalPath(), true, &agents, killed_at);
  const orchestrator::MissionRecord record = *reloaded.desk->record("m");
  EXPECT_TRUE(record.live);
  EXPECT_EQ(record.report.state_path, MissionState::cure_hold);
  ASSERT_TRUE(reloaded.runUntil([&] { return reloaded.desk->record("m")->report.outcome == MissionOutcome::completed; }));
  EXPECT_GT(reloaded.events("m").back().id, last_event);
  EXPECT_EQ(reloaded.events("m").back().type, MissionEventType::finished);
  EXPECT_EQ(reloaded.journal->mission("m")->outcome, "completed");
}

TEST(MissionEventType, GivenEveryTypeThenItsNameReadsBack) {
  for (const MissionEventType type : {MissionEventType::submitted, MissionEventType::state, MissionEventType::command,
                                      MissionEventType::progress, MissionEventType::result, MissionEventType::finished,
                                      MissionEventType::interrupted}) {
    EXPECT_EQ(orchestrator::missionEventTypeFromName(orchestrator::missionEventTypeName(type)), type);
  }
  EXPECT_FALSE(orchestrator::missionEventTypeFromName("service.tick"));
}

}  // namespace
}  // namespace bondline::testing
