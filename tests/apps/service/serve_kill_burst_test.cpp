// Group commit under a SIGKILL: many clients submit missions to `bondline
// serve` at once, the process is killed in the middle of the burst, and a
// restart on the same journal shows every mission that was answered 201 --
// an acknowledgement is only sent once the batch holding it is durable.
// (A SIGKILL leaves the kernel's page cache, so this checks that nothing is
// acknowledged before it is in the journal; that the acknowledgement also
// waits for the fsync, against a power cut, is journal_group_commit_test's
// and the desk test's durable-ticket checks.)
#include <gtest/gtest.h>

#include <atomic>
#include <csignal>
#include <mutex>
#include <set>
#include <thread>

#include "apps/service/service_test_support.hpp"

namespace bondline::testing {
namespace {

using nlohmann::json;

constexpr int kClients = 16;
constexpr std::size_t kAcknowledgedBeforeKill = 300;  // the kill comes once this many got their 201
constexpr double kBurstTimeout_s = 60.0;
constexpr double kCure_s = 300.0;  // bridge_mission's resin needs 300 s under force (a shorter cure is refused)

TEST(ServeKillBurst, GivenServeKilledMidBurstThenEveryAcknowledgedMissionIsThereAfterTheRestart) {
  ScratchDirectory directory("serve-kill-burst");
  const std::string journal = directory.path("journal.sqlite");
  std::mutex acknowledged_mutex;
  std::set<std::string> acknowledged;
  std::atomic<int> unexpected_answers{0};
  std::atomic<int> failed_after_kill{0};
  std::atomic<bool> killed{false};
  {
    ServeProcess serve(journal, {"--rtf", "0", "--quiet"});
    ASSERT_TRUE(serve.ready()) << serve.failure();
    std::vector<std::thread> clients;
    for (int client = 0; client < kClients; ++client) {
      clients.emplace_back([&, client] {
        const api::HttpClient http = serve.client(std::chrono::milliseconds(5'000));
        const auto start = std::chrono::steady_clock::now();
        for (int i = 0; secondsSince(start) < kBurstTimeout_s; ++i) {
          const std::string id = "burst-" + std::to_string(client) + "-" + std::to_string(i);
          const api::ClientResponse response = http.request("POST", "/v1/missions", missionRequest(id, kCure_s).dump());
          if (response.status == 201) {
            std::lock_guard lock(acknowledged_mutex);
            acknowledged.insert(id);
          } else if (killed.load()) {
            ++failed_after_kill;  // refused or cut off by the kill: no promise was made
            return;
          } else {
            ++unexpected_answers;
            return;
          }
        }
      });
    }
    const bool enough = pollFor(
        [&] {
          std::lock_guard lock(acknowledged_mutex);
          return acknowledged.size() >= kAcknowledgedBeforeKill || unexpected_answers.load() > 0;
        },
        kBurstTimeout_s, std::chrono::milliseconds(1));
    killed.store(true);
    serve.process().sendSignal(SIGKILL);
    for (std::thread& client : clients) client.join();
    ASSERT_TRUE(serve.process().waitForExit(10.0));
    EXPECT_TRUE(serve.process().killedBy(SIGKILL)) << serve.process().describeExit();
    ASSERT_TRUE(enough) << "only " << acknowledged.size() << " acknowledged before the burst timed out";
    ASSERT_EQ(unexpected_answers.load(), 0) << serve.failure();
  }
  ::testing::Test::RecordProperty("acknowledged", static_cast<int>(acknowledged.size()));
  // Every client was still submitting when the process died.
  EXPECT_EQ(failed_after_kill.load(), kClients);

  ServeProcess serve(journal, {"--rtf", "0", "--quiet"});
  ASSERT_TRUE(serve.ready()) << serve.failure();
  const json list = serve.getJson("/v1/missions");
  ASSERT_TRUE(list.is_object() && list["missions"].is_array()) << list.dump();
  std::set<std::string> stored;
  for (const json& mission : list["missions"]) stored.insert(mission.value("id", ""));
  std::vector<std::string> lost;
  for (const std::string& id : acknowledged) {
    if (!stored.contains(id)) lost.push_back(id);
  }
  EXPECT_TRUE(lost.empty()) << lost.size() << " of " << acknowledged.size() << " acknowledged missions are gone, e.g. "
                            << lost.front();
  EXPECT_GE(stored.size(), acknowledged.size());
  // Nothing was made up either: what is stored was submitted (at most the
  // ones in flight at the kill besides the acknowledged).
  EXPECT_LE(stored.size(), acknowledged.size() + kClients);
}

}  // namespace
}  // namespace bondline::testing
