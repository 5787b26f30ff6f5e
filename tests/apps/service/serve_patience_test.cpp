// The agent's bounded patience across real processes: `bondline sim` (world
// and agents) and `bondline serve --external-agents` on one private DDS
// domain over loopback. serve is killed with SIGKILL during the cure and left
// dead past the cure plus the manipulator's `skills.contact.unattended_margin_s`:
// the agent holds the cure in full, then detaches on its own at the margin,
// leaves the sensor on the wall and hovers (its states say so, and are read
// here straight off the bus, as a third participant, with the sim's truth
// record of the sensor: bonded on the wall). A serve restarted on the
// same journal reads the agent's account and ends the mission completed with
// that reason, not interrupted or lost.
#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <sstream>

#include "apps/service/service_test_support.hpp"
#include "bondline/bus/bus_participant.hpp"
#include "bondline/bus/bus_reader.hpp"
#include "bondline/bus/vehicle_health_monitor.hpp"

namespace bondline::testing {
namespace {

using nlohmann::json;

constexpr double kResinCure_s = 20.0;
constexpr double kMargin_s = 8.0;  // the scenario's vehicles.manipulator.skills.contact.unattended_margin_s
constexpr double kAnnounceTimeout_s = 15.0;
constexpr double kDiscoveryTimeout_s = 15.0;
constexpr double kMissionTimeout_s = 120.0;
// One control tick of the agent (the failsafe is checked every tick) at the
// scenario's 1 kHz physics, and one state period (20 Hz) for what the bus shows.
constexpr double kTick_s = 0.001;

std::string writePatienceScenario(const std::string& path) {
  writeShortCureScenario(path, kResinCure_s);
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  const std::string anchor = "    type: manipulator\n";
  const std::size_t at = text.find(anchor);
  if (at == std::string::npos) throw std::runtime_error("bridge_mission.yaml has no manipulator entry any more");
  std::ostringstream margin;
  margin << "    skills:\n      contact:\n        unattended_margin_s: " << kMargin_s << "\n";
  text.insert(at + anchor.size(), margin.str());
  std::ofstream(path) << text;
  return path;
}

class ServePatienceTest : public ::testing::Test {
 protected:
  ServePatienceTest() : directory_("serve-patience") {
    scenario_ = writePatienceScenario(directory_.path("patience.yaml"));
    journal_ = directory_.path("journal.sqlite");
    domain_id_ = claimTestDomain();
  }

  std::unique_ptr<ServeProcess> startServe() const {
    return std::make_unique<ServeProcess>(journal_, std::vector<std::string>{"--scenario", scenario_, "--external-agents",
                                                                             "--domain", std::to_string(domain_id_)});
  }
  static bool waitForFleet(const ServeProcess& serve) {
    return pollFor([&] { return bothVehiclesAlive(serve); }, kDiscoveryTimeout_s, std::chrono::milliseconds(50));
  }

  ScratchDirectory directory_;
  std::string scenario_;
  std::string journal_;
  std::uint32_t domain_id_ = 0;
};

TEST_F(ServePatienceTest, GivenServeKilledInTheCureAndGoneForLongerThanTheMarginThenTheAgentDetachesOnItsOwnAndTheMissionReadsIt) {
  BondlineProcess sim("sim", {"sim", scenario_, "--domain", std::to_string(domain_id_), "--rtf", "10", "--quiet"});
  ASSERT_TRUE(sim.waitForLine("bondline sim:", kAnnounceTimeout_s)) << sim.stderrText();
  // The test's own view of the agents' states, independent of serve.
  bus::BusDomain domain(domain_id_);
  bus::BusParticipant observer(domain, {"test-observer"});
  bus::VehicleHealthMonitor monitor(observer);
  bus::SensorTruthReader truth(observer);  // the sim's truth record for reports
  const auto start = std::chrono::steady_clock::now();
  const auto manipulator = [&]() -> std::optional<VehicleStateMessage> {
    EXPECT_TRUE(monitor.update(secondsSince(start)).ok());
    const auto record = monitor.record("manipulator");
    if (!record || !record->last_state) return std::nullopt;
    return record->last_state;
  };

  double killed_in_cure_at_s = 0.0;
  {
    const auto serve = startServe();
    ASSERT_TRUE(serve->ready()) << serve->failure();
    ASSERT_TRUE(waitForFleet(*serve)) << serve->failure();
    ASSERT_EQ(serve->post("/v1/missions", missionRequest("patient-1", kResinCure_s)).status, 201);
    bool curing = false;
    const json view = serve->waitForMission(
        "patient-1", [](const json& mission) { return mission.value("state", "") == "cure/hold" || isFinished(mission); },
        kMissionTimeout_s, &curing);
    ASSERT_TRUE(curing && view.value("state", "") == "cure/hold") << describeMission(view) << "\n" << sim.stderrText();
    killed_in_cure_at_s = view.value("now_s", 0.0);
    serve->process().sendSignal(SIGKILL);
    ASSERT_TRUE(serve->process().waitForExit(10.0));
    ASSERT_TRUE(serve->process().killedBy(SIGKILL));
    // Still within the cure when it died: the hold is the agent's to finish.
    ASSERT_GT(view["cure"].value("remaining_s", 0.0), 1.0) << view["cure"].dump();
  }

  // No serve now. The agent finishes the cure, waits the margin, then detaches.
  std::optional<VehicleStateMessage> state;
  ASSERT_TRUE(pollFor(
      [&] {
        state = manipulator();
        return state && state->unattended && state->unattended->end_s;
      },
      kMissionTimeout_s, std::chrono::milliseconds(20)))
      << (state ? "no account in its states" : "no state from the manipulator") << "\n" << sim.stderrText();
  const UnattendedDetach account = *state->unattended;
  std::printf("hold ended at t = %.3f s (agent clock), the agent detached at t = %.3f s (margin %.3f s), backed off at %.3f s\n",
              account.goal_end_s, account.start_s, account.start_s - account.goal_end_s, *account.end_s);
  EXPECT_EQ(account.after_kind, SkillKind::hold);
  EXPECT_GT(account.goal_end_s, killed_in_cure_at_s) << "the hold ran on after serve died";
  EXPECT_NEAR(account.start_s - account.goal_end_s, kMargin_s, 2.0 * kTick_s) << "the declared margin, on the agent's clock";
  EXPECT_TRUE(account.released_payload) << "the cure completed: the sensor stays on the wall";
  EXPECT_FALSE(state->in_contact);
  EXPECT_TRUE(state->armed) << "hovering, backed off";
  EXPECT_GT(state->pose.position.z(), 1.0) << "airborne, not fallen";
  EXPECT_LT(state->pose.position.x(), 6.0 - 0.3) << "backed off the wall (x = 6 m)";
  // And it holds there once the retract has settled: 3 s and 5 s after it
  // ended (agent clock) it has not moved (at end_s it may still be moving
  // out at the retract speed).
  const auto stateAt = [&](double time_s) {
    std::optional<VehicleStateMessage> sampled;
    EXPECT_TRUE(pollFor(
        [&] {
          sampled = manipulator();
          return sampled && sampled->time_s >= time_s;
        },
        30.0));
    return sampled;
  };
  const std::optional<VehicleStateMessage> settled = stateAt(*account.end_s + 3.0);
  const std::optional<VehicleStateMessage> later = stateAt(*account.end_s + 5.0);
  ASSERT_TRUE(settled && later);
  EXPECT_LT((later->pose.position - settled->pose.position).norm(), 0.02) << "hovering where it backed off";
  EXPECT_LT(later->twist.linear.norm(), 0.05);
  EXPECT_TRUE(later->armed);
  EXPECT_FALSE(later->in_contact);

  // The truth (the sim's record, not the agent's word): the sensor is on the
  // wall, bonded, where the resin is.
  std::optional<SensorTruthMessage> record;
  ASSERT_TRUE(pollFor(
      [&] {
        for (const SensorTruthMessage& received : truth.takeAll()) {
          if (received.vehicle_id == "manipulator") record = received;
        }
        return record.has_value();
      },
      30.0))
      << "no truth record of the released sensor\n" << sim.stderrText();
  EXPECT_EQ(record->release_index, 0u);
  EXPECT_TRUE(record->bond_formed) << record->bond_reason;
  EXPECT_NEAR(record->position.x(), 6.0, 0.02) << "on the pier wall's face";
  ASSERT_TRUE(record->placement_error_m);
  EXPECT_LT(*record->placement_error_m, 0.02);
  EXPECT_LT(state->pose.position.x() , record->position.x() - 0.3) << "the rod is clear of the sensor";

  // serve comes back on the same journal: it re-attaches and reads the account.
  const auto serve = startServe();
  ASSERT_TRUE(serve->ready()) << serve->failure();
  bool finished = false;
  const json view = serve->waitForMission(
      "patient-1", [](const json& mission) { return isFinished(mission); }, kMissionTimeout_s, &finished);
  ASSERT_TRUE(finished) << describeMission(view) << "\n" << serve->failure();
  EXPECT_EQ(view.value("outcome", ""), "completed") << describeMission(view);
  const std::string reason = view.value("reason", "");
  EXPECT_NE(reason.find("detached on its own"), std::string::npos) << reason;
  EXPECT_NE(reason.find("leaving the sensor on the surface"), std::string::npos) << reason;
  EXPECT_NEAR(view["cure"].value("end_s", 0.0), account.goal_end_s, 1e-6) << "the cure ended when the agent's hold did";
  EXPECT_DOUBLE_EQ(view["cure"].value("remaining_s", -1.0), 0.0);
  EXPECT_NE(serve->process().stderrText().find("re-attached: patient-1"), std::string::npos)
      << serve->process().stderrText();
  // Nothing pressed on the wall again: the states since the restart show no contact.
  for (int i = 0; i < 20; ++i) {
    const auto now = manipulator();
    ASSERT_TRUE(now);
    EXPECT_FALSE(now->in_contact);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  serve->process().sendSignal(SIGTERM);
  ASSERT_TRUE(serve->process().waitForExit(10.0));
  EXPECT_TRUE(serve->process().exitedWith(0)) << serve->process().describeExit();
}

}  // namespace
}  // namespace bondline::testing
