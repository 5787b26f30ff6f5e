// OrchestratorMissionService (the HTTP side) over the mission desk, a real
// Orchestrator, a real journal and two scripted agents behind the VehicleLink:
// missions run, pause, resume, abort and queue; everything is journaled and
// comes back after a restart, in the views clients see.
#include <gmock/gmock.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <thread>

#include "support/api_test_support.hpp"
#include "bondline/api/mission_view.hpp"
#include "bondline/api/orchestrator_mission_service.hpp"
#include "bondline/api/world_view.hpp"
#include "bondline/scenario/scenario_parameters.hpp"
#include "support/desk_rig.hpp"
#include "support/scratch_directory.hpp"
#include "support/scripted_vehicle_link.hpp"

namespace bondline::testing {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;
using api::ServiceStatus;
using nlohmann::json;
namespace fs = std::filesystem;

const Vector3 kTarget = kDeskRigTarget;

json request(double cure_s = 20.0) {
  return {{"site", "pier-wall"}, {"force_n", 5.0}, {"cure_s", cure_s}, {"worklife_s", 300.0}, {"sensor", "strain"}};
}

// The reference world's checks of a mission (the scenario's, as `bondline
// serve` wires them), with a resin that cures within the short test cures.
std::function<std::vector<FieldIssue>(const MissionSpec&)> worldChecks() {
  WorldParameters world;
  world.bridge = defaultBridge();
  world.bond.cure_s = 10.0;
  return [world](const MissionSpec& spec) { return missionWorldIssues(spec, world); };
}

// The desk rig with the HTTP side's service on top, read through its views.
struct Harness : DeskRig {
  explicit Harness(const std::string& journal_path, bool reconcile = false, ScriptedVehicleLink* running_agents = nullptr,
                   double start_s = 0.0)
      : DeskRig(journal_path, reconcile, running_agents, start_s, presenting()) {
    api::OrchestratorServiceOptions options;
    options.requests = {SiteCatalog({{"pier-wall", kTarget, -Vector3::UnitX(), "pier wall"}}), "sprayer", "manipulator",
                        {},
                        {{"sprayer", VehicleType::sprayer}, {"manipulator", VehicleType::manipulator}},
                        std::nullopt};
    auto created = api::OrchestratorMissionService::create(*desk, options);
    if (!created) throw std::runtime_error(created.message());
    service = std::move(created.value());
  }
  static orchestrator::MissionDeskOptions presenting() {
    orchestrator::MissionDeskOptions desk_options;
    desk_options.presenter = &api::missionPresenter();
    return desk_options;
  }

  json view(const std::string& id) { return service->get(id).bodyJson(); }
  std::string state(const std::string& id) { return view(id).value("state", ""); }
  bool reaches(const std::string& id, const std::string& path, double max_s = 600.0) {
    return runUntil([&] { return state(id) == path; }, max_s);
  }
  std::vector<api::MissionEvent> events(const std::string& mission_id = {}) {
    return service->events(mission_id, 0, SIZE_MAX).events;
  }

  std::unique_ptr<api::OrchestratorMissionService> service;
};

class OrchestratorServiceTest : public ::testing::Test {
 protected:
  std::string journalPath() const { return (directory_ / "journal.db").string(); }
  const ScratchDirectory directory_;
};

std::vector<std::string> statesEntered(const std::vector<api::MissionEvent>& events) {
  std::vector<std::string> states;
  for (const auto& event : events) {
    if (event.type == "mission.state") states.push_back(event.data["to"]);
  }
  return states;
}

TEST_F(OrchestratorServiceTest, TheWorldItIsGivenIsServedAsIsAndNoneIs404) {
  Harness harness(journalPath());
  EXPECT_EQ(harness.service->world().status, ServiceStatus::not_found);
  api::WorldDescription world;
  world.sites.push_back({"pier-wall", kTarget, -Vector3::UnitX(), "pier wall"});
  world.bond.force_max_n = 12.0;
  const json shown = api::worldView(world);
  api::OrchestratorServiceOptions options;
  options.world = shown;
  auto created = api::OrchestratorMissionService::create(*harness.desk, options);
  ASSERT_TRUE(created) << created.message();
  const api::ServiceReply reply = created.value()->world();
  ASSERT_EQ(reply.status, ServiceStatus::ok);
  EXPECT_EQ(reply.bodyJson(), shown);
  EXPECT_EQ(reply.bodyJson()["bond"]["force_max_n"], 12.0);
}

TEST_F(OrchestratorServiceTest, SubmittedMissionRunsToTheEndWithEveryEventJournaled) {
  Harness harness(journalPath());
  harness.step();  // the fleet reports in
  const api::ServiceReply created = harness.service->submit(request());
  ASSERT_EQ(created.status, ServiceStatus::created) << created.message << joinFieldIssues(created.errors);
  EXPECT_EQ(created.body["id"], "m-1");
  EXPECT_EQ(created.body["state"], "preflight");
  ASSERT_TRUE(harness.reaches("m-1", "cure/hold"));
  EXPECT_LE(harness.view("m-1")["progress"]["cure_remaining_s"].get<double>(), 20.0);
  ASSERT_TRUE(harness.runUntil([&] { return harness.view("m-1")["outcome"] == "completed"; }));

  const std::vector<api::MissionEvent> events = harness.events("m-1");
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.front().type, "mission.submitted");
  const std::vector<std::string> states = statesEntered(events);
  for (const char* path : {"preflight", "spray/transit", "spray/spraying", "detect/search", "approach", "contact",
                           "cure/hold", "detach", "completed"}) {
    EXPECT_THAT(states, Contains(path));
  }
  std::vector<std::string> types;
  for (const auto& event : events) types.push_back(event.type);
  EXPECT_THAT(types, Contains("mission.progress"));
  EXPECT_EQ(types.back(), "mission.finished");
  for (std::size_t i = 1; i < events.size(); ++i) EXPECT_GT(events[i].id, events[i - 1].id);
  // The journal holds the same events under the same ids, and the final state with a snapshot.
  const std::vector<orchestrator::JournalEvent> stored = harness.journal->events(0, SIZE_MAX);
  const std::vector<api::MissionEvent> all = harness.events();
  ASSERT_EQ(stored.size(), all.size());
  for (std::size_t i = 0; i < stored.size(); ++i) {
    EXPECT_EQ(stored[i].id, all[i].id);
    EXPECT_EQ(stored[i].type, all[i].type);
  }
  const auto mission = harness.journal->mission("m-1");
  ASSERT_TRUE(mission);
  EXPECT_EQ(mission->outcome, "completed");
  EXPECT_EQ(mission->snapshot["format"], "bondline.sensor_mount_mission/1");
  EXPECT_EQ(mission->request["site"]["name"], "pier-wall");
  EXPECT_TRUE(harness.service->events("m-1", events.back().id, 10).complete);
  EXPECT_EQ(harness.journal->lastGoalId(), harness.agents.received.back().goal_id);
}

TEST_F(OrchestratorServiceTest, PauseInTheCureHoldsAndResumeReturnsToTheExactStep) {
  Harness harness(journalPath());
  harness.step();
  ASSERT_EQ(harness.service->submit(request(30.0)).status, ServiceStatus::created);
  ASSERT_TRUE(harness.reaches("m-1", "cure/hold"));
  EXPECT_EQ(harness.service->command("m-1", behaviors::MissionCommand::resume()).status, ServiceStatus::conflict);  // running, not paused
  const api::ServiceReply paused = harness.service->command("m-1", behaviors::MissionCommand::pause());
  ASSERT_EQ(paused.status, ServiceStatus::ok) << paused.message;
  EXPECT_EQ(paused.body["state"], "paused");
  EXPECT_EQ(paused.body["paused_in"], "cure/hold");
  EXPECT_EQ(harness.service->command("m-1", behaviors::MissionCommand::pause()).status, ServiceStatus::conflict);
  for (int i = 0; i < 20; ++i) harness.step();
  EXPECT_EQ(harness.state("m-1"), "paused");
  const api::ServiceReply resumed = harness.service->command("m-1", behaviors::MissionCommand::resume());
  ASSERT_EQ(resumed.status, ServiceStatus::ok) << resumed.message;
  EXPECT_EQ(resumed.body["state"], "cure/hold");
  ASSERT_TRUE(harness.runUntil([&] { return harness.view("m-1")["outcome"] == "completed"; }));
  std::vector<std::string> commands;
  for (const auto& event : harness.events("m-1")) {
    if (event.type == "mission.command") commands.push_back(event.data["command"]);
  }
  EXPECT_EQ(commands, (std::vector<std::string>{"pause", "resume"}));
  EXPECT_EQ(harness.view("m-1")["pauses"].size(), 1u);
}

TEST_F(OrchestratorServiceTest, AbortDuringTheApproachEndsTheMissionAndBringsTheVehiclesDown) {
  Harness harness(journalPath());
  harness.step();
  ASSERT_EQ(harness.service->submit(request()).status, ServiceStatus::created);
  ASSERT_TRUE(harness.reaches("m-1", "approach"));
  const api::ServiceReply aborted = harness.service->command("m-1", behaviors::MissionCommand::abort("gusts over 8 m/s"));
  ASSERT_EQ(aborted.status, ServiceStatus::ok) << aborted.message;
  EXPECT_EQ(aborted.body["outcome"], "aborted");
  EXPECT_EQ(aborted.body["reason"], "gusts over 8 m/s");
  const api::ServiceReply again = harness.service->command("m-1", behaviors::MissionCommand::abort("twice"));
  EXPECT_EQ(again.status, ServiceStatus::conflict);
  ASSERT_TRUE(harness.runUntil([&] {
    const json vehicles = harness.view("m-1")["vehicles"];
    return std::all_of(vehicles.begin(), vehicles.end(), [](const json& v) { return v["stage"] == "landed"; });
  }));
  EXPECT_EQ(harness.journal->mission("m-1")->outcome, "aborted");
  EXPECT_EQ(harness.events("m-1").back().type, "mission.finished");
}

TEST_F(OrchestratorServiceTest, SecondMissionQueuesAndStartsWhenTheTeamIsFree) {
  Harness harness(journalPath());
  harness.step();
  ASSERT_EQ(harness.service->submit(request()).status, ServiceStatus::created);
  const api::ServiceReply second = harness.service->submit(request());
  ASSERT_EQ(second.status, ServiceStatus::created);
  EXPECT_EQ(second.body["state"], "queued");
  EXPECT_EQ(harness.service->command("m-2", behaviors::MissionCommand::pause()).status, ServiceStatus::conflict);
  ASSERT_TRUE(harness.reaches("m-1", "cure/hold"));
  EXPECT_EQ(harness.state("m-2"), "queued");
  EXPECT_EQ(harness.service->list("queued").body["missions"].size(), 1u);
  ASSERT_TRUE(harness.runUntil([&] { return harness.view("m-2")["outcome"] == "completed"; }, 1200.0));
  EXPECT_EQ(harness.view("m-1")["outcome"], "completed");
  const double first_ended = harness.view("m-1")["phases"].back()["end_s"];
  const double second_began = harness.view("m-2")["phases"].front()["start_s"];
  EXPECT_GT(second_began, harness.view("m-1")["phases"].front()["start_s"].get<double>());
  EXPECT_LT(second_began, first_ended + 60.0);
  EXPECT_EQ(harness.service->list("completed").body["missions"].size(), 2u);
}

TEST_F(OrchestratorServiceTest, RefusedRequestsLeaveTheJournalUntouched) {
  Harness harness(journalPath());
  harness.step();
  json unknown_vehicle = request();
  unknown_vehicle["sprayer"] = "sprayer-9";
  for (const json& body : {json{{"site", "pier-wall"}}, request(1500.0), unknown_vehicle,
                           json{{"site", "nowhere"}, {"force_n", 90}, {"cure_s", 20}, {"worklife_s", 300}, {"sensor", "x"}}}) {
    const api::ServiceReply refused = harness.service->submit(body);
    EXPECT_EQ(refused.status, ServiceStatus::invalid) << body.dump();
    EXPECT_FALSE(refused.errors.empty());
  }
  EXPECT_THAT(joinFieldIssues(harness.service->submit(request(1500.0)).errors), HasSubstr("cure_s"));
  EXPECT_THAT(joinFieldIssues(harness.service->submit(unknown_vehicle).errors),
              HasSubstr("no vehicle 'sprayer-9'"));
  EXPECT_TRUE(harness.journal->missions().empty());
  EXPECT_EQ(harness.journal->lastEventId(), 0u);
  EXPECT_EQ(harness.service->list("").body["missions"].size(), 0u);
}

TEST_F(OrchestratorServiceTest, RestartShowsEverythingAgainAndMarksTheMissionInFlightInterrupted) {
  std::uint64_t last_event = 0;
  std::uint64_t last_goal = 0;
  {
    Harness harness(journalPath());
    harness.step();
    ASSERT_EQ(harness.service->submit(request()).status, ServiceStatus::created);
    ASSERT_TRUE(harness.runUntil([&] { return harness.view("m-1")["outcome"] == "completed"; }));
    ASSERT_EQ(harness.service->submit(request()).status, ServiceStatus::created);
    ASSERT_TRUE(harness.reaches("m-2", "cure/hold"));
    last_event = harness.events().back().id;
    last_goal = harness.journal->lastGoalId();
  }  // gone without a word, as after SIGKILL: nothing is flushed on the way out
  Harness restarted(journalPath(), true);
  EXPECT_EQ(restarted.interrupted, std::vector<std::string>{"m-2"});
  EXPECT_EQ(restarted.view("m-1")["outcome"], "completed");
  EXPECT_EQ(restarted.view("m-1")["request"]["site"]["name"], "pier-wall");
  const json interrupted = restarted.view("m-2");
  EXPECT_EQ(interrupted["state"], "interrupted");
  EXPECT_THAT(interrupted["reason"].get<std::string>(), HasSubstr("restarted"));
  EXPECT_EQ(restarted.service->command("m-2", behaviors::MissionCommand::pause()).status, ServiceStatus::conflict);
  const std::vector<api::MissionEvent> events = restarted.events();
  ASSERT_EQ(events.size(), last_event + 1);  // every event, then the interruption
  EXPECT_EQ(events.back().type, "mission.interrupted");
  EXPECT_TRUE(restarted.service->events("m-2", 0, SIZE_MAX).complete);
  // New work continues the ids and the mission names.
  restarted.step();
  const api::ServiceReply third = restarted.service->submit(request());
  ASSERT_EQ(third.status, ServiceStatus::created);
  EXPECT_EQ(third.body["id"], "m-3");
  EXPECT_GT(restarted.events().back().id, last_event + 1);
  ASSERT_TRUE(restarted.runUntil([&] { return !restarted.agents.received.empty(); }, 30.0));
  EXPECT_GT(restarted.agents.received.front().goal_id, last_goal);
}

TEST_F(OrchestratorServiceTest, OverHttpAnInterruptedMissionIsRequeuedByOneCommandAndNothingElseIs) {
  {
    Harness harness(journalPath());
    harness.step();
    ASSERT_EQ(harness.service->submit(request()).status, ServiceStatus::created);
    ASSERT_TRUE(harness.runUntil([&] { return harness.view("m-1")["outcome"] == "completed"; }));
    json second = request(30.0);
    second["force_n"] = 6.0;
    ASSERT_EQ(harness.service->submit(second).status, ServiceStatus::created);
    ASSERT_TRUE(harness.reaches("m-2", "cure/hold"));
  }  // gone without a word, as after SIGKILL
  {
    Harness restarted(journalPath(), true);
    restarted.step();
    ASSERT_EQ(restarted.view("m-2")["outcome"], "interrupted");
    auto started = api::HttpServer::start(*restarted.service, testServerOptions());
    ASSERT_TRUE(started) << started.message();
    api::ClientOptions options;
    options.port = started.value()->port();
    const api::HttpClient client(options);
    const std::size_t events_before = restarted.events().size();
    // Refused, each for its reason, and nothing is journaled for them.
    const api::ClientResponse completed = client.request("POST", "/v1/missions/m-1/requeue");
    EXPECT_EQ(completed.status, 409) << completed.body;
    EXPECT_THAT(completed.body, HasSubstr("only an interrupted mission can be re-queued; 'm-1' is completed"));
    EXPECT_EQ(client.request("POST", "/v1/missions/nope/requeue").status, 404);
    const api::ClientResponse unknown_field = client.request("POST", "/v1/missions/m-2/requeue", R"({"force_n": 9})");
    EXPECT_EQ(unknown_field.status, 400) << unknown_field.body;
    EXPECT_THAT(unknown_field.body, HasSubstr("force_n"));
    const api::ClientResponse bad_id = client.request("POST", "/v1/missions/m-2/requeue", R"({"id": "pier 1/.."})");
    EXPECT_EQ(bad_id.status, 400) << bad_id.body;
    EXPECT_EQ(json::parse(bad_id.body)["fields"][0]["field"], "id") << bad_id.body;
    EXPECT_EQ(restarted.events().size(), events_before);

    const api::ClientResponse requeued = client.request("POST", "/v1/missions/m-2/requeue");
    ASSERT_EQ(requeued.status, 201) << requeued.body;
    EXPECT_EQ(requeued.header("Location"), "/v1/missions/m-2-r1");
    const json view = json::parse(requeued.body);
    EXPECT_EQ(view["id"], "m-2-r1");
    EXPECT_EQ(view["request"]["requeued_from"], "m-2");
    EXPECT_EQ(view["request"]["site"]["name"], "pier-wall");
    EXPECT_EQ(view["request"]["force_n"], 6.0);
    EXPECT_EQ(view["request"]["cure_s"], 30.0);
    EXPECT_EQ(restarted.view("m-2")["outcome"], "interrupted") << "the original stays as it was";
    const api::ClientResponse named = client.request("POST", "/v1/missions/m-2/requeue", R"({"id": "pier-again"})");
    EXPECT_EQ(named.status, 201) << named.body;
    EXPECT_EQ(client.request("POST", "/v1/missions/m-2/requeue", R"({"id": "pier-again"})").status, 409);
    started.value()->stop();
    ASSERT_TRUE(restarted.runUntil([&] { return restarted.view("m-2-r1")["outcome"] == "completed"; }));
  }
  // Journaled like any submission: a second restart shows it.
  Harness again(journalPath(), true);
  EXPECT_EQ(again.view("m-2-r1")["outcome"], "completed");
  EXPECT_EQ(again.view("m-2-r1")["request"]["requeued_from"], "m-2");
}

TEST_F(OrchestratorServiceTest, RestartReattachesAMissionWhoseAgentsStillRunItsGoals) {
  // GIVEN a service killed mid-cure while its agents keep holding the force
  ScriptedVehicleLink agents(kTarget + Vector3(0.0, 0.02, -0.01), -Vector3::UnitX());
  double killed_at = 0.0;
  std::uint64_t last_event = 0;
  {
    Harness harness(journalPath(), false, &agents);
    harness.step();
    ASSERT_EQ(harness.service->submit(request(30.0)).status, ServiceStatus::created);
    ASSERT_TRUE(harness.reaches("m-1", "cure/hold"));
    for (int i = 0; i < 80; ++i) harness.step();  // 8 s into the cure: a progress snapshot or two later
    killed_at = harness.now;
    last_event = harness.events().back().id;
  }
  // WHEN it restarts on the journal with the same agents and mission time
  Harness restarted(journalPath(), true, &agents, killed_at);
  // THEN the mission is taken over where the snapshot left it and completes
  EXPECT_EQ(restarted.reattached, std::vector<std::string>{"m-1"});
  EXPECT_TRUE(restarted.interrupted.empty());
  EXPECT_EQ(restarted.state("m-1"), "cure/hold");
  ASSERT_TRUE(restarted.runUntil([&] { return restarted.view("m-1")["outcome"] == "completed"; }));
  const std::vector<api::MissionEvent> events = restarted.events("m-1");
  EXPECT_GT(events.back().id, last_event);
  EXPECT_EQ(events.back().type, "mission.finished");
  EXPECT_EQ(restarted.journal->mission("m-1")->outcome, "completed");
}

TEST_F(OrchestratorServiceTest, HttpClientsFollowAMissionWhileTheLoopRunsOnItsOwnThread) {
  Harness harness(journalPath());
  harness.step();
  auto started = api::HttpServer::start(*harness.service, testServerOptions());
  ASSERT_TRUE(started) << started.message();
  std::atomic<bool> running{true};
  std::thread loop([&] {
    while (running) {
      harness.step();
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  });
  api::ClientOptions options;
  options.port = started.value()->port();
  const api::HttpClient client(options);
  const api::ClientResponse created = client.request("POST", "/v1/missions", request().dump());
  ASSERT_EQ(created.status, 201) << created.body;
  std::vector<std::string> states;
  const api::StreamOutcome outcome = client.streamEvents(
      "/v1/missions/m-1/events", std::nullopt,
      [&](const api::ServerSentEvent& event) {
        if (event.type == "mission.state") states.push_back(json::parse(event.data)["data"]["to"]);
        if (event.type == "mission.state" && states.back() == "cure/hold" &&
            std::count(states.begin(), states.end(), "paused") == 0) {
          EXPECT_EQ(client.request("POST", "/v1/missions/m-1/pause").status, 200);
          EXPECT_EQ(client.request("POST", "/v1/missions/m-1/resume").status, 200);
        }
        return true;
      },
      std::chrono::milliseconds(5000));
  running = false;
  loop.join();
  EXPECT_TRUE(outcome.ended_by_server) << outcome.error;
  ASSERT_FALSE(states.empty());
  EXPECT_EQ(states.back(), "completed");
  EXPECT_THAT(states, Contains("paused"));
  EXPECT_EQ(json::parse(client.request("GET", "/v1/missions/m-1").body)["outcome"], "completed");
  started.value()->stop();
}

TEST_F(OrchestratorServiceTest, OverHttpThePointAndRolesAreCheckedAndHealthShowsNoDirectory) {
  Harness harness(journalPath());
  harness.step();
  api::OrchestratorServiceOptions with_world;
  with_world.requests = {SiteCatalog({{"pier-wall", kTarget, -Vector3::UnitX(), "pier wall"}}), "sprayer", "manipulator",
                         worldChecks(), {{"sprayer", VehicleType::sprayer}, {"manipulator", VehicleType::manipulator}},
                         std::nullopt};
  auto service = api::OrchestratorMissionService::create(*harness.desk, with_world);
  ASSERT_TRUE(service) << service.message();
  auto started = api::HttpServer::start(*service.value(), testServerOptions());
  ASSERT_TRUE(started) << started.message();
  api::ClientOptions options;
  options.port = started.value()->port();
  const api::HttpClient client(options);
  struct Off {
    json point;
    json normal;
    std::string field;
    std::string reason;
  };
  for (const Off& given : {Off{{1e308, 0.0, 0.0}, {-1.0, 0.0, 0.0}, "site.point", "1e+308 m from the nearest"},
                           Off{{6.0, 0.0, -500.0}, {-1.0, 0.0, 0.0}, "site.point", "500.000 m from the nearest"},
                           Off{{5.95, 0.0, 3.0}, {-1.0, 0.0, 0.0}, "site.point", "(tolerance 0.02 m)"},
                           Off{{6.0, 0.0, 3.0}, {1.0, 0.0, 0.0}, "site.normal", "points into bridge element"}}) {
    json off = request();
    off["site"] = {{"point", given.point}, {"normal", given.normal}};
    const api::ClientResponse answer = client.request("POST", "/v1/missions", off.dump());
    EXPECT_EQ(answer.status, 400) << answer.body;
    const json fields = json::parse(answer.body, nullptr, false).value("fields", json::array());
    ASSERT_FALSE(fields.empty()) << answer.body;
    EXPECT_EQ(fields[0]["field"], given.field) << answer.body;
    EXPECT_THAT(fields[0]["reason"].get<std::string>(), HasSubstr(given.reason));
  }
  json swapped = request();
  swapped["sprayer"] = "manipulator";
  swapped["manipulator"] = "sprayer";
  const api::ClientResponse roles = client.request("POST", "/v1/missions", swapped.dump());
  EXPECT_EQ(roles.status, 400) << roles.body;
  EXPECT_THAT(roles.body, HasSubstr("is a manipulator, not a sprayer"));
  EXPECT_TRUE(harness.desk->records().empty());
  EXPECT_EQ(client.request("GET", "/v1/health").status, 200) << "still serving";
  json on_the_wall = request();
  on_the_wall["site"] = {{"point", {6.0, 0.5, 3.0}}, {"normal", {-1.0, 0.0, 0.0}}};
  EXPECT_EQ(client.request("POST", "/v1/missions", on_the_wall.dump()).status, 201);
  const json health = json::parse(client.request("GET", "/v1/health").body);
  EXPECT_EQ(health["journal"]["path"], "journal.db");
  EXPECT_EQ(health.dump().find(directory_.string()), std::string::npos) << health.dump();
  started.value()->stop();
}

}  // namespace
}  // namespace bondline::testing
