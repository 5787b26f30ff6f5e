// What the orchestrator knows of each vehicle (orchestrator/fleet_registry.hpp):
// the latest state and when it came, health as the bus reports it, and which
// mission holds the vehicle.
#include "bondline/orchestrator/fleet_registry.hpp"

#include <gtest/gtest.h>

#include <string>

namespace bondline::orchestrator {
namespace {

VehicleStateMessage stateOf(const std::string& vehicle_id, double agent_time_s, double x) {
  VehicleStateMessage state;
  state.vehicle_id = vehicle_id;
  state.time_s = agent_time_s;
  state.pose.position = Vector3(x, 0.0, 2.0);
  return state;
}

TEST(FleetRegistryTest, GivenNothingHeardThenNoEntryAndEveryVehicleIsFree) {
  const FleetRegistry registry;
  EXPECT_EQ(registry.find("manipulator"), nullptr);
  EXPECT_TRUE(registry.isFree("manipulator"));
  EXPECT_TRUE(registry.entries().empty());
}

TEST(FleetRegistryTest, GivenAStateThenTheVehicleIsAliveWithThatStateAndTheMissionTimeItCameAt) {
  FleetRegistry registry;
  registry.onState(stateOf("manipulator", 3.5, 1.25), 12.0);
  const FleetEntry* entry = registry.find("manipulator");
  ASSERT_NE(entry, nullptr);
  EXPECT_EQ(entry->vehicle_id, "manipulator");
  EXPECT_EQ(entry->health, VehicleHealth::alive);
  ASSERT_TRUE(entry->state.has_value());
  EXPECT_EQ(entry->state->time_s, 3.5);
  EXPECT_EQ(entry->state->pose.position.x(), 1.25);
  EXPECT_EQ(entry->last_heard_s, 12.0);  // the caller's mission time, not the agent's clock
  EXPECT_TRUE(entry->allocated_to.empty());
}

TEST(FleetRegistryTest, GivenALaterStateThenItReplacesTheEarlierOneAndTheTimeHeard) {
  FleetRegistry registry;
  registry.onState(stateOf("sprayer", 1.0, 0.0), 5.0);
  registry.onState(stateOf("sprayer", 1.1, 0.5), 5.1);
  const FleetEntry* entry = registry.find("sprayer");
  ASSERT_NE(entry, nullptr);
  EXPECT_EQ(entry->state->pose.position.x(), 0.5);
  EXPECT_EQ(entry->last_heard_s, 5.1);
  EXPECT_EQ(registry.entries().size(), 1u);
}

TEST(FleetRegistryTest, GivenTheBusReportsALossThenLostAndAStateAloneDoesNotRevive) {
  // Loss comes only from the bus's liveliness, and so does recovery: a state
  // that was already in flight when the liveliness lapsed must not hide it.
  FleetRegistry registry;
  registry.onState(stateOf("manipulator", 1.0, 0.0), 1.0);
  registry.onLost("manipulator");
  EXPECT_EQ(registry.find("manipulator")->health, VehicleHealth::lost);
  registry.onState(stateOf("manipulator", 1.2, 0.0), 1.2);
  EXPECT_EQ(registry.find("manipulator")->health, VehicleHealth::lost);
  EXPECT_EQ(registry.find("manipulator")->last_heard_s, 1.2);
  registry.onAlive("manipulator");
  EXPECT_EQ(registry.find("manipulator")->health, VehicleHealth::alive);
}

TEST(FleetRegistryTest, GivenALossOfAVehicleNeverHeardThenItIsListedLostWithoutAState) {
  FleetRegistry registry;
  registry.onLost("ghost");
  const FleetEntry* entry = registry.find("ghost");
  ASSERT_NE(entry, nullptr);
  EXPECT_EQ(entry->vehicle_id, "ghost");
  EXPECT_EQ(entry->health, VehicleHealth::lost);
  EXPECT_FALSE(entry->state.has_value());
  EXPECT_EQ(entry->last_heard_s, -1.0);
}

TEST(FleetRegistryTest, GivenVehiclesAllocatedThenOnlyTheirMissionsReleaseFreesThem) {
  FleetRegistry registry;
  registry.onState(stateOf("manipulator", 0.0, 0.0), 0.0);
  registry.onState(stateOf("sprayer", 0.0, 0.0), 0.0);
  registry.allocate("manipulator", "mission-1");
  registry.allocate("sprayer", "mission-1");
  EXPECT_FALSE(registry.isFree("manipulator"));
  EXPECT_FALSE(registry.isFree("sprayer"));
  EXPECT_EQ(registry.find("sprayer")->allocated_to, "mission-1");
  registry.release("mission-2");  // not theirs: nothing changes
  EXPECT_FALSE(registry.isFree("manipulator"));
  registry.release("mission-1");
  EXPECT_TRUE(registry.isFree("manipulator"));
  EXPECT_TRUE(registry.isFree("sprayer"));
  EXPECT_TRUE(registry.find("sprayer")->allocated_to.empty());
}

TEST(FleetRegistryTest, GivenTwoMissionsThenReleasingOneLeavesTheOthersVehicleHeld) {
  FleetRegistry registry;
  registry.allocate("manipulator", "mission-1");
  registry.allocate("sprayer", "mission-2");
  registry.release("mission-1");
  EXPECT_TRUE(registry.isFree("manipulator"));
  EXPECT_FALSE(registry.isFree("sprayer"));
  EXPECT_EQ(registry.find("sprayer")->allocated_to, "mission-2");
}

TEST(FleetRegistryTest, GivenSeveralVehiclesThenEntriesListsEachOnceInIdOrder) {
  FleetRegistry registry;
  registry.onState(stateOf("sprayer", 0.0, 0.0), 0.0);
  registry.onState(stateOf("manipulator", 0.0, 0.0), 0.0);
  registry.onAlive("sprayer");
  const std::vector<FleetEntry> entries = registry.entries();
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0].vehicle_id, "manipulator");
  EXPECT_EQ(entries[1].vehicle_id, "sprayer");
}

TEST(FleetRegistryTest, GivenEachHealthThenItsNameIsTheOneTheApiShows) {
  EXPECT_STREQ(vehicleHealthName(VehicleHealth::unknown), "unknown");
  EXPECT_STREQ(vehicleHealthName(VehicleHealth::alive), "alive");
  EXPECT_STREQ(vehicleHealthName(VehicleHealth::lost), "lost");
}

}  // namespace
}  // namespace bondline::orchestrator
