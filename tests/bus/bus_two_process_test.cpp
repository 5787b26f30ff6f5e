// The bus across two processes on loopback: this test is the orchestrator,
// tests/bus/bus_peer.cpp (a child process) the agent. Round trip of goals,
// statuses, detections and states; loss of the peer detected through DDS
// liveliness when it is killed, and a clean exit reported as such.
#include <gtest/gtest.h>

#include <cstdio>
#include <optional>
#include <string>
#include <thread>

#include "bondline/bus/bus_participant.hpp"
#include "bondline/bus/bus_reader.hpp"
#include "bondline/bus/bus_writer.hpp"
#include "bondline/bus/vehicle_health_monitor.hpp"
#include "bus/bus_test_support.hpp"

namespace {

using namespace bondline;
using namespace bondline::bus;
using bondline::bus::testing::PeerProcess;
using bondline::bus::testing::pollUntil;
using bondline::bus::testing::secondsSince;
using bondline::bus::testing::SteadyTime;
using bondline::bus::testing::testDomainId;

constexpr double kStartTimeout_s = 10.0;  // process start plus discovery
constexpr double kReplyTimeout_s = 5.0;
constexpr double kLossBound_s = 3.0;  // issue 6: the orchestrator knows within 3 s
constexpr const char* kPeerRunLimit_s = "20";

class BusTwoProcessTest : public ::testing::Test {
 protected:
  // Updates the monitor on the test's steady clock until `vehicle` is in
  // `health`; the seconds it took, or nothing within `timeout_s`.
  std::optional<double> waitForHealth(const std::string& vehicle, VehicleHealth health, double timeout_s) {
    const auto start = SteadyTime::now();
    const bool reached = pollUntil(
        [&] {
          EXPECT_TRUE(monitor_.update(secondsSince(start)).ok());
          const auto record = monitor_.record(vehicle);
          return record && record->health == health;
        },
        timeout_s, std::chrono::milliseconds(5));
    if (!reached) return std::nullopt;
    return secondsSince(start);
  }

  BusDomain domain_{testDomainId()};
  BusParticipant orchestrator_{domain_, {"orchestrator"}};
  VehicleHealthMonitor monitor_{orchestrator_};
};

SkillGoal goalNumber(std::uint64_t id, const std::string& vehicle) {
  SkillGoal goal;
  goal.vehicle_id = vehicle;
  goal.goal_id = id;
  goal.kind = static_cast<SkillKind>(1 + id % 9);  // take_off .. detach
  goal.target = Vector3(0.5 * id, -0.25 * id, 1.0 + id);
  goal.normal = Vector3(-0.6, 0.0, 0.8);
  goal.force_n = 0.5 * id;
  goal.duration_s = 10.0 * id;
  return goal;
}

TEST_F(BusTwoProcessTest, GivenAPeerProcessThenGoalsStatusesDetectionsAndStatesMakeTheRoundTrip) {
  SkillGoalWriter goals(orchestrator_);
  SkillStatusReader statuses(orchestrator_);
  DetectionReader detections(orchestrator_);
  const std::string vehicle = "peer_manipulator";
  // Goal 1 is written before the peer exists: transient-local hands it over on discovery.
  ASSERT_TRUE(goals.publish(goalNumber(1, vehicle)).ok());
  PeerProcess peer({std::to_string(domain_.id()), vehicle, "1.0", kPeerRunLimit_s});
  const std::optional<double> alive_after = waitForHealth(vehicle, VehicleHealth::alive, kStartTimeout_s);
  ASSERT_TRUE(alive_after) << "no state from the peer within " << kStartTimeout_s << " s";
  std::printf("peer alive (first state) after %.3f s\n", *alive_after);

  constexpr std::uint64_t kGoals = 5;
  for (std::uint64_t id = 1; id <= kGoals; ++id) {
    const SkillGoal goal = goalNumber(id, vehicle);
    if (id > 1) {
      ASSERT_TRUE(goals.publish(goal).ok());
    }
    std::vector<SkillStatus> replies;
    std::optional<DetectionMessage> echo;
    const auto sent = SteadyTime::now();
    ASSERT_TRUE(pollUntil(
        [&] {
          for (SkillStatus& status : statuses.takeAll()) {
            if (status.goal_id == id) replies.push_back(status);
          }
          for (DetectionMessage& detection : detections.takeAll()) {
            if (detection.track_id == static_cast<int>(id)) echo = detection;
          }
          return replies.size() >= 2 && echo.has_value();
        },
        kReplyTimeout_s))
        << "goal " << id << ": " << replies.size() << " statuses, echo " << echo.has_value();
    if (id == 2) std::printf("goal -> status + detection across processes: %.2f ms\n", 1e3 * secondsSince(sent));
    EXPECT_EQ(replies[0].state, SkillState::accepted);
    EXPECT_EQ(replies[1].state, SkillState::succeeded);
    for (const SkillStatus& status : replies) {
      EXPECT_EQ(status.vehicle_id, vehicle);
      EXPECT_EQ(status.kind, goal.kind);
      EXPECT_EQ(status.remaining_s, goal.duration_s);
    }
    EXPECT_EQ(replies[1].reason, std::string("echo ") + skillKindName(goal.kind));
    EXPECT_EQ(echo->position, goal.target);
    EXPECT_EQ(echo->normal, goal.normal);
    EXPECT_EQ(echo->radius_m, goal.force_n);
  }
  ASSERT_TRUE(monitor_.update(0.0).ok());
  const auto record = monitor_.record(vehicle);
  ASSERT_TRUE(record && record->last_state);
  const VehicleStateMessage& state = *record->last_state;
  EXPECT_EQ(state.active_goal_id, kGoals) << "the peer's state reports the goal it works on";
  EXPECT_EQ(state.pose.position.z(), 3.0);
  EXPECT_EQ(state.pose.orientation.coeffs(), quaternionFromEuler(0.1, -0.2, 0.3).coeffs());
  EXPECT_EQ(state.state_of_charge, 0.75);
  EXPECT_TRUE(state.armed);

  SkillGoal land = goalNumber(kGoals + 1, vehicle);
  land.kind = SkillKind::land;
  ASSERT_TRUE(goals.publish(land).ok());
  ASSERT_TRUE(peer.waitForExit(kReplyTimeout_s));
  EXPECT_TRUE(peer.exitedCleanly());
}

TEST_F(BusTwoProcessTest, GivenThePeerKilledThenTheMonitorReportsItLostWithinThreeSeconds) {
  const std::string vehicle = "peer_sprayer";
  VehicleStateReader states(orchestrator_);
  PeerProcess peer({std::to_string(domain_.id()), vehicle, "1.0", kPeerRunLimit_s});
  ASSERT_TRUE(waitForHealth(vehicle, VehicleHealth::alive, kStartTimeout_s)) << "the peer never came up";
  // Mid-stream: the peer publishes at 50 Hz right up to the kill.
  std::size_t streamed = 0;
  pollUntil([&] { return (streamed += states.takeAll().size()) >= 15; }, kReplyTimeout_s);
  EXPECT_GE(streamed, 15u);
  peer.killHard();
  const std::optional<double> detected_after = waitForHealth(vehicle, VehicleHealth::lost, 2.0 * kLossBound_s);
  ASSERT_TRUE(peer.waitForExit(1.0));
  EXPECT_TRUE(peer.killedBy(SIGKILL));
  ASSERT_TRUE(detected_after) << "not reported lost within " << 2.0 * kLossBound_s << " s";
  std::printf("SIGKILL -> vehicle lost after %.3f s (lease 1.0 s)\n", *detected_after);
  EXPECT_LT(*detected_after, kLossBound_s);
  EXPECT_FALSE(monitor_.isAlive(vehicle));
}

TEST_F(BusTwoProcessTest, GivenAShorterLeaseThenLossIsDetectedSooner) {
  const std::string vehicle = "peer_short_lease";
  PeerProcess peer({std::to_string(domain_.id()), vehicle, "0.3", kPeerRunLimit_s});
  ASSERT_TRUE(waitForHealth(vehicle, VehicleHealth::alive, kStartTimeout_s));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  peer.killHard();
  const std::optional<double> detected_after = waitForHealth(vehicle, VehicleHealth::lost, 2.0 * kLossBound_s);
  ASSERT_TRUE(detected_after);
  std::printf("SIGKILL -> vehicle lost after %.3f s (lease 0.3 s)\n", *detected_after);
  EXPECT_LT(*detected_after, 1.0);
}

TEST_F(BusTwoProcessTest, GivenThePeerExitingCleanlyThenTheMonitorReportsItDeparted) {
  const std::string vehicle = "peer_clean_exit";
  SkillGoalWriter goals(orchestrator_);
  PeerProcess peer({std::to_string(domain_.id()), vehicle, "1.0", kPeerRunLimit_s});
  ASSERT_TRUE(waitForHealth(vehicle, VehicleHealth::alive, kStartTimeout_s));
  SkillGoal land = goalNumber(1, vehicle);
  land.kind = SkillKind::land;
  ASSERT_TRUE(goals.publish(land).ok());
  const std::optional<double> departed_after = waitForHealth(vehicle, VehicleHealth::departed, kReplyTimeout_s);
  ASSERT_TRUE(peer.waitForExit(kReplyTimeout_s));
  EXPECT_TRUE(peer.exitedCleanly());
  ASSERT_TRUE(departed_after) << "a clean exit was not reported as departed";
  std::printf("land goal -> vehicle departed after %.3f s\n", *departed_after);
  EXPECT_LT(*departed_after, kLossBound_s);
}

}  // namespace
