// `bondline serve` killed with SIGKILL in the middle of a mission and started
// again on the same journal: every mission and every event is there again,
// with the same ids; a stream resumed with Last-Event-ID continues without a
// gap or a duplicate; the in-flight mission is reconciled (the embedded
// simulation starts a fresh world, so nothing can be re-attached: it is
// `interrupted` with a reason); new events and missions continue the ids.
#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <thread>

#include "apps/service/service_test_support.hpp"

namespace bondline::testing {
namespace {

using nlohmann::json;

constexpr double kResinCure_s = 5.0;
constexpr double kCure_s = 60.0;             // the mission is sure to be in its cure when killed
constexpr double kMissionTimeout_s = 120.0;  // wall time to reach the cure at --rtf 0
constexpr double kStreamTimeout_s = 15.0;

bool sameEvent(const StreamedEvent& a, const StreamedEvent& b) {
  return a.id == b.id && a.type == b.type && a.data == b.data;
}

TEST(ServeRestart, GivenServeKilledMidMissionThenTheRestartShowsEverythingAndReconcilesTheMission) {
  ScratchDirectory directory("serve-restart");
  const std::string scenario = writeShortCureScenario(directory.path("short_cure.yaml"), kResinCure_s);
  const std::string journal = directory.path("journal.sqlite");
  const std::vector<std::string> arguments{"--scenario", scenario, "--rtf", "0"};

  std::vector<StreamedEvent> before_kill;
  json view_before_kill;
  double latest_shown_s = 0.0;
  {
    ServeProcess serve(journal, arguments);
    ASSERT_TRUE(serve.ready()) << serve.failure();
    // A mission that ended, and the one in flight when the process dies.
    ASSERT_EQ(serve.post("/v1/missions", missionRequest("done-1", kResinCure_s)).status, 201);
    ASSERT_EQ(serve.post("/v1/missions", missionRequest("flying-2", kCure_s)).status, 201);
    const auto in_cure = [](const StreamedEvent& event) {
      return event.type == "mission.progress" && event.data.value("mission_id", "") == "flying-2";
    };
    before_kill = serve.follow("/v1/events", std::nullopt, in_cure, 2.0 * kMissionTimeout_s);
    ASSERT_TRUE(!before_kill.empty() && in_cure(before_kill.back())) << serve.failure();
    view_before_kill = serve.getJson("/v1/missions/flying-2");
    ASSERT_EQ(view_before_kill.value("outcome", ""), "in_progress");
    // The latest mission time the service showed (it runs on between events).
    for (int i = 0; i < 10; ++i) {
      latest_shown_s = std::max(latest_shown_s, serve.getJson("/v1/missions/flying-2").value("now_s", 0.0));
      latest_shown_s = std::max(latest_shown_s, serve.getJson("/v1/health").value("time_s", 0.0));
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    serve.process().sendSignal(SIGKILL);
    ASSERT_TRUE(serve.process().waitForExit(10.0));
    ASSERT_TRUE(serve.process().killedBy(SIGKILL));
  }
  const std::uint64_t last_seen = before_kill.back().id;

  ServeProcess serve(journal, arguments);
  ASSERT_TRUE(serve.ready()) << serve.failure();

  // Every mission again, in submission order.
  const json list = serve.getJson("/v1/missions");
  ASSERT_TRUE(list.is_object());
  ASSERT_EQ(list["missions"].size(), 2u) << list.dump();
  EXPECT_EQ(list["missions"][0].value("id", ""), "done-1");
  EXPECT_EQ(list["missions"][1].value("id", ""), "flying-2");
  const json done = serve.getJson("/v1/missions/done-1");
  EXPECT_EQ(done.value("outcome", ""), "completed") << describeMission(done);

  // The in-flight mission: interrupted, with the reason.
  bool reconciled = false;
  const json flying = serve.waitForMission(
      "flying-2", [](const json& view) { return isFinished(view); }, 15.0, &reconciled);
  ASSERT_TRUE(reconciled) << describeMission(flying);
  EXPECT_EQ(flying.value("outcome", ""), "interrupted") << describeMission(flying);
  EXPECT_EQ(flying.value("state", ""), "interrupted");
  EXPECT_FALSE(flying.value("reason", "").empty());
  EXPECT_EQ(flying["request"], view_before_kill["request"]);
  // Mission time never goes back: not in the reconciled view, not in the service's clock.
  EXPECT_GE(flying.value("now_s", 0.0), latest_shown_s) << "the interrupted view's time";
  EXPECT_GE(serve.getJson("/v1/health").value("time_s", 0.0), latest_shown_s) << "the restarted clock";
  std::printf("restart: latest mission time shown before SIGKILL %.3f s, the interrupted view's %.3f s\n",
              latest_shown_s, flying.value("now_s", 0.0));
  // Its timeline up to the kill is kept.
  ASSERT_GE(flying["phases"].size(), 6u) << flying["phases"].dump();
  EXPECT_EQ(flying["phases"][5].value("name", ""), "cure");

  // Every event again, from the first: the same ids, types and data, then the reconciliation.
  const auto interrupted = [](const StreamedEvent& event) {
    return event.type == "mission.interrupted" && event.data.value("mission_id", "") == "flying-2";
  };
  const std::vector<StreamedEvent> everything = serve.follow("/v1/events", std::nullopt, interrupted, kStreamTimeout_s);
  ASSERT_TRUE(!everything.empty() && interrupted(everything.back())) << "no mission.interrupted event";
  ASSERT_GT(everything.size(), before_kill.size());
  for (std::size_t i = 0; i < before_kill.size(); ++i) {
    EXPECT_TRUE(sameEvent(everything[i], before_kill[i]))
        << "event " << i << ": " << everything[i].data.dump() << " vs " << before_kill[i].data.dump();
  }
  for (std::size_t i = 1; i < everything.size(); ++i) EXPECT_GT(everything[i].id, everything[i - 1].id);
  EXPECT_GT(everything.back().id, last_seen) << "the ids continue after the restart";
  std::printf("restart: %zu events seen before SIGKILL (last id %llu), %zu after the restart, reconciled as %s: %s\n",
              before_kill.size(), static_cast<unsigned long long>(last_seen), everything.size(),
              flying.value("state", "").c_str(), flying.value("reason", "").c_str());
  EXPECT_FALSE(everything.back().data["data"].value("reason", "").empty());

  // Resume where the killed stream stopped: exactly the rest.
  const std::vector<StreamedEvent> resumed = serve.follow("/v1/events", last_seen, interrupted, kStreamTimeout_s);
  const std::vector<StreamedEvent> rest(everything.begin() + static_cast<std::ptrdiff_t>(before_kill.size()),
                                        everything.end());
  ASSERT_EQ(resumed.size(), rest.size());
  for (std::size_t i = 0; i < rest.size(); ++i) EXPECT_TRUE(sameEvent(resumed[i], rest[i])) << i;
  // And from the middle of what came before: no gap, no duplicate.
  const std::size_t middle = before_kill.size() / 2;
  const std::vector<StreamedEvent> from_middle = serve.follow(
      "/v1/events", before_kill[middle].id, [](const StreamedEvent&) { return true; }, kStreamTimeout_s);
  ASSERT_EQ(from_middle.size(), 1u);
  EXPECT_TRUE(sameEvent(from_middle[0], everything[middle + 1]));
  // One mission's stream after a restart: ends at once, the mission being over.
  api::StreamOutcome closed;
  const std::vector<StreamedEvent> mission_stream = serve.follow(
      "/v1/missions/flying-2/events", std::nullopt, [](const StreamedEvent&) { return false; }, kStreamTimeout_s,
      &closed);
  EXPECT_TRUE(closed.ended_by_server);
  ASSERT_FALSE(mission_stream.empty());
  EXPECT_EQ(mission_stream.back().type, everything.back().type);

  // The next mission gets the next events.
  ASSERT_EQ(serve.post("/v1/missions", missionRequest("after-3", kResinCure_s)).status, 201);
  const std::vector<StreamedEvent> next = serve.follow(
      "/v1/events", everything.back().id, [](const StreamedEvent&) { return true; }, kStreamTimeout_s);
  ASSERT_EQ(next.size(), 1u);
  EXPECT_EQ(next[0].type, "mission.submitted");
  EXPECT_EQ(next[0].data.value("mission_id", ""), "after-3");
  EXPECT_GT(next[0].id, everything.back().id);

  serve.process().sendSignal(SIGTERM);
  ASSERT_TRUE(serve.process().waitForExit(10.0));
  EXPECT_TRUE(serve.process().exitedWith(0)) << serve.process().describeExit();
}

}  // namespace
}  // namespace bondline::testing
