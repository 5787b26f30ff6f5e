// The journal's group commit: a staged write is visible at once and made
// durable by waitDurable, whose one fsync of the WAL covers every write staged
// before it; writers committing at the same time share fsyncs; a process
// killed between staging and syncing keeps every write it reported durable.
#include <gmock/gmock.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <set>
#include <thread>

#include "bondline/orchestrator/journal.hpp"
#include "support/child_process.hpp"
#include "support/scratch_directory.hpp"

namespace bondline::orchestrator {
namespace {

namespace fs = std::filesystem;

JournalWrite submission(const std::string& id) {
  JournalWrite write;
  JournalMission mission;
  mission.id = id;
  mission.request = {{"site", "pier-wall"}};
  mission.spec = {{"id", id}};
  write.new_missions.push_back(mission);
  write.events.push_back({0, id, "mission.submitted", 0.0, {{"id", id}}});
  return write;
}

class JournalGroupCommitTest : public ::testing::Test {
 protected:
  std::string path() const { return (directory_ / "journal.db").string(); }
  std::unique_ptr<Journal> open() const {
    auto opened = Journal::open(path());
    if (!opened) ADD_FAILURE() << opened.message();
    return opened ? std::move(opened.value()) : nullptr;
  }
  const testing::ScratchDirectory directory_;
};

TEST_F(JournalGroupCommitTest, GivenAJournalThenSqliteDoesNotSyncEachCommitAndTheWalIsThereToSync) {
  const auto journal = open();
  ASSERT_TRUE(journal);
  EXPECT_EQ(journal->journalMode(), "wal");
  EXPECT_EQ(journal->synchronousLevel(), 1);  // NORMAL: the fsync is waitDurable's, once per batch
  EXPECT_TRUE(fs::exists(path() + "-wal"));
  EXPECT_EQ(journal->stagedTicket(), 0u);
  EXPECT_EQ(journal->durableTicket(), 0u);
}

TEST_F(JournalGroupCommitTest, GivenStagedWritesThenTheyShowAtOnceAndOneSyncMakesThemAllDurable) {
  const auto journal = open();
  ASSERT_TRUE(journal);
  std::vector<std::uint64_t> tickets;
  for (const char* id : {"a", "b", "c"}) {
    const auto staged = journal->stage(submission(id));
    ASSERT_TRUE(staged) << staged.message();
    tickets.push_back(staged.value().ticket);
  }
  EXPECT_EQ(tickets, (std::vector<std::uint64_t>{1, 2, 3}));
  EXPECT_EQ(journal->missions().size(), 3u);  // visible before any sync
  EXPECT_EQ(journal->durableTicket(), 0u);
  EXPECT_EQ(journal->syncStatistics().syncs, 0u);

  // Waiting for the first syncs everything staged so far: one fsync, a batch of three.
  ASSERT_TRUE(journal->waitDurable(tickets[0]));
  EXPECT_EQ(journal->durableTicket(), 3u);
  JournalSyncStatistics statistics = journal->syncStatistics();
  EXPECT_EQ(statistics.syncs, 1u);
  EXPECT_EQ(statistics.last_batch, 3u);
  EXPECT_EQ(statistics.synced_writes, 3u);
  EXPECT_GT(statistics.last_sync_s, 0.0);
  // The others are durable already: no further fsync.
  ASSERT_TRUE(journal->waitDurable(tickets[2]));
  ASSERT_TRUE(journal->waitDurable(0));
  EXPECT_EQ(journal->syncStatistics().syncs, 1u);
  // commit() = stage + wait: one more write, one more fsync.
  const auto committed = journal->commit(submission("d"));
  ASSERT_TRUE(committed) << committed.message();
  EXPECT_EQ(committed.value(), std::vector<std::uint64_t>{4});
  EXPECT_EQ(journal->durableTicket(), 4u);
  statistics = journal->syncStatistics();
  EXPECT_EQ(statistics.syncs, 2u);
  EXPECT_EQ(statistics.last_batch, 1u);
  EXPECT_EQ(statistics.largest_batch, 3u);
}

TEST_F(JournalGroupCommitTest, GivenConcurrentWritersThenEveryCommitIsDurableAndTheyShareFsyncs) {
  const auto journal = open();
  ASSERT_TRUE(journal);
  constexpr int kWriters = 8;
  constexpr int kCommitsEach = 40;
  std::atomic<int> failures{0};
  std::atomic<int> returned_before_durable{0};
  std::vector<std::vector<std::uint64_t>> event_ids(kWriters);
  std::vector<std::thread> writers;
  for (int writer = 0; writer < kWriters; ++writer) {
    writers.emplace_back([&, writer] {
      for (int i = 0; i < kCommitsEach; ++i) {
        const std::uint64_t staged_before = journal->stagedTicket();
        const auto committed = journal->commit(submission(std::string("w").append(std::to_string(writer)).append("-").append(std::to_string(i))));
        if (!committed) {
          ++failures;
          return;
        }
        // Its own write came after staged_before: durable means past it.
        if (journal->durableTicket() <= staged_before) ++returned_before_durable;
        event_ids[writer].push_back(committed.value().at(0));
      }
    });
  }
  for (std::thread& writer : writers) writer.join();
  ASSERT_EQ(failures.load(), 0);
  EXPECT_EQ(returned_before_durable.load(), 0);
  constexpr std::uint64_t kTotal = kWriters * kCommitsEach;
  std::set<std::uint64_t> ids;
  for (const auto& each : event_ids) ids.insert(each.begin(), each.end());
  ASSERT_EQ(ids.size(), kTotal);  // every id given once, 1..320
  EXPECT_EQ(*ids.begin(), 1u);
  EXPECT_EQ(*ids.rbegin(), kTotal);
  EXPECT_EQ(journal->durableTicket(), kTotal);
  const JournalSyncStatistics statistics = journal->syncStatistics();
  EXPECT_EQ(statistics.synced_writes, kTotal);
  // Eight writers for ~2 ms fsyncs: while one syncs the others stage, so
  // batches form. Strictly fewer fsyncs than writes is the group commit.
  EXPECT_LT(statistics.syncs, kTotal) << "largest batch " << statistics.largest_batch;
  EXPECT_GT(statistics.largest_batch, 1u);
  EXPECT_EQ(journal->missions().size(), kTotal);
}

TEST_F(JournalGroupCommitTest, GivenAWriterKilledWhileStagingAheadThenEveryWriteItReportedDurableIsThere) {
  int reports[2];
  ASSERT_EQ(::pipe(reports), 0);
  testing::ChildProcess child = testing::ChildProcess::fork();
  if (child.inChild()) {
    ::close(reports[0]);
    auto opened = Journal::open(path());
    if (!opened) ::_exit(3);
    Journal& journal = *opened.value();
    // Stages ten at a time, syncs once, reports the last durable index.
    for (std::uint64_t i = 1;; ++i) {
      const auto staged = journal.stage(submission("m-" + std::to_string(i)));
      if (!staged) ::_exit(4);
      if (i % 10 != 0) continue;
      if (!journal.waitDurable(staged.value().ticket)) ::_exit(5);
      if (::write(reports[1], &i, sizeof i) != sizeof i) ::_exit(6);
    }
  }
  ::close(reports[1]);
  std::uint64_t reported = 0;
  std::uint64_t value = 0;
  while (reported < 200 && ::read(reports[0], &value, sizeof value) == sizeof value) reported = value;
  child.killAndReap();
  while (::read(reports[0], &value, sizeof value) == sizeof value) reported = value;
  ::close(reports[0]);
  ASSERT_TRUE(WIFSIGNALED(child.waitStatus())) << "the writer stopped by itself with " << WEXITSTATUS(child.waitStatus());
  ASSERT_GE(reported, 200u);

  const auto journal = open();
  ASSERT_TRUE(journal);
  const std::vector<JournalMission> missions = journal->missions();
  ASSERT_GE(missions.size(), reported);
  for (std::uint64_t i = 1; i <= reported; ++i) {
    ASSERT_TRUE(journal->mission("m-" + std::to_string(i))) << "durable write " << i << " is missing";
  }
  // Nothing half-written: each stored mission has its event.
  EXPECT_EQ(journal->events(0, SIZE_MAX).size(), missions.size());
}

}  // namespace
}  // namespace bondline::orchestrator
