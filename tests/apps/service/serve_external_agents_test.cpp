// The two-process deployment: `bondline sim` (world and agents) and
// `bondline serve --external-agents` (orchestrator and HTTP API) on one
// private DDS domain over loopback. A mission runs across the two; killing
// the sim with SIGKILL mid-mission makes serve see its vehicles lost within
// 3 s (DDS liveliness) and fail the mission with that reason.
#include <gtest/gtest.h>

#include <csignal>

#include "apps/service/service_test_support.hpp"

namespace bondline::testing {
namespace {

using nlohmann::json;

constexpr double kResinCure_s = 5.0;
constexpr double kLossBound_s = 3.0;
constexpr double kAnnounceTimeout_s = 15.0;
constexpr double kDiscoveryTimeout_s = 15.0;
constexpr double kMissionTimeout_s = 90.0;
// The sim's pace (serve's mission clock follows the agents' state stamps):
// fast enough for CI, slow enough that the sim and serve share 2 cores.
constexpr const char* kRealTimeFactor = "10";

class ServeExternalAgentsTest : public ::testing::Test {
 protected:
  ServeExternalAgentsTest() : directory_("serve-external") {
    scenario_ = writeShortCureScenario(directory_.path("short_cure.yaml"), kResinCure_s);
    journal_ = directory_.path("journal.sqlite");
    domain_ = std::to_string(claimTestDomain());
  }

  std::unique_ptr<BondlineProcess> startSim() const {
    auto sim = std::make_unique<BondlineProcess>(
        "sim", std::vector<std::string>{"sim", scenario_, "--domain", domain_, "--rtf", kRealTimeFactor, "--quiet"});
    return sim;
  }
  std::unique_ptr<ServeProcess> startServe() const {
    return std::make_unique<ServeProcess>(
        journal_, std::vector<std::string>{"--scenario", scenario_, "--external-agents", "--domain", domain_});
  }
  // Waits until serve's fleet has both vehicles alive.
  static bool waitForFleet(const ServeProcess& serve) {
    return pollFor([&] { return bothVehiclesAlive(serve); }, kDiscoveryTimeout_s, std::chrono::milliseconds(50));
  }

  ScratchDirectory directory_;
  std::string scenario_;
  std::string journal_;
  std::string domain_;
};

TEST_F(ServeExternalAgentsTest, GivenTheSimInAnotherProcessThenAMissionRunsAndKillingTheSimFailsItWithinThreeSeconds) {
  const auto sim = startSim();
  const auto announced = sim->waitForLine("bondline sim:", kAnnounceTimeout_s);
  ASSERT_TRUE(announced) << sim->stderrText();
  EXPECT_EQ(*announced, "bondline sim: 2 vehicles on DDS domain " + domain_);
  const auto serve = startServe();
  ASSERT_TRUE(serve->ready()) << serve->failure();
  ASSERT_TRUE(waitForFleet(*serve)) << serve->getJson("/v1/health").dump() << "\n" << serve->failure();
  const json fleet = serve->getJson("/v1/fleet");
  ASSERT_EQ(fleet["vehicles"].size(), 2u) << fleet.dump();

  ASSERT_EQ(serve->post("/v1/missions", missionRequest("remote-1", kResinCure_s)).status, 201);
  // Mid-mission: the manipulator has flown out and is looking for the resin.
  const auto detecting = [](const StreamedEvent& event) {
    return event.type == "mission.state" && event.data["data"].value("to", "").rfind("detect/", 0) == 0;
  };
  const std::vector<StreamedEvent> before =
      serve->follow("/v1/missions/remote-1/events", std::nullopt, detecting, kMissionTimeout_s);
  ASSERT_TRUE(!before.empty() && detecting(before.back())) << serve->failure() << "\n--- sim ---\n"
                                                             << sim->stderrText();
  // The vehicles' states come from the other process: the manipulator takes off.
  json manipulator = nullptr;
  ASSERT_TRUE(pollFor(
      [&] {
        manipulator = serve->getJson("/v1/fleet/manipulator");
        return manipulator.is_object() && manipulator["state"].is_object() &&
               manipulator["state"].value("armed", false);
      },
      kMissionTimeout_s))
      << manipulator.dump();
  EXPECT_EQ(manipulator.value("health", ""), "alive");
  EXPECT_EQ(manipulator.value("allocated_to", ""), "remote-1");
  EXPECT_EQ(serve->getJson("/v1/missions/remote-1").value("outcome", ""), "in_progress");

  const auto killed_at = std::chrono::steady_clock::now();
  sim->sendSignal(SIGKILL);
  json last_fleet = nullptr;
  const bool lost = pollFor(
      [&] {
        last_fleet = serve->getJson("/v1/fleet");
        if (!last_fleet.is_object()) return false;
        for (const json& vehicle : last_fleet["vehicles"]) {
          if (vehicle.value("health", "") != "lost") return false;
        }
        return last_fleet["vehicles"].size() == 2;
      },
      2.0 * kLossBound_s, std::chrono::milliseconds(20));
  const double lost_after_s = secondsSince(killed_at);
  ASSERT_TRUE(sim->waitForExit(5.0));
  EXPECT_TRUE(sim->killedBy(SIGKILL));
  ASSERT_TRUE(lost) << "not lost within " << 2.0 * kLossBound_s << " s: " << last_fleet.dump();
  std::printf("sim SIGKILL -> serve reports both vehicles lost after %.3f s\n", lost_after_s);
  EXPECT_LT(lost_after_s, kLossBound_s);

  bool failed = false;
  const json view = serve->waitForMission(
      "remote-1", [](const json& mission) { return isFinished(mission); }, 2.0 * kLossBound_s, &failed);
  const double failed_after_s = secondsSince(killed_at);
  ASSERT_TRUE(failed) << "the mission did not end: " << describeMission(view);
  std::printf("sim SIGKILL -> mission failed after %.3f s\n", failed_after_s);
  EXPECT_LT(failed_after_s, kLossBound_s) << "the mission fails within 3 s of the kill";
  EXPECT_EQ(view.value("outcome", ""), "failed") << describeMission(view);
  EXPECT_NE(view.value("reason", "").find("lost"), std::string::npos) << view.value("reason", "");
  EXPECT_NE(view.value("reason", "").find("manipulator"), std::string::npos) << view.value("reason", "");
  const json health = serve->getJson("/v1/health");
  EXPECT_EQ(health["vehicles"].value("lost", 0), 2) << health.dump();

  // serve itself is unharmed and still answers; a clean stop.
  serve->process().sendSignal(SIGTERM);
  ASSERT_TRUE(serve->process().waitForExit(10.0));
  EXPECT_TRUE(serve->process().exitedWith(0)) << serve->process().describeExit();
}

TEST_F(ServeExternalAgentsTest, GivenTheSimInAnotherProcessThenAMissionCompletesAcrossTheTwo) {
  const auto sim = startSim();
  ASSERT_TRUE(sim->waitForLine("bondline sim:", kAnnounceTimeout_s)) << sim->stderrText();
  const auto serve = startServe();
  ASSERT_TRUE(serve->ready()) << serve->failure();
  ASSERT_TRUE(waitForFleet(*serve)) << serve->failure();
  ASSERT_EQ(serve->post("/v1/missions", missionRequest("remote-2", kResinCure_s)).status, 201);
  api::StreamOutcome outcome;
  const std::vector<StreamedEvent> events = serve->follow(
      "/v1/missions/remote-2/events", std::nullopt, [](const StreamedEvent&) { return false; }, 2 * kMissionTimeout_s,
      &outcome);
  ASSERT_TRUE(outcome.ended_by_server) << serve->failure() << "\n--- sim ---\n" << sim->stderrText();
  const json view = serve->getJson("/v1/missions/remote-2");
  EXPECT_EQ(view.value("outcome", ""), "completed") << describeMission(view);
  EXPECT_EQ(view["phases"].size(), 7u) << view["phases"].dump();
  // What the mission itself learnt over the bus: where the manipulator found the resin.
  ASSERT_TRUE(view["results"].is_object());
  EXPECT_TRUE(view["results"]["blob_position"].is_array()) << view["results"].dump();
  // What the sim measured on its world (its truth record for reports,
  // bondline_sensor_truth), as the embedded service measures its own: the
  // same goals (ServeEmbedded's pier-1).
  bool measured = false;
  const json measured_view = serve->waitForMission(
      "remote-2", [](const json& mission) { return mission["result"].is_object(); }, 15.0, &measured);
  ASSERT_TRUE(measured) << describeMission(measured_view) << "\n" << measured_view.dump();
  const json& result = measured_view["result"];
  EXPECT_EQ(result.value("measured_by", ""), "the sim's truth record (bondline_sensor_truth)") << result.dump();
  EXPECT_EQ(result.value("bond", ""), "formed") << result.dump();
  EXPECT_EQ(result.value("sensor", ""), "accelerometer") << result.dump();
  ASSERT_TRUE(result["placement_error_m"].is_number()) << result.dump();
  EXPECT_LT(result["placement_error_m"].get<double>(), 0.02);
  ASSERT_TRUE(result["orientation_dot"].is_number()) << result.dump();
  EXPECT_GE(result["orientation_dot"].get<double>(), 0.9995);
  ASSERT_TRUE(result["orientation_dot_given_normal"].is_number()) << result.dump();
  EXPECT_GE(result["orientation_dot_given_normal"].get<double>(), 0.9995) << "the mission's normal is the wall's";
  ASSERT_TRUE(result["sensor_position_m"].is_array()) << result.dump();
  EXPECT_NEAR(result["sensor_position_m"][0].get<double>(), 6.0, 0.02) << "on the pier wall's face (x = 6 m)";
  std::printf("remote-2 (sim truth record): placement %.4f m, depth %.4f m, orientation %.6f, bond %s\n",
              result["placement_error_m"].get<double>(), result.value("placement_depth_m", -1.0),
              result["orientation_dot"].get<double>(), result.value("bond", "").c_str());
  // The manipulator flies home and lands, on the sim's world.
  json vehicle = nullptr;
  EXPECT_TRUE(pollFor(
      [&] {
        vehicle = serve->getJson("/v1/fleet/manipulator");
        return vehicle.is_object() && vehicle["state"].is_object() && !vehicle["state"].value("armed", true);
      },
      kMissionTimeout_s))
      << vehicle.dump();
  EXPECT_LT(vehicle["state"]["pose"]["position"][2].get<double>(), 0.5) << "landed";
  // A clean exit of the sim: its writers dispose the vehicles' instances, and
  // serve stops counting them at once (no lease to wait for). The
  // orchestrator's fleet knows alive, lost and unknown only, so a departed
  // vehicle shows as lost.
  sim->sendSignal(SIGTERM);
  const auto stopped_at = std::chrono::steady_clock::now();
  ASSERT_TRUE(sim->waitForExit(10.0));
  EXPECT_TRUE(sim->exitedWith(0)) << sim->describeExit() << "\n" << sim->stderrText();
  EXPECT_TRUE(pollFor(
      [&] {
        vehicle = serve->getJson("/v1/fleet/manipulator");
        return vehicle.is_object() && vehicle.value("health", "") != "alive";
      },
      kLossBound_s))
      << vehicle.dump();
  std::printf("sim SIGTERM -> serve stops counting the manipulator after %.3f s\n", secondsSince(stopped_at));
  serve->process().sendSignal(SIGTERM);
  ASSERT_TRUE(serve->process().waitForExit(10.0));
  EXPECT_TRUE(serve->process().exitedWith(0)) << serve->process().describeExit();
}

}  // namespace
}  // namespace bondline::testing
