// `bondline serve` with its embedded simulation, as a real process on a real
// loopback socket, driven over HTTP like a user would: a mission followed to
// completion on its event stream, pause and resume during the cure, abort
// during the approach, two missions queued. The resin of the test world cures
// in 5 s (the scenario file the test writes) and the simulation runs at 10x
// or as fast as it can, so each test takes seconds of wall time.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <map>
#include <optional>

#include "apps/service/service_test_support.hpp"

namespace bondline::testing {
namespace {

using nlohmann::json;

constexpr double kResinCure_s = 5.0;
constexpr double kMissionTimeout_s = 120.0;  // wall time for one mission start to end at --rtf 0
constexpr double kSafeTimeout_s = 60.0;      // wall time for the manipulator to get home after an abort
constexpr double kExitTimeout_s = 10.0;

const std::vector<std::string> kPhases{"preflight", "spray", "detect", "approach", "contact", "cure", "detach"};

class ServeEmbeddedTest : public ::testing::Test {
 protected:
  ServeEmbeddedTest() : directory_("serve-e2e") {
    scenario_ = writeShortCureScenario(directory_.path("short_cure.yaml"), kResinCure_s);
    journal_ = directory_.path("journal.sqlite");
  }

  // --rtf 0 runs the world as fast as it can (about 25x on this machine); the
  // tests that must act inside a phase a few seconds long run at 10x, where a
  // command lands within a fraction of a second of mission time.
  std::vector<std::string> arguments(const std::string& real_time_factor = "0") const {
    return {"--scenario", scenario_, "--rtf", real_time_factor};
  }

  // SIGTERM ends serve with exit 0 (the tests check it on the way out).
  static void stopCleanly(ServeProcess& serve) {
    serve.process().sendSignal(SIGTERM);
    ASSERT_TRUE(serve.process().waitForExit(kExitTimeout_s)) << "SIGTERM did not end serve";
    EXPECT_TRUE(serve.process().exitedWith(0)) << serve.process().describeExit() << "\n" << serve.failure();
  }

  static std::vector<std::string> statesEntered(const std::vector<StreamedEvent>& events) {
    std::vector<std::string> states;
    for (const StreamedEvent& event : events) {
      if (event.type == "mission.state") states.push_back(event.data["data"].value("to", ""));
    }
    return states;
  }

  static double phaseLength(const json& view, const std::string& name) {
    for (const json& phase : view["phases"]) {
      if (phase.value("name", "") == name && phase["end_s"].is_number()) {
        return phase["end_s"].get<double>() - phase["start_s"].get<double>();
      }
    }
    return -1.0;
  }

  // The mission's timeline: the seven phases in order, each closed, each
  // starting where the one before started or later.
  static void expectCompleteTimeline(const json& view) {
    const json& phases = view["phases"];
    ASSERT_EQ(phases.size(), kPhases.size()) << phases.dump();
    for (std::size_t i = 0; i < kPhases.size(); ++i) {
      EXPECT_EQ(phases[i].value("name", ""), kPhases[i]);
      ASSERT_TRUE(phases[i]["start_s"].is_number() && phases[i]["end_s"].is_number()) << phases[i].dump();
      EXPECT_GE(phases[i]["end_s"].get<double>(), phases[i]["start_s"].get<double>());
      if (i > 0) {
        EXPECT_GE(phases[i]["start_s"].get<double>(), phases[i - 1]["start_s"].get<double>());
      }
    }
  }

  static void expectIncreasingIds(const std::vector<StreamedEvent>& events) {
    for (std::size_t i = 1; i < events.size(); ++i) {
      EXPECT_GT(events[i].id, events[i - 1].id) << "event " << i << " (" << events[i].type << ")";
    }
  }

  ScratchDirectory directory_;
  std::string scenario_;
  std::string journal_;
};

TEST_F(ServeEmbeddedTest, GivenAMissionThenItsEventStreamFollowsItToCompletionAndTheResultIsMeasured) {
  ServeProcess serve(journal_, arguments());
  ASSERT_TRUE(serve.ready()) << serve.failure();
  const api::ClientResponse created = serve.post("/v1/missions", missionRequest("pier-1", kResinCure_s));
  ASSERT_EQ(created.status, 201) << created.body;
  EXPECT_EQ(created.header("Location"), "/v1/missions/pier-1");

  api::StreamOutcome outcome;
  const std::vector<StreamedEvent> events =
      serve.follow("/v1/missions/pier-1/events", std::nullopt, [](const StreamedEvent&) { return false; },
                   kMissionTimeout_s, &outcome);
  ASSERT_TRUE(outcome.ended_by_server) << "the stream did not end with the mission: " << outcome.error << "\n"
                                       << serve.failure();
  ASSERT_FALSE(events.empty());
  expectIncreasingIds(events);
  for (const StreamedEvent& event : events) {
    EXPECT_EQ(event.data.value("mission_id", ""), "pier-1");
    EXPECT_EQ(event.data.value("type", ""), event.type);
    EXPECT_EQ(event.data.value("id", std::uint64_t{0}), event.id);
  }
  EXPECT_EQ(events.front().type, "mission.submitted");
  // Every phase was entered, in the machine's order, and the mission ended completed.
  const std::vector<std::string> states = statesEntered(events);
  std::size_t next = 0;
  for (const std::string& state : states) {
    if (next < kPhases.size() && state.rfind(kPhases[next], 0) == 0) ++next;
  }
  EXPECT_EQ(next, kPhases.size()) << "states entered: " << json(states).dump();
  ASSERT_FALSE(states.empty());
  EXPECT_EQ(states.back(), "completed");
  const auto finished = std::find_if(events.begin(), events.end(),
                                     [](const StreamedEvent& event) { return event.type == "mission.finished"; });
  ASSERT_NE(finished, events.end());
  EXPECT_EQ(finished->data["data"].value("outcome", ""), "completed");
  // The cure reported its progress: 5 s owed, counting down.
  double last_remaining = kResinCure_s + 1e-9;
  int progress_events = 0;
  for (const StreamedEvent& event : events) {
    if (event.type != "mission.progress") continue;
    ++progress_events;
    const json& data = event.data["data"];
    EXPECT_EQ(data.value("cure_s", 0.0), kResinCure_s);
    EXPECT_LE(data.value("cure_remaining_s", -1.0), last_remaining);
    EXPECT_GE(data.value("cure_remaining_s", -1.0), 0.0);
    last_remaining = data.value("cure_remaining_s", -1.0);
  }
  EXPECT_GE(progress_events, 1);

  // The run's measurements (they may follow the end by a step).
  bool measured = false;
  const json view = serve.waitForMission(
      "pier-1", [](const json& mission) { return isFinished(mission) && mission["result"].is_object(); }, 10.0,
      &measured);
  ASSERT_TRUE(measured) << describeMission(view) << "\n" << view.dump();
  EXPECT_EQ(view.value("state", ""), "completed");
  EXPECT_EQ(view.value("outcome", ""), "completed") << view.value("reason", "");
  const json& result = view["result"];
  EXPECT_EQ(result.value("bond", ""), "formed") << result.dump();
  ASSERT_TRUE(result["placement_error_m"].is_number()) << result.dump();
  EXPECT_LT(result["placement_error_m"].get<double>(), 0.02);
  ASSERT_TRUE(result["orientation_dot"].is_number()) << result.dump();
  EXPECT_GE(result["orientation_dot"].get<double>(), 0.9995);
  std::printf("pier-1: %zu events, placement %.4f m, orientation %.6f, bond %s, cure phase %.2f s\n", events.size(),
              result["placement_error_m"].get<double>(), result["orientation_dot"].get<double>(),
              result.value("bond", "").c_str(), phaseLength(view, "cure"));
  expectCompleteTimeline(view);
  EXPECT_GE(phaseLength(view, "cure"), kResinCure_s - 0.05);
  EXPECT_EQ(view["progress"].value("cure_remaining_s", -1.0), 0.0) << view["progress"].dump();

  // The stream of a finished mission: everything again, then the server closes it.
  api::StreamOutcome again;
  const std::vector<StreamedEvent> replay = serve.follow(
      "/v1/missions/pier-1/events", std::nullopt, [](const StreamedEvent&) { return false; }, 10.0, &again);
  EXPECT_TRUE(again.ended_by_server);
  ASSERT_GE(replay.size(), events.size());
  for (std::size_t i = 0; i < events.size(); ++i) EXPECT_EQ(replay[i].id, events[i].id);
  stopCleanly(serve);
}

// The service knows its world and its resin (the short-cure scenario: 5 s
// cure, window 1-25 N, worklife 600 s): a request that passes its own rules
// but cannot bond there is refused with the field and the limit, and nothing
// is created.
TEST_F(ServeEmbeddedTest, GivenRequestsThatDoNotFitTheWorldThenEachIs400NamingTheFieldAndNothingIsCreated) {
  ServeProcess serve(journal_, arguments());
  ASSERT_TRUE(serve.ready()) << serve.failure();
  const auto with = [](const char* key, json value) {
    json request = missionRequest("unfit", kResinCure_s);
    request[key] = std::move(value);
    return request;
  };
  struct Case {
    json request;
    std::string field;
    std::string reason_part;
  };
  for (const Case& bad : std::vector<Case>{
           {with("site", {{"point", {3.0, 0.0, 3.0}}, {"normal", {-1.0, 0.0, 0.0}}}), "site.point",
            "not on a bridge element's surface: 3.000 m from the nearest"},
           {with("site", {{"point", {6.0, 0.0, -500.0}}, {"normal", {-1.0, 0.0, 0.0}}}), "site.point",
            "not on a bridge element's surface"},
           {with("site", {{"point", {6.0, 0.0, 3.0}}, {"normal", {-0.984808, 0.173648, 0.0}}}), "site.normal",
            "10.0 deg off the normal of the face it is on"},
           {with("force_n", 30.0), "force_n", "outside the resin's curing window [1, 25] N"},
           {with("force_n", 20.0), "force_n", "more than manipulator 'manipulator' can hold on this face: at most"},
           {with("cure_s", 2.0), "cure_s", "shorter than the resin needs under force, 5 s"},
           {with("worklife_s", 900.0), "worklife_s", "longer than the resin's worklife, 600 s"},
           {with("sensor", "thermometer"), "sensor",
            "unknown sensor 'thermometer' (known: accelerometer, strain_gauge, tilt_meter)"},
       }) {
    const api::ClientResponse refused = serve.post("/v1/missions", bad.request);
    EXPECT_EQ(refused.status, 400) << bad.request.dump() << "\n" << refused.body;
    const json body = json::parse(refused.body, nullptr, false);
    ASSERT_TRUE(body.contains("fields")) << refused.body;
    ASSERT_EQ(body["fields"].size(), 1u) << refused.body;
    EXPECT_EQ(body["fields"][0].value("field", ""), bad.field) << refused.body;
    EXPECT_THAT(body["fields"][0].value("reason", ""), ::testing::HasSubstr(bad.reason_part)) << refused.body;
  }
  const json missions = serve.getJson("/v1/missions");
  ASSERT_TRUE(missions.contains("missions")) << missions.dump();
  EXPECT_TRUE(missions["missions"].empty()) << missions.dump();
  // The catalog the sensor names come from, as the scenario has it.
  const json sensors = serve.getJson("/v1/sensors");
  ASSERT_TRUE(sensors.contains("sensors")) << sensors.dump();
  ASSERT_EQ(sensors["sensors"].size(), 3u) << sensors.dump();
  EXPECT_EQ(sensors["sensors"][2].value("name", ""), "tilt_meter");
  EXPECT_EQ(sensors["sensors"][2].value("mass_kg", 0.0), 0.12);
  EXPECT_EQ(sensors["sensors"][2].value("contact_face", ""), "-z");
  EXPECT_NEAR(sensors["sensors"][2].value("contact_area_m2", 0.0), 0.07 * 0.05, 1e-12);
  stopCleanly(serve);
}

TEST_F(ServeEmbeddedTest, GivenAPauseDuringTheCureThenTheCureIsNotShortenedAndTheMissionCompletes) {
  constexpr double kCure_s = 10.0;  // long enough to pause and resume inside it
  ServeProcess serve(journal_, arguments("10"));
  ASSERT_TRUE(serve.ready()) << serve.failure();
  ASSERT_EQ(serve.post("/v1/missions", missionRequest("pier-2", kCure_s)).status, 201);
  const auto in_cure = [](const StreamedEvent& event) {
    return event.type == "mission.state" && event.data["data"].value("to", "") == "cure/hold";
  };
  const std::vector<StreamedEvent> before = serve.follow("/v1/missions/pier-2/events", std::nullopt, in_cure,
                                                         kMissionTimeout_s);
  ASSERT_TRUE(!before.empty() && in_cure(before.back())) << serve.failure();

  const api::ClientResponse paused = serve.post("/v1/missions/pier-2/pause", json::object());
  ASSERT_EQ(paused.status, 200) << paused.body;
  const json paused_view = json::parse(paused.body);
  EXPECT_EQ(paused_view.value("state", ""), "paused");
  EXPECT_EQ(paused_view.value("paused_in", ""), "cure/hold");
  const double remaining_at_pause = paused_view["progress"].value("cure_remaining_s", -1.0);
  EXPECT_GT(remaining_at_pause, 0.0) << paused_view["progress"].dump();
  EXPECT_LE(remaining_at_pause, kCure_s);
  // A pause in the cure keeps the force on: the manipulator is still in contact.
  const double paused_at_s = paused_view.value("now_s", 0.0);
  bool waited = false;
  const json still = serve.waitForMission(
      "pier-2", [&](const json& view) { return view.value("now_s", 0.0) >= paused_at_s + 2.0; }, 30.0, &waited);
  ASSERT_TRUE(waited) << "mission time does not advance while paused: " << describeMission(still);
  EXPECT_EQ(still.value("state", ""), "paused") << "the machine does not advance while paused";
  const json manipulator = serve.getJson("/v1/fleet/manipulator");
  ASSERT_TRUE(manipulator.is_object());
  EXPECT_TRUE(manipulator["state"].value("in_contact", false)) << manipulator.dump();
  EXPECT_EQ(serve.post("/v1/missions/pier-2/pause", json::object()).status, 409) << "paused twice";

  const api::ClientResponse resumed = serve.post("/v1/missions/pier-2/resume", json::object());
  ASSERT_EQ(resumed.status, 200) << resumed.body;
  const json resumed_view = json::parse(resumed.body);
  EXPECT_NE(resumed_view.value("state", ""), "paused");
  const double remaining_at_resume = resumed_view["progress"].value("cure_remaining_s", -1.0);
  EXPECT_GE(remaining_at_resume, 0.0);
  EXPECT_LE(remaining_at_resume, remaining_at_pause + 1e-6) << "the cure owed never grows";
  std::printf("pier-2: paused with %.2f s of cure owed, resumed with %.2f s owed, %.2f s of mission time later\n",
              remaining_at_pause, remaining_at_resume, resumed_view.value("now_s", 0.0) - paused_at_s);

  bool done = false;
  const json view = serve.waitForMission(
      "pier-2", [](const json& mission) { return isFinished(mission) && mission["result"].is_object(); },
      kMissionTimeout_s, &done);
  ASSERT_TRUE(done) << describeMission(view);
  EXPECT_EQ(view.value("outcome", ""), "completed") << view.value("reason", "");
  expectCompleteTimeline(view);
  // The whole cure was held: the phase is at least the cure long, the pause inside it.
  EXPECT_GE(phaseLength(view, "cure"), kCure_s - 0.05) << view["phases"].dump();
  ASSERT_EQ(view["pauses"].size(), 1u) << view["pauses"].dump();
  const json& pause = view["pauses"][0];
  EXPECT_EQ(pause.value("state", ""), "cure/hold");
  ASSERT_TRUE(pause["end_s"].is_number());
  EXPECT_GE(pause["end_s"].get<double>() - pause["start_s"].get<double>(), 2.0);
  EXPECT_EQ(view["result"].value("bond", ""), "formed") << view["result"].dump();

  // The pause and the resume are in the stream as commands.
  const std::vector<StreamedEvent> all = serve.follow("/v1/missions/pier-2/events", std::nullopt,
                                                      [](const StreamedEvent&) { return false; }, 10.0);
  std::vector<std::string> commands;
  for (const StreamedEvent& event : all) {
    if (event.type == "mission.command") commands.push_back(event.data["data"].value("command", ""));
  }
  EXPECT_EQ(commands, (std::vector<std::string>{"pause", "resume"}));
  stopCleanly(serve);
}

TEST_F(ServeEmbeddedTest, GivenAnAbortDuringTheApproachThenTheMissionIsAbortedAndTheManipulatorGetsSafe) {
  ServeProcess serve(journal_, arguments("10"));
  ASSERT_TRUE(serve.ready()) << serve.failure();
  ASSERT_EQ(serve.post("/v1/missions", missionRequest("pier-3", kResinCure_s)).status, 201);
  const auto approaching = [](const StreamedEvent& event) {
    return event.type == "mission.state" && event.data["data"].value("to", "") == "approach";
  };
  const std::vector<StreamedEvent> before =
      serve.follow("/v1/missions/pier-3/events", std::nullopt, approaching, kMissionTimeout_s);
  ASSERT_TRUE(!before.empty() && approaching(before.back())) << serve.failure();

  const std::string reason = "e2e: operator abort during the approach";
  const api::ClientResponse aborted = serve.post("/v1/missions/pier-3/abort", json{{"reason", reason}});
  ASSERT_EQ(aborted.status, 200) << aborted.body;
  const json aborted_view = json::parse(aborted.body);
  EXPECT_EQ(aborted_view.value("outcome", ""), "aborted");
  EXPECT_NE(aborted_view.value("reason", "").find(reason), std::string::npos) << aborted_view.value("reason", "");
  EXPECT_EQ(serve.post("/v1/missions/pier-3/abort", json::object()).status, 409) << "aborted twice";
  EXPECT_EQ(serve.post("/v1/missions/pier-3/resume", json::object()).status, 409);

  // Safe: the manipulator never touches the wall after the abort, and ends
  // landed (or hovering still, clear of the wall, with no skill left to run).
  bool touched = false;
  json last = nullptr;
  const bool safe = pollFor(
      [&] {
        const json vehicle = serve.getJson("/v1/fleet/manipulator");
        if (!vehicle.is_object() || !vehicle["state"].is_object()) return false;
        last = vehicle;
        const json& state = vehicle["state"];
        touched = touched || state.value("in_contact", false);
        if (!state.value("armed", true)) return true;
        const json& velocity = state["velocity"];
        const double speed = std::hypot(velocity[0].get<double>(), velocity[1].get<double>(), velocity[2].get<double>());
        const std::string skill = state.value("active_skill", "");
        return speed < 0.05 && (skill == "none" || skill == "hover");
      },
      kSafeTimeout_s, std::chrono::milliseconds(50));
  EXPECT_TRUE(safe) << "the manipulator is neither landed nor in a still hover: " << last.dump();
  EXPECT_FALSE(touched) << "the manipulator touched the wall after the abort";
  ASSERT_TRUE(last.is_object());
  EXPECT_LT(last["state"]["pose"]["position"][0].get<double>(), 6.0 - 0.3) << "clear of the pier wall (x = 6 m)";
  std::printf("pier-3: after the abort the manipulator is %s at [%.2f, %.2f, %.2f]\n",
              last["state"].value("armed", true) ? "hovering" : "landed",
              last["state"]["pose"]["position"][0].get<double>(), last["state"]["pose"]["position"][1].get<double>(),
              last["state"]["pose"]["position"][2].get<double>());

  const json view = serve.getJson("/v1/missions/pier-3");
  EXPECT_EQ(view.value("state", ""), "aborted");
  const std::vector<std::string> phase_names = [&] {
    std::vector<std::string> names;
    for (const json& phase : view["phases"]) names.push_back(phase.value("name", ""));
    return names;
  }();
  EXPECT_EQ(std::count(phase_names.begin(), phase_names.end(), "contact"), 0) << "no contact after an abort in approach";
  stopCleanly(serve);
}

TEST_F(ServeEmbeddedTest, GivenTwoMissionsThenTheSecondQueuesAndStartsAfterTheFirstAndBothComplete) {
  ServeProcess serve(journal_, arguments());
  ASSERT_TRUE(serve.ready()) << serve.failure();
  ASSERT_EQ(serve.post("/v1/missions", missionRequest("first", kResinCure_s)).status, 201);
  // Another site on the pier: the first sensor stays bonded where it was put.
  const api::ClientResponse second = serve.post("/v1/missions", missionRequest("second", kResinCure_s, "pier-wall-north"));
  ASSERT_EQ(second.status, 201) << second.body;
  EXPECT_EQ(json::parse(second.body).value("state", ""), "queued");
  const json queued = serve.getJson("/v1/missions?state=queued");
  ASSERT_TRUE(queued.is_object());
  ASSERT_EQ(queued["missions"].size(), 1u) << queued.dump();
  EXPECT_EQ(queued["missions"][0].value("id", ""), "second");

  int finished_count = 0;
  const std::vector<StreamedEvent> events = serve.follow(
      "/v1/events", std::nullopt,
      [&](const StreamedEvent& event) { return event.type == "mission.finished" && ++finished_count == 2; },
      2.0 * kMissionTimeout_s);
  ASSERT_EQ(finished_count, 2) << serve.failure();
  expectIncreasingIds(events);
  std::optional<std::uint64_t> first_finished_id, second_started_id;
  double first_finished_s = 0.0, second_started_s = 0.0;
  for (const StreamedEvent& event : events) {
    const std::string mission = event.data.value("mission_id", "");
    if (event.type == "mission.finished") {
      EXPECT_EQ(event.data["data"].value("outcome", ""), "completed") << mission << ": " << event.data.dump();
      if (mission == "first") {
        first_finished_id = event.id;
        first_finished_s = event.data.value("time_s", 0.0);
      }
      EXPECT_TRUE(mission != "second" || first_finished_id) << "the second finished before the first";
    }
    if (event.type == "mission.state" && mission == "second" && event.data["data"].value("from", "") == "queued" &&
        !second_started_id) {
      second_started_id = event.id;
      second_started_s = event.data.value("time_s", 0.0);
    }
  }
  ASSERT_TRUE(first_finished_id && second_started_id);
  EXPECT_GT(*second_started_id, *first_finished_id) << "the second started before the first ended";
  EXPECT_GE(second_started_s, first_finished_s);

  const json list = serve.getJson("/v1/missions?state=completed");
  ASSERT_TRUE(list.is_object());
  ASSERT_EQ(list["missions"].size(), 2u) << list.dump();
  EXPECT_EQ(list["missions"][0].value("id", ""), "first");
  EXPECT_EQ(list["missions"][1].value("id", ""), "second");
  // The ground crew loaded a new sensor after the first landed: each mission
  // mounted its own, on its own resin.
  for (const std::string id : {"first", "second"}) {
    const json view = serve.waitForMission(
        id, [](const json& mission) { return isFinished(mission) && mission["result"].is_object(); }, 10.0);
    const json& result = view["result"];
    EXPECT_EQ(result.value("bond", ""), "formed") << id << ": " << result.dump();
    ASSERT_TRUE(result["placement_error_m"].is_number()) << id << ": " << result.dump();
    EXPECT_LT(result["placement_error_m"].get<double>(), 0.02) << id;
  }
  const json first_view = serve.getJson("/v1/missions/first");
  const json second_view = serve.getJson("/v1/missions/second");
  ASSERT_FALSE(first_view["phases"].empty());
  ASSERT_FALSE(second_view["phases"].empty());
  EXPECT_GE(second_view["phases"][0]["start_s"].get<double>(), first_view["phases"].back()["end_s"].get<double>());
  stopCleanly(serve);
}

}  // namespace
}  // namespace bondline::testing
