// Mission time never goes back, across real processes: `bondline serve
// --external-agents` stays up while `bondline sim` is killed with SIGKILL
// mid-mission and started again (a new world, whose clock starts at 0). The
// test polls GET /v1/missions/{id} and GET /v1/health throughout: every
// mission time it is shown is at least the one before.
#include <gtest/gtest.h>

#include <csignal>

#include "apps/service/service_test_support.hpp"

namespace bondline::testing {
namespace {

using nlohmann::json;

constexpr double kResinCure_s = 5.0;
constexpr double kAnnounceTimeout_s = 15.0;
constexpr double kDiscoveryTimeout_s = 15.0;
constexpr double kMissionTimeout_s = 90.0;

// Every mission time a poll returned, in order, and what it came from.
struct TimeSample {
  double time_s = 0.0;
  std::string source;
};

class MissionTimeWatch {
 public:
  explicit MissionTimeWatch(const ServeProcess& serve) : serve_(serve) {}
  void poll(const std::string& mission_id) {
    const json mission = serve_.getJson("/v1/missions/" + mission_id);
    if (mission.is_object() && mission["now_s"].is_number()) samples_.push_back({mission["now_s"], "mission"});
    const json health = serve_.getJson("/v1/health");
    if (health.is_object() && health["time_s"].is_number()) samples_.push_back({health["time_s"], "health"});
  }
  void pollFor(const std::string& mission_id, double seconds) {
    const auto start = std::chrono::steady_clock::now();
    while (secondsSince(start) < seconds) {
      poll(mission_id);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  // The first step back, per source, described; empty when none.
  std::string firstStepBack() const {
    std::map<std::string, double> last;
    for (std::size_t i = 0; i < samples_.size(); ++i) {
      const TimeSample& sample = samples_[i];
      const auto found = last.find(sample.source);
      if (found != last.end() && sample.time_s < found->second) {
        return sample.source + " time went back from " + std::to_string(found->second) + " s to " +
               std::to_string(sample.time_s) + " s at sample " + std::to_string(i);
      }
      last[sample.source] = sample.time_s;
    }
    return {};
  }
  std::size_t count(const std::string& source) const {
    return static_cast<std::size_t>(std::count_if(samples_.begin(), samples_.end(),
                                                  [&](const TimeSample& sample) { return sample.source == source; }));
  }
  double latest(const std::string& source) const {
    for (auto sample = samples_.rbegin(); sample != samples_.rend(); ++sample) {
      if (sample->source == source) return sample->time_s;
    }
    return -1.0;
  }

 private:
  const ServeProcess& serve_;
  std::vector<TimeSample> samples_;
};

TEST(ServeSimRestart, GivenTheSimKilledAndStartedAgainWhileServeLivesThenMissionTimeNeverGoesBack) {
  ScratchDirectory directory("serve-sim-restart");
  const std::string scenario = writeShortCureScenario(directory.path("short_cure.yaml"), kResinCure_s);
  const std::string domain = std::to_string(claimTestDomain());
  const std::vector<std::string> sim_arguments{"sim", scenario, "--domain", domain, "--rtf", "10", "--quiet"};
  auto sim = std::make_unique<BondlineProcess>("sim", sim_arguments);
  ASSERT_TRUE(sim->waitForLine("bondline sim:", kAnnounceTimeout_s)) << sim->stderrText();
  ServeProcess serve(directory.path("journal.sqlite"),
                     {"--scenario", scenario, "--external-agents", "--domain", domain});
  ASSERT_TRUE(serve.ready()) << serve.failure();
  ASSERT_TRUE(pollFor([&] { return bothVehiclesAlive(serve); }, kDiscoveryTimeout_s, std::chrono::milliseconds(50)))
      << serve.failure();
  ASSERT_EQ(serve.post("/v1/missions", missionRequest("restart-1", kResinCure_s)).status, 201);

  MissionTimeWatch watch(serve);
  // Well into the mission: the sim's clock far past the 1 s a restart jumps back by.
  ASSERT_TRUE(pollFor(
      [&] {
        watch.poll("restart-1");
        return watch.latest("mission") > 20.0;
      },
      kMissionTimeout_s))
      << serve.failure();
  const double before_kill_s = watch.latest("mission");

  const auto restart = [&](double dead_s) {
    sim->sendSignal(SIGKILL);
    ASSERT_TRUE(sim->waitForExit(10.0));
    watch.pollFor("restart-1", dead_s);
    sim = std::make_unique<BondlineProcess>("sim", sim_arguments);
    ASSERT_TRUE(sim->waitForLine("bondline sim:", kAnnounceTimeout_s)) << sim->stderrText();
    // The new world's clock starts at 0; serve hears it and goes on.
    ASSERT_TRUE(pollFor(
        [&] {
          watch.poll("restart-1");
          return bothVehiclesAlive(serve);
        },
        kDiscoveryTimeout_s, std::chrono::milliseconds(20)))
        << serve.failure();
    watch.pollFor("restart-1", 3.0);
  };
  // At once (the new world's vehicles may be heard before the old ones count
  // as lost), then after the old ones were lost.
  restart(0.0);
  restart(4.0);

  EXPECT_GT(watch.count("mission"), 50u);
  EXPECT_GT(watch.count("health"), 50u);
  EXPECT_EQ(watch.firstStepBack(), "") << "mission time went back";
  EXPECT_GE(watch.latest("health"), before_kill_s) << "the service's clock runs on from where it was";
  const json view = serve.getJson("/v1/missions/restart-1");
  EXPECT_EQ(view.value("outcome", ""), "failed") << describeMission(view);
  // And a new mission runs on the new world, on times after the old ones.
  ASSERT_EQ(serve.post("/v1/missions", missionRequest("restart-2", kResinCure_s)).status, 201);
  const json second = serve.waitForMission(
      "restart-2", [](const json& mission) { return mission.value("state", "") != "queued" && mission["phases"].size() >= 2; },
      kMissionTimeout_s);
  ASSERT_TRUE(second.is_object() && second["phases"].size() >= 2) << describeMission(second);
  EXPECT_GE(second["phases"][0]["start_s"].get<double>(), before_kill_s);
  watch.pollFor("restart-2", 1.0);
  EXPECT_EQ(watch.firstStepBack(), "") << "mission time went back";
  serve.process().sendSignal(SIGTERM);
  ASSERT_TRUE(serve.process().waitForExit(10.0));
  EXPECT_TRUE(serve.process().exitedWith(0)) << serve.process().describeExit();
}

}  // namespace
}  // namespace bondline::testing
