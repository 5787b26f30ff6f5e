// `bondline serve`'s session with the embedded world, in this process: the real
// world, agents, DDS on a private loopback domain, orchestrator, journal and
// mission service, stepped as fast as possible. A mission runs to the end and
// gets the measured result of `bondline run`; a restart on the same journal
// interrupts the started mission, queues the waiting one again and continues
// mission time, so that event times never go back.
#include "bondline/service/serve.hpp"

#include <gmock/gmock.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include "bondline/core/clock.hpp"
#include "service_test_support.hpp"

namespace bondline::testing {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using nlohmann::json;
namespace fs = std::filesystem;

constexpr double kWallTimeout = 240.0;  // s: generous for a loaded 2-core machine

ScenarioParameters shortCureScenario() {
  ScenarioParameters scenario = loadScenarioFile(BONDLINE_SOURCE_DIR "/configs/scenarios/bridge_mission.yaml");
  scenario.world.bond.cure_s = 5.0;  // the resin's cure, so that a 5 s mission cure bonds
  return scenario;
}

// Started and past the preflight, i.e. flying its goals.
bool flying(const json& view) {
  const std::string state = view.value("state", "");
  return state != "queued" && state != "preflight" && view.value("outcome", "") == "in_progress";
}

class ServeSessionTest : public ::testing::Test {
 protected:

  service::ServeOptions options() const {
    service::ServeOptions options;
    options.scenario = shortCureScenario();
    options.real_time_factor = 0.0;
    options.journal_path = scratch_.path("journal.sqlite");
    return options;
  }
  static std::unique_ptr<service::ServeSession> start(const service::ServeOptions& options) {
    service::ServeSession::Start started = service::ServeSession::start(options);
    if (!started.session) ADD_FAILURE() << started.error;
    return std::move(started.session);
  }
  static bool waitFor(const std::function<bool()>& done, double timeout_s = kWallTimeout) {
    return pollFor(done, timeout_s);
  }
  static json view(service::ServeSession& session, const std::string& id) {
    return session.service().get(id).bodyJson();
  }
  static std::vector<api::MissionEvent> events(service::ServeSession& session) {
    return session.service().events("", 0, SIZE_MAX).events;
  }

  ScratchDirectory scratch_{"serve"};
};

TEST_F(ServeSessionTest, GivenTheEmbeddedWorldThenAMissionRunsToTheEndWithTheMeasuredResult) {
  auto session = start(options());
  ASSERT_TRUE(session);
  // The scene is there from the start, while the fleet is still connecting.
  const api::ServiceReply world = session->service().world();
  ASSERT_EQ(world.status, api::ServiceStatus::ok) << world.message;
  EXPECT_EQ(world.bodyJson()["bond"]["cure_s"], 5.0) << "the scenario's resin";
  // The fleet may report before the first look; whenever health says ok the
  // fleet must already be connected, and before that it is unavailable.
  const api::ServiceStatus first_health = session->service().health().status;
  if (first_health == api::ServiceStatus::ok) {
    EXPECT_TRUE(session->fleetConnected());
  } else {
    EXPECT_EQ(first_health, api::ServiceStatus::unavailable) << "not before the fleet reports";
  }
  ASSERT_TRUE(waitFor([&] { return session->fleetConnected(); }));
  EXPECT_EQ(session->service().health().status, api::ServiceStatus::ok);

  const api::ServiceReply created = session->service().submit(missionRequest("pier-1", 5.0));
  ASSERT_EQ(created.status, api::ServiceStatus::created) << created.message << joinFieldIssues(created.errors);
  EXPECT_EQ(created.body["request"]["site"]["name"], "pier-wall");
  ASSERT_TRUE(waitFor([&] { return !view(*session, "pier-1")["result"].is_null(); })) << view(*session, "pier-1").dump();
  ASSERT_TRUE(session->running()) << session->failure();

  const json mission = view(*session, "pier-1");
  EXPECT_EQ(mission["outcome"], "completed") << mission["reason"];
  const json& result = mission["result"];
  EXPECT_EQ(result["bond"], "formed") << result.dump();
  // The embedded world's mission (5 s cure) is not deterministic: it starts
  // at whatever mission time the submission lands. Over eight such missions
  // (this test and the next, four runs, issue 18): placement 1.5-4.0 mm,
  // orientation >= 0.99996, cure force 5.07-5.13 N. Limits: the 1 cm
  // placement goal (2.5x the worst), 0.9998 (goal 0.9995; 5x the worst
  // deficit), 5 +- 0.3 N (2.3x the worst; a 5 s cure still holds the touch's
  // transient, so the 2 % goal of a full cure is not claimed here).
  EXPECT_LT(result["placement_error_m"].get<double>(), 0.01) << result.dump();
  EXPECT_GE(result["orientation_dot"].get<double>(), 0.9998) << result.dump();
  EXPECT_NEAR(result["cure"]["force_mean_n"].get<double>(), 5.0, 0.3) << result.dump();
  EXPECT_NEAR(result["cure"]["cure_s"].get<double>(), 5.0, 0.5) << result.dump();
  for (const char* key : {"paint_centroid_m", "sensor_position_m", "blob_estimate_m", "blob_normal"}) {
    EXPECT_TRUE(result[key].is_array()) << key << ": " << result.dump();
  }
  const std::vector<api::MissionEvent> all = events(*session);
  ASSERT_FALSE(all.empty());
  EXPECT_EQ(all.back().type, "mission.result");
}

TEST_F(ServeSessionTest, GivenTwoMissionsThenTheSecondQueuesAndIsMeasuredOnItsOwnResinAndSensor) {
  auto session = start(options());
  ASSERT_TRUE(session);
  ASSERT_TRUE(waitFor([&] { return session->fleetConnected(); }));
  ASSERT_EQ(session->service().submit(missionRequest("first", 5.0)).status, api::ServiceStatus::created);
  ASSERT_EQ(session->service().submit(missionRequest("second", 5.0, "pier-wall-north")).status, api::ServiceStatus::created);
  EXPECT_EQ(view(*session, "second")["state"], "queued");
  ASSERT_TRUE(waitFor([&] { return !view(*session, "second")["result"].is_null(); })) << view(*session, "second").dump();

  const json first = view(*session, "first");
  const json second = view(*session, "second");
  EXPECT_EQ(first["outcome"], "completed");
  EXPECT_EQ(first["result"]["bond"], "formed");
  EXPECT_GE(second["phases"][0]["start_s"].get<double>(), first["phases"].back()["start_s"].get<double>())
      << "started after the first let go of the vehicles";
  // The second mission's resin is its own: its centroid is at pier-wall-north (y = 1), not between the two.
  const json& result = second["result"];
  ASSERT_TRUE(result["paint_centroid_m"].is_array()) << result.dump();
  EXPECT_NEAR(result["paint_centroid_m"][1].get<double>(), 1.0, 0.05) << result.dump();
  // The ground crew loaded a new sensor once the manipulator had landed: the
  // second mission mounted its own, on its own blob, apart from the first.
  EXPECT_EQ(result["bond"], "formed") << result.dump();
  ASSERT_TRUE(result["sensor_position_m"].is_array()) << result.dump();
  EXPECT_NEAR(result["sensor_position_m"][1].get<double>(), 1.0, 0.05) << result.dump();
  ASSERT_TRUE(result["placement_error_m"].is_number()) << result.dump();
  EXPECT_LT(result["placement_error_m"].get<double>(), 0.01) << result.dump();  // 3.8-4.0 mm measured
  EXPECT_GE(result["orientation_dot"].get<double>(), 0.9998) << result.dump();
  ASSERT_TRUE(first["result"]["sensor_position_m"].is_array()) << first["result"].dump();
  EXPECT_NEAR(first["result"]["sensor_position_m"][1].get<double>(), 0.0, 0.05) << first["result"].dump();
}

TEST_F(ServeSessionTest, GivenARestartOnTheSameJournalThenTheStartedMissionIsInterruptedAndTimeGoesOn) {
  std::vector<api::MissionEvent> before;
  double entered_phase_s = 0.0;
  {
    auto session = start(options());
    ASSERT_TRUE(session);
    ASSERT_TRUE(waitFor([&] { return session->fleetConnected(); }));
    ASSERT_EQ(session->service().submit(missionRequest("first", 5.0)).status, api::ServiceStatus::created);
    ASSERT_EQ(session->service().submit(missionRequest("second", 5.0, "pier-wall-north")).status, api::ServiceStatus::created);
    ASSERT_TRUE(waitFor([&] { return flying(view(*session, "first")); }))
        << view(*session, "first").dump();
    EXPECT_EQ(view(*session, "second")["state"], "queued");
    const json flying_view = view(*session, "first");
    ASSERT_FALSE(flying_view["phases"].empty()) << flying_view.dump();
    entered_phase_s = flying_view["phases"].back()["start_s"].get<double>();
    session->stop();
    before = events(*session);
    EXPECT_GE(session->missionTime(), before.back().time_s);
  }
  ASSERT_FALSE(before.empty());
  // The log reaches at least the phase the mission was flying in (its start
  // is mission time after the fleet connected and the preflight passed).
  EXPECT_GT(entered_phase_s, 0.0);
  EXPECT_GE(before.back().time_s, entered_phase_s);

  auto session = start(options());
  ASSERT_TRUE(session);
  const service::StartupSummary& startup = session->startup();
  EXPECT_THAT(startup.interrupted, ElementsAre("first"));
  EXPECT_THAT(startup.requeued, ElementsAre("second"));
  EXPECT_GE(startup.mission_time_s, before.back().time_s) << "mission time continues from the journal";
  const json first = view(*session, "first");
  EXPECT_EQ(first["state"], "interrupted");
  EXPECT_EQ(first["outcome"], "interrupted");
  EXPECT_THAT(first["reason"].get<std::string>(), HasSubstr("new simulated world"));

  ASSERT_TRUE(waitFor([&] { return session->fleetConnected(); }));
  ASSERT_TRUE(waitFor([&] { return flying(view(*session, "second")); }))
      << view(*session, "second").dump();
  ASSERT_TRUE(session->running()) << session->failure();

  // One stream across both runs: ids strictly increasing, times never going back.
  const std::vector<api::MissionEvent> after = events(*session);
  ASSERT_GT(after.size(), before.size());
  for (std::size_t i = 0; i < before.size(); ++i) EXPECT_EQ(after[i].id, before[i].id) << "kept across the restart";
  for (std::size_t i = 1; i < after.size(); ++i) {
    EXPECT_GT(after[i].id, after[i - 1].id);
    EXPECT_GE(after[i].time_s, after[i - 1].time_s) << after[i].type << " of " << after[i].mission_id;
  }
  // The requeued mission's timeline lies after the first run's.
  const json second = view(*session, "second");
  ASSERT_FALSE(second["phases"].empty()) << second.dump();
  EXPECT_GE(second["phases"][0]["start_s"].get<double>(), before.back().time_s) << second["phases"].dump();
  EXPECT_GT(second["now_s"].get<double>(), before.back().time_s);
}

TEST_F(ServeSessionTest, GivenAForeignJournalFileThenNothingStartsAndTheFlagIsNamed) {
  service::ServeOptions given = options();
  {
    std::ofstream(given.journal_path) << "not a journal";
  }
  const service::ServeSession::Start started = service::ServeSession::start(given);
  EXPECT_FALSE(started.session);
  EXPECT_EQ(started.exit_code, 2);
  EXPECT_THAT(started.error, HasSubstr("--journal " + given.journal_path));
}

TEST_F(ServeSessionTest, GivenExternalAgentsWithoutADomainThenNothingStarts) {
  service::ServeOptions given = options();
  given.external_agents = true;
  const service::ServeSession::Start started = service::ServeSession::start(given);
  EXPECT_FALSE(started.session);
  EXPECT_EQ(started.exit_code, 2);
  EXPECT_THAT(started.error, HasSubstr("--domain: required with --external-agents"));
  EXPECT_FALSE(fs::exists(given.journal_path)) << "nothing was created";
}

TEST(ServeSiteCatalogTest, GivenTheScenarioSitesThenTheCatalogResolvesThem) {
  const SiteCatalog catalog = service::siteCatalog(shortCureScenario());
  ASSERT_NE(catalog.find("pier-wall"), nullptr);
  EXPECT_TRUE(catalog.find("pier-wall")->point.isApprox(Vector3(6.0, 0.0, 3.0)));
  EXPECT_TRUE(catalog.validate().empty());
  EXPECT_EQ(catalog.find("nowhere"), nullptr);
}

TEST(ServeWorldTest, GivenTheBridgeScenarioThenTheWorldHasItsBridgeSitesResinAndVehicles) {
  const ScenarioParameters scenario = shortCureScenario();
  const json world = api::worldView(service::worldDescription(scenario));
  std::vector<std::string> elements;
  for (const json& element : world["bridge"]) elements.push_back(element["name"]);
  EXPECT_THAT(elements, ElementsAre("pier_wall", "deck", "girder"));
  EXPECT_EQ(world["bridge"][0]["center"], json::array({7.0, 0.0, 4.0}));
  EXPECT_EQ(world["bridge"][0]["size"], json::array({2.0, 4.0, 8.0}));
  ASSERT_EQ(world["sites"].size(), 2u);
  EXPECT_EQ(world["sites"][0]["name"], "pier-wall");
  EXPECT_EQ(world["sites"][0]["point"], json::array({6.0, 0.0, 3.0}));
  EXPECT_EQ(world["bond"]["force_min_n"], 1.0);
  EXPECT_EQ(world["bond"]["force_max_n"], 25.0);
  EXPECT_EQ(world["bond"]["cure_s"], 5.0);
  ASSERT_EQ(world["vehicles"].size(), 2u);
  EXPECT_EQ(world["vehicles"][0],
            json({{"vehicle_id", "manipulator"}, {"type", "manipulator"}, {"start_position", {0.0, -2.0, 0.0}}}));
  EXPECT_EQ(world["vehicles"][1]["type"], "sprayer");
}

}  // namespace
}  // namespace bondline::testing
