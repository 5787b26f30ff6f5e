// `bondline serve --external-agents` in this process over a fleet in another
// (tests/apps/service/fleet_peer.cpp, the world and agents as `bondline sim` runs
// them) on a claimed DDS domain: missions run on the peer's clock; a killed
// peer's vehicles are lost and the mission fails with that reason within 3 s;
// a service restarted while the peer runs re-attaches the mission.
#include <gmock/gmock.h>

#include <chrono>
#include <functional>
#include <thread>

#include "bondline/bus/domain_claim.hpp"
#include "bondline/core/clock.hpp"
#include "service_test_support.hpp"
#include "bondline/service/serve.hpp"
#include "support/child_process.hpp"

namespace bondline::testing {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using nlohmann::json;

constexpr double kWallTimeout = 240.0;

// tests/apps/service/fleet_peer.cpp as a child process, its output in the
// test's; killed and reaped on destruction.
class FleetPeer : public ChildProcess {
 public:
  FleetPeer(std::uint32_t domain_id, double rtf)
      : ChildProcess(BONDLINE_FLEET_PEER, {std::to_string(domain_id), std::to_string(rtf), "600"}, inheritedOutput()) {}
  bool started() const { return pid() > 0; }
  void killHard() { killAndReap(); }

 private:
  static ChildOptions inheritedOutput() {
    ChildOptions options;
    options.name = "fleet-peer";
    options.stdout_to = ChildOptions::Stdout::inherit;
    options.stderr_to = ChildOptions::Stderr::inherit;
    return options;
  }
};

bool waitFor(const std::function<bool()>& done, double timeout_s = kWallTimeout) {
  return pollFor(done, timeout_s, std::chrono::milliseconds(10));
}

class ExternalAgentsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    claim_ = bus::DomainClaim::claim(bus::kPrivateDomainFirst, bus::kPrivateDomainCount);
    ASSERT_TRUE(claim_.has_value());
  }

  service::ServeOptions options() const {
    service::ServeOptions options;
    options.scenario = loadScenarioFile(BONDLINE_SOURCE_DIR "/configs/scenarios/bridge_mission.yaml");
    options.scenario.world.bond.cure_s = 5.0;  // the peer's resin: requests are checked against it
    options.external_agents = true;
    options.domain_id = claim_->id();
    options.journal_path = scratch_.path("journal.sqlite");
    return options;
  }
  static std::unique_ptr<service::ServeSession> start(const service::ServeOptions& options) {
    service::ServeSession::Start started = service::ServeSession::start(options);
    if (!started.session) ADD_FAILURE() << started.error;
    return std::move(started.session);
  }
  static json view(service::ServeSession& session, const std::string& id) {
    return session.service().get(id).bodyJson();
  }

  std::optional<bus::DomainClaim> claim_;
  ScratchDirectory scratch_{"external"};
};

TEST_F(ExternalAgentsTest, GivenThePeerIsKilledMidMissionThenItsVehiclesAreLostAndTheMissionFailsWithin3Seconds) {
  FleetPeer peer(claim_->id(), 4.0);
  ASSERT_TRUE(peer.started());
  auto session = start(options());
  ASSERT_TRUE(session);
  ASSERT_TRUE(waitFor([&] { return session->fleetConnected(); }, 30.0)) << "the peer's fleet never reported";
  ASSERT_EQ(session->service().submit(missionRequest("pier-1", 5.0)).status, api::ServiceStatus::created);
  // Some seconds into the flight (a mission can reach spray/transit at once, at the peer's first state).
  ASSERT_TRUE(waitFor([&] {
    const json mission = view(*session, "pier-1");
    return mission["state"] != "preflight" && mission["phases"].size() >= 2 &&
           session->missionTime() > mission["phases"][1]["start_s"].get<double>() + 1.0;
  })) << view(*session, "pier-1").dump();
  const double time_at_kill = session->missionTime();
  EXPECT_GT(time_at_kill, 0.0) << "mission time is the peer's clock";

  peer.killHard();
  const SteadyClock wall;
  ASSERT_TRUE(waitFor([&] { return view(*session, "pier-1")["outcome"] == "failed"; }, 10.0))
      << view(*session, "pier-1").dump();
  const double detected_s = wall.nowSeconds();
  RecordProperty("kill_to_failed_ms", static_cast<int>(detected_s * 1000.0));
  EXPECT_LT(detected_s, 3.0) << "the loss is noticed within 3 s";
  EXPECT_THAT(view(*session, "pier-1")["reason"].get<std::string>(), HasSubstr("lost"));
  // Each vehicle's participant has its own lease: the mission fails at the
  // first loss, the other vehicle's may be reported a moment later, but all
  // within 3 s of the kill.
  const auto all_lost = [&] {
    const json fleet = session->service().fleet().bodyJson();
    for (const json& vehicle : fleet["vehicles"]) {
      if (vehicle["health"] != "lost") return false;
    }
    return !fleet["vehicles"].empty();
  };
  EXPECT_TRUE(waitFor(all_lost, std::max(0.0, 3.0 - wall.nowSeconds()) + 0.05))
      << session->service().fleet().bodyJson().dump();
  EXPECT_LT(wall.nowSeconds(), 3.1) << "every vehicle is lost within 3 s of the kill";
  EXPECT_LT(session->missionTime() - time_at_kill, 0.5) << "no agent clock, no mission time passing";
  EXPECT_TRUE(session->running()) << session->failure();
}

TEST_F(ExternalAgentsTest, GivenTheServiceRestartsWhileThePeerRunsThenTheMissionIsReattachedAndCompletes) {
  FleetPeer peer(claim_->id(), 8.0);
  ASSERT_TRUE(peer.started());
  double stopped_at = 0.0;
  {
    auto session = start(options());
    ASSERT_TRUE(session);
    ASSERT_TRUE(waitFor([&] { return session->fleetConnected(); }, 30.0));
    ASSERT_EQ(session->service().submit(missionRequest("pier-1", 5.0)).status, api::ServiceStatus::created);
    ASSERT_TRUE(waitFor([&] { return view(*session, "pier-1")["state"] == "cure/hold"; }))
        << view(*session, "pier-1").dump();
    stopped_at = session->missionTime();
  }
  auto session = start(options());
  ASSERT_TRUE(session);
  EXPECT_THAT(session->startup().reattached, ElementsAre("pier-1")) << session->startup().warnings.size();
  EXPECT_GE(session->startup().mission_time_s, stopped_at);
  ASSERT_TRUE(waitFor([&] { return view(*session, "pier-1")["outcome"] != "in_progress"; }))
      << view(*session, "pier-1").dump();
  EXPECT_EQ(view(*session, "pier-1")["outcome"], "completed") << view(*session, "pier-1").dump();
  const std::vector<api::MissionEvent> events = session->service().events("pier-1", 0, SIZE_MAX).events;
  for (std::size_t i = 1; i < events.size(); ++i) EXPECT_GE(events[i].time_s, events[i - 1].time_s);
}

}  // namespace
}  // namespace bondline::testing
