// The start-up gate: health and submissions wait for the fleet, reads do not.
#include "bondline/service/fleet_gate.hpp"

#include <gmock/gmock.h>

#include "bondline/api/http_client.hpp"
#include "bondline/api/http_server.hpp"
#include "support/fake_mission_service.hpp"

namespace bondline::testing {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

std::vector<orchestrator::FleetEntry> fleetWith(
    const std::vector<std::pair<std::string, orchestrator::VehicleHealth>>& vehicles) {
  std::vector<orchestrator::FleetEntry> fleet;
  for (const auto& [id, health] : vehicles) {
    orchestrator::FleetEntry entry;
    entry.vehicle_id = id;
    entry.health = health;
    VehicleStateMessage state;
    state.vehicle_id = id;
    state.time_s = 1.0;
    entry.state = state;
    fleet.push_back(entry);
  }
  return fleet;
}

constexpr auto kAlive = orchestrator::VehicleHealth::alive;
constexpr auto kLost = orchestrator::VehicleHealth::lost;

json request() {
  return {{"site", "pier-wall"}, {"force_n", 5.0}, {"cure_s", 20.0}, {"worklife_s", 300.0}, {"sensor", "strain"}};
}

TEST(FleetGateTest, GivenTheFleetHasNotReportedThenHealthAndSubmitAre503AndNothingChanges) {
  FakeMissionService inner;
  service::FleetGate gate(inner);
  EXPECT_FALSE(gate.update({"sprayer", "manipulator"}, fleetWith({{"sprayer", kAlive}}), 2));
  const api::ServiceReply health = gate.health();
  EXPECT_EQ(health.status, api::ServiceStatus::unavailable);
  EXPECT_THAT(health.message, HasSubstr("manipulator (not heard from)"));
  const api::ServiceReply submitted = gate.submit(request());
  EXPECT_EQ(submitted.status, api::ServiceStatus::unavailable);
  EXPECT_THAT(submitted.message, HasSubstr("the fleet is not connected yet"));
  EXPECT_EQ(inner.mutations(), 0);
  EXPECT_EQ(gate.list("").status, api::ServiceStatus::ok) << "reads pass while starting";
}

TEST(FleetGateTest, GivenTheGateIsClosedThenTheStartup503sOverHttpCarryRetryAfter) {
  FakeMissionService inner;
  service::FleetGate gate(inner);
  EXPECT_FALSE(gate.update({"sprayer", "manipulator"}, {}, 0));
  api::ServerOptions options;
  options.port = 0;
  auto started = api::HttpServer::start(gate, options);
  ASSERT_TRUE(started) << started.message();
  api::ClientOptions client_options;
  client_options.port = started.value()->port();
  client_options.timeout = std::chrono::milliseconds(3000);
  const api::HttpClient client(client_options);
  for (const auto& [method, body] : {std::pair{"GET /v1/health", std::string()}, {"POST /v1/missions", request().dump()}}) {
    const std::string text(method);
    const api::ClientResponse answer = client.request(text.substr(0, text.find(' ')), text.substr(text.find(' ') + 1), body);
    EXPECT_EQ(answer.status, 503) << method;
    EXPECT_EQ(answer.header("Retry-After"), "2") << method << ": when to come back";
  }
  EXPECT_EQ(inner.mutations(), 0);
  started.value()->stop();
}

TEST(FleetGateTest, GivenALostOrSilentVehicleThenTheGateStaysClosedAndSaysWhy) {
  FakeMissionService inner;
  service::FleetGate gate(inner);
  std::vector<orchestrator::FleetEntry> fleet = fleetWith({{"sprayer", kLost}, {"manipulator", kAlive}});
  fleet[1].state.reset();
  EXPECT_FALSE(gate.update({"sprayer", "manipulator"}, fleet, 2));
  EXPECT_THAT(gate.waitingFor(), HasSubstr("sprayer (lost)"));
  EXPECT_THAT(gate.waitingFor(), HasSubstr("manipulator (no state yet)"));
}

TEST(FleetGateTest, GivenEveryVehicleAliveThenTheGateOpensForGood) {
  FakeMissionService inner;
  service::FleetGate gate(inner);
  const std::vector<orchestrator::FleetEntry> all_alive = fleetWith({{"sprayer", kAlive}, {"manipulator", kAlive}});
  EXPECT_FALSE(gate.update({"sprayer", "manipulator"}, all_alive, 1));
  EXPECT_THAT(gate.waitingFor(), HasSubstr("1 of 2 goal readers matched"));
  EXPECT_TRUE(gate.update({"sprayer", "manipulator"}, all_alive, 2));
  EXPECT_TRUE(gate.isOpen());
  EXPECT_EQ(gate.health().status, api::ServiceStatus::ok);
  EXPECT_EQ(gate.submit(request()).status, api::ServiceStatus::created);
  EXPECT_TRUE(gate.update({"sprayer", "manipulator"}, fleetWith({}), 0)) << "a later loss is the fleet's health, not the gate's";
}

TEST(FleetGateTest, GivenNoExpectedVehicleThenTheGateNeverOpensByItself) {
  FakeMissionService inner;
  service::FleetGate gate(inner);
  EXPECT_FALSE(gate.update({}, fleetWith({{"sprayer", kAlive}}), 0));
  EXPECT_THAT(gate.waitingFor(), HasSubstr("names no vehicle"));
}

}  // namespace
}  // namespace bondline::testing
