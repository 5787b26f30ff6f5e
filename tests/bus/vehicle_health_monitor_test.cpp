// VehicleHealthMonitor in one process: alive on the first state, departed when
// the state writer is deleted (a clean exit), alive again when it returns.
// Loss by lease expiry needs a process to die: bus_two_process_test.cpp.
#include <gtest/gtest.h>

#include <limits>
#include <memory>

#include "bondline/bus/bus_participant.hpp"
#include "bondline/bus/bus_writer.hpp"
#include "bondline/bus/vehicle_health_monitor.hpp"
#include "bus/bus_test_support.hpp"

namespace {

using namespace bondline;
using namespace bondline::bus;
using bondline::bus::testing::pollUntil;
using bondline::bus::testing::testDomainId;

constexpr double kTimeout_s = 5.0;

class VehicleHealthMonitorTest : public ::testing::Test {
 protected:
  VehicleStateMessage state(const std::string& vehicle_id, double time_s) {
    VehicleStateMessage message;
    message.vehicle_id = vehicle_id;
    message.time_s = time_s;
    message.pose.position = Vector3(time_s, 0.0, 2.0);
    return message;
  }

  // `writer` publishes `published` (best-effort, so repeatedly) until the
  // monitor saw `watched` in `health`; the fake time advances 10 ms per poll.
  bool publishUntil(VehicleStateWriter& writer, const std::string& published, const std::string& watched,
                    VehicleHealth health) {
    return pollUntil(
        [&] {
          now_s_ += 0.01;
          EXPECT_TRUE(writer.publish(state(published, now_s_)).ok());
          const Result<HealthUpdate, BusCode> update = monitor_.update(now_s_);
          EXPECT_EQ(update.code(), BusCode::ok);
          for (const VehicleHealthChange& change : update.value().changes) changes_.push_back(change);
          const auto record = monitor_.record(watched);
          return record && record->health == health;
        },
        kTimeout_s, std::chrono::milliseconds(10));
  }

  BusDomain domain_{testDomainId()};
  BusParticipant orchestrator_{domain_, {"orchestrator"}};
  BusParticipant agent_{domain_, {"agent"}};
  VehicleHealthMonitor monitor_{orchestrator_};
  double now_s_ = 100.0;
  std::vector<VehicleHealthChange> changes_;
};

TEST_F(VehicleHealthMonitorTest, GivenNoStateYetThenTheVehicleIsUnknown) {
  EXPECT_FALSE(monitor_.record("sprayer").has_value());
  EXPECT_FALSE(monitor_.isAlive("sprayer"));
  EXPECT_TRUE(monitor_.records().empty());
}

TEST_F(VehicleHealthMonitorTest, GivenAStateThenAliveWithItsLatestStateAndTheCallersTime) {
  VehicleStateWriter writer(agent_);
  ASSERT_TRUE(publishUntil(writer, "sprayer", "sprayer", VehicleHealth::alive));
  const auto record = monitor_.record("sprayer");
  ASSERT_TRUE(record.has_value());
  EXPECT_TRUE(monitor_.isAlive("sprayer"));
  ASSERT_TRUE(record->last_state.has_value());
  EXPECT_EQ(record->last_state->vehicle_id, "sprayer");
  EXPECT_GT(record->last_state->time_s, 100.0);
  EXPECT_EQ(record->last_state_received_s, now_s_);
  ASSERT_FALSE(changes_.empty());
  EXPECT_EQ(changes_.front().vehicle_id, "sprayer");
  EXPECT_EQ(changes_.front().health, VehicleHealth::alive);
  EXPECT_EQ(changes_.front().time_s, record->since_s);
}

TEST_F(VehicleHealthMonitorTest, GivenTheWriterDeletedThenDepartedAndAliveAgainWhenItReturns) {
  auto sprayer = std::make_unique<VehicleStateWriter>(agent_);
  VehicleStateWriter manipulator(agent_);
  ASSERT_TRUE(publishUntil(*sprayer, "sprayer", "sprayer", VehicleHealth::alive));
  ASSERT_TRUE(publishUntil(manipulator, "manipulator", "manipulator", VehicleHealth::alive));
  sprayer.reset();
  const double deleted_at_s = now_s_;
  ASSERT_TRUE(publishUntil(manipulator, "manipulator", "sprayer", VehicleHealth::departed));
  EXPECT_GE(monitor_.record("sprayer")->since_s, deleted_at_s);
  EXPECT_TRUE(monitor_.record("sprayer")->last_state.has_value()) << "the last state is kept";
  EXPECT_TRUE(monitor_.isAlive("manipulator")) << "one vehicle's exit is not the other's";
  sprayer = std::make_unique<VehicleStateWriter>(agent_);
  ASSERT_TRUE(publishUntil(*sprayer, "sprayer", "sprayer", VehicleHealth::alive));
  std::vector<VehicleHealth> sprayer_history;
  for (const VehicleHealthChange& change : changes_) {
    if (change.vehicle_id == "sprayer") sprayer_history.push_back(change.health);
  }
  EXPECT_EQ(sprayer_history,
            (std::vector<VehicleHealth>{VehicleHealth::alive, VehicleHealth::departed, VehicleHealth::alive}));
  const std::vector<VehicleHealthRecord> records = monitor_.records();
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].vehicle_id, "manipulator");
  EXPECT_EQ(records[1].vehicle_id, "sprayer");
}

TEST_F(VehicleHealthMonitorTest, GivenANonFiniteTimeThenRejectedAndNothingTaken) {
  VehicleStateWriter writer(agent_);
  ASSERT_TRUE(pollUntil([&] { return writer.matchedReaderCount() > 0; }, kTimeout_s));
  ASSERT_TRUE(writer.publish(state("sprayer", 1.0)).ok());
  ASSERT_TRUE(monitor_.waitForData(std::chrono::seconds(5)));
  const Result<HealthUpdate, BusCode> rejected = monitor_.update(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(rejected.code(), BusCode::invalid_time);
  EXPECT_TRUE(rejected.value().changes.empty());
  EXPECT_FALSE(monitor_.record("sprayer").has_value());
  const Result<HealthUpdate, BusCode> accepted = monitor_.update(5.0);
  ASSERT_EQ(accepted.value().changes.size(), 1u) << "the sample waited for a valid update";
  EXPECT_EQ(accepted.value().changes[0].time_s, 5.0);
}

}  // namespace
