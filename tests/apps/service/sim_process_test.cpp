// `bondline sim` as a real process: it announces its fleet on one stdout line,
// puts every vehicle of the scenario on the DDS domain it was given (this
// test is the other side, with the health monitor an orchestrator uses),
// leaves the bus on SIGTERM/SIGINT with exit 0 (departed, or lost should the
// best-effort dispose not arrive), is seen lost
// within 3 s when killed, stops by itself after --duration, and refuses bad
// input with exit 2 naming the flag or field.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>

#include "bondline/bus/bus_participant.hpp"
#include "bondline/bus/domain_claim.hpp"
#include "bondline/bus/vehicle_health_monitor.hpp"
#include "apps/service/service_test_support.hpp"
#include "support/child_process.hpp"
#include "support/scratch_directory.hpp"

namespace bondline::testing {
namespace {

using bus::VehicleHealth;

constexpr double kAnnounceTimeout_s = 15.0;  // process start, scenario load, world build
constexpr double kDiscoveryTimeout_s = 10.0;
constexpr double kLossBound_s = 3.0;  // issue 7: killed sim -> its vehicles lost within 3 s
constexpr double kExitTimeout_s = 10.0;

class SimProcessTest : public ::testing::Test {
 protected:
  // Updates the monitor until every vehicle is in `health`; the seconds it took.
  std::optional<double> waitForHealth(const std::vector<std::string>& vehicles, VehicleHealth health,
                                      double timeout_s) {
    const auto start = std::chrono::steady_clock::now();
    const bool reached = pollFor(
        [&] {
          EXPECT_TRUE(monitor_.update(secondsSince(start_)).ok());
          for (const std::string& vehicle : vehicles) {
            const auto record = monitor_.record(vehicle);
            if (!record || record->health != health) return false;
          }
          return true;
        },
        timeout_s);
    if (!reached) return std::nullopt;
    return secondsSince(start);
  }

  // A clean exit disposes the vehicles' state instances (departed). The state
  // topic is best effort, so that one message may not arrive; then the lease
  // runs out (lost). Either way no vehicle counts as alive within the bound.
  bool waitUntilGone(double timeout_s) {
    return pollFor(
        [&] {
          EXPECT_TRUE(monitor_.update(secondsSince(start_)).ok());
          for (const std::string& vehicle : vehicles_) {
            const auto record = monitor_.record(vehicle);
            if (!record || (record->health != VehicleHealth::departed && record->health != VehicleHealth::lost)) {
              return false;
            }
          }
          return true;
        },
        timeout_s);
  }

  std::vector<std::string> simArguments(const std::vector<std::string>& extra) const {
    std::vector<std::string> arguments{"sim", "bridge_mission", "--domain", std::to_string(domain_id())};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    return arguments;
  }
  std::uint32_t domain_id() const { return domain_.id(); }

  const std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  bus::BusDomain domain_{claimTestDomain()};
  bus::BusParticipant orchestrator_{domain_, {"test-orchestrator"}};
  bus::VehicleHealthMonitor monitor_{orchestrator_};
  const std::vector<std::string> vehicles_{"manipulator", "sprayer"};
};

TEST_F(SimProcessTest, GivenTheMissionScenarioThenBothVehiclesAreOnTheDomainAndSigtermLeavesCleanly) {
  BondlineProcess sim("sim", simArguments({"--rtf", "1"}));
  const auto line = sim.waitForLine("bondline sim:", kAnnounceTimeout_s);
  ASSERT_TRUE(line) << "no announcement; stderr:\n" << sim.stderrText();
  EXPECT_EQ(*line, "bondline sim: 2 vehicles on DDS domain " + std::to_string(domain_id()));

  ASSERT_TRUE(waitForHealth(vehicles_, VehicleHealth::alive, kDiscoveryTimeout_s)) << sim.stderrText();
  // Paced at wall time: the states' simulation time advances at about 1 s per s.
  const double first = monitor_.record("manipulator")->last_state->time_s;
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  ASSERT_TRUE(monitor_.update(secondsSince(start_)).ok());
  const double advanced = monitor_.record("manipulator")->last_state->time_s - first;
  EXPECT_GT(advanced, 0.6);
  EXPECT_LT(advanced, 1.4);
  const VehicleStateMessage state = *monitor_.record("manipulator")->last_state;
  EXPECT_FALSE(state.armed) << "nobody commanded it: it stays on the ground";
  EXPECT_GT(state.state_of_charge, 0.9);

  sim.sendSignal(SIGTERM);
  ASSERT_TRUE(sim.waitForExit(kExitTimeout_s)) << "SIGTERM did not end the sim";
  EXPECT_TRUE(sim.exitedWith(0)) << sim.describeExit() << "\n" << sim.stderrText();
  EXPECT_TRUE(waitUntilGone(kLossBound_s)) << "the vehicles still count as alive after a clean exit";
}

TEST_F(SimProcessTest, GivenTheSimKilledThenItsVehiclesAreLostWithinThreeSeconds) {
  BondlineProcess sim("sim", simArguments({"--rtf", "1"}));
  ASSERT_TRUE(sim.waitForLine("bondline sim:", kAnnounceTimeout_s)) << sim.stderrText();
  ASSERT_TRUE(waitForHealth(vehicles_, VehicleHealth::alive, kDiscoveryTimeout_s)) << sim.stderrText();
  sim.sendSignal(SIGKILL);
  const auto lost_after = waitForHealth(vehicles_, VehicleHealth::lost, 2.0 * kLossBound_s);
  ASSERT_TRUE(sim.waitForExit(kExitTimeout_s));
  EXPECT_TRUE(sim.killedBy(SIGKILL));
  ASSERT_TRUE(lost_after) << "not lost within " << 2.0 * kLossBound_s << " s";
  std::printf("sim SIGKILL -> both vehicles lost after %.3f s\n", *lost_after);
  EXPECT_LT(*lost_after, kLossBound_s);
}

TEST_F(SimProcessTest, GivenSigintThenTheSimExitsZero) {
  BondlineProcess sim("sim", simArguments({"--rtf", "0"}));
  ASSERT_TRUE(sim.waitForLine("bondline sim:", kAnnounceTimeout_s)) << sim.stderrText();
  sim.sendSignal(SIGINT);
  ASSERT_TRUE(sim.waitForExit(kExitTimeout_s));
  EXPECT_TRUE(sim.exitedWith(0)) << sim.describeExit() << "\n" << sim.stderrText();
  EXPECT_NE(sim.stderrText().find("SIGINT"), std::string::npos) << sim.stderrText();
}

TEST_F(SimProcessTest, GivenADurationThenTheSimStopsByItselfAfterThatMuchSimulationTime) {
  BondlineProcess sim("sim", simArguments({"--rtf", "5", "--duration", "5"}));
  ASSERT_TRUE(sim.waitForLine("bondline sim:", kAnnounceTimeout_s)) << sim.stderrText();
  ASSERT_TRUE(waitForHealth(vehicles_, VehicleHealth::alive, kDiscoveryTimeout_s)) << sim.stderrText();
  ASSERT_TRUE(sim.waitForExit(30.0)) << "5 s of simulation time did not end";
  EXPECT_TRUE(sim.exitedWith(0)) << sim.describeExit() << "\n" << sim.stderrText();
  EXPECT_NE(sim.stderrText().find("stopped after 5.0 s of simulation time"), std::string::npos) << sim.stderrText();
  ASSERT_TRUE(waitUntilGone(kLossBound_s)) << "the vehicles still count as alive after the sim stopped";
  // The last state it published is from the end of its 5 s.
  const double last_time = monitor_.record("sprayer")->last_state->time_s;
  EXPECT_GT(last_time, 4.5);
  EXPECT_LE(last_time, 5.0 + 1e-9);
}

TEST_F(SimProcessTest, GivenAUserNamedLoopbackConfigurationThenTheVehiclesAreFoundThroughIt) {
  const ScratchDirectory directory;
  const std::filesystem::path config = directory / "dds.xml";
  std::ofstream(config) << "<CycloneDDS xmlns=\"https://cdds.io/config\">\n"
                           "  <Domain Id=\"any\">\n"
                           "    <General>\n"
                           "      <Interfaces><NetworkInterface name=\"lo\"/></Interfaces>\n"
                           "      <AllowMulticast>false</AllowMulticast>\n"
                           "    </General>\n"
                           "    <Discovery>\n"
                           "      <ParticipantIndex>auto</ParticipantIndex>\n"
                           "      <MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>\n"
                           "      <Peers><Peer address=\"127.0.0.1\"/></Peers>\n"
                           "    </Discovery>\n"
                           "  </Domain>\n"
                           "</CycloneDDS>\n";
  BondlineProcess sim("sim", simArguments({"--rtf", "1", "--dds-config", config.string()}));
  ASSERT_TRUE(sim.waitForLine("bondline sim:", kAnnounceTimeout_s)) << sim.stderrText();
  EXPECT_TRUE(waitForHealth(vehicles_, VehicleHealth::alive, kDiscoveryTimeout_s)) << sim.stderrText();
  sim.sendSignal(SIGTERM);
  EXPECT_TRUE(sim.waitForExit(kExitTimeout_s));
  EXPECT_TRUE(sim.exitedWith(0)) << sim.describeExit();
}

TEST(SimCommandInput, GivenBadFlagsOrABadScenarioThenExitTwoNamingIt) {
  struct Case {
    std::string arguments;
    std::string named;
  };
  const ScratchDirectory directory;
  const std::string bad_scenario = (directory / "bad.yaml").string();
  std::ofstream(bad_scenario) << "scenario:\n  name: broken\nworld:\n  step_s: -1\n";
  const std::string no_interface = (directory / "no_interface.xml").string();
  std::ofstream(no_interface) << "<CycloneDDS><Domain Id=\"any\"><General/></Domain></CycloneDDS>\n";
  const std::string other_domain = (directory / "other_domain.xml").string();
  std::ofstream(other_domain) << "<CycloneDDS><Domain Id=\"7\"><General><Interfaces><NetworkInterface name=\"lo\"/>"
                                 "</Interfaces></General></Domain></CycloneDDS>\n";
  const std::vector<Case> cases{
      {"sim bridge_mission --domain 999", "--domain"},
      {"sim bridge_mission --domain x", "--domain"},
      {"sim bridge_mission --rtf -1", "--rtf"},
      {"sim bridge_mission --duration 0", "--duration"},
      {"sim bridge_mission --speed 3", "--speed"},
      {"sim", "scenario"},
      {"sim no_such_scenario", "no_such_scenario"},
      {"sim " + bad_scenario, "world.step_s"},
      {"sim bridge_mission --dds-config /nonexistent/site.xml", "--dds-config"},
      {"sim bridge_mission --dds-config " + no_interface, "NetworkInterface"},
      {"sim bridge_mission --domain 42 --dds-config " + other_domain, "no <Domain> element for domain 42"},
  };
  for (const Case& c : cases) {
    const CommandResult result = runBondline(c.arguments);
    EXPECT_EQ(result.exit_code, 2) << c.arguments << "\n" << result.output;
    EXPECT_NE(result.output.find(c.named), std::string::npos) << c.arguments << "\n" << result.output;
    EXPECT_EQ(result.output.find("bondline sim:"), std::string::npos) << c.arguments << ": nothing may start";
  }
}

}  // namespace
}  // namespace bondline::testing
