// The far end of the two-process bus tests, a stand-in for an agent process:
//   bus_peer DOMAIN_ID VEHICLE_ID LEASE_S MAX_RUN_S
// Publishes its vehicle's state at 50 Hz; answers every goal with an
// `accepted` and a `succeeded` status and a detection that echo the goal's
// fields; exits cleanly (writers deleted, instances disposed) after answering
// a `land` goal, or after MAX_RUN_S, or when its parent is gone.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "bondline/bus/bus_participant.hpp"
#include "bondline/bus/bus_reader.hpp"
#include "bondline/bus/bus_writer.hpp"
#include "bondline/core/clock.hpp"

namespace {

using namespace bondline;
using namespace bondline::bus;

// The state the peer publishes at step `count`; the tests recompute it.
VehicleStateMessage peerState(const std::string& vehicle_id, int count, double time_s) {
  VehicleStateMessage state;
  state.vehicle_id = vehicle_id;
  state.time_s = time_s;
  state.pose.position = Vector3(0.01 * count, -0.02 * count, 3.0);
  state.pose.orientation = quaternionFromEuler(0.1, -0.2, 0.3);
  state.twist.linear = Vector3(0.5, 0.0, -0.1);
  state.state_of_charge = 0.75;
  state.remaining_flight_time_s = 1200.0;
  state.armed = true;
  return state;
}

int run(const std::uint32_t domain_id, const std::string& vehicle_id, double lease_s, double max_run_s) {
  const pid_t parent = getppid();
  BusDomain domain(domain_id);
  BusParticipant participant(domain, {"bus_peer " + vehicle_id});
  SkillGoalReader goals(participant, {vehicle_id});
  SkillStatusWriter statuses(participant, {lease_s});
  VehicleStateWriter states(participant, {lease_s});
  DetectionWriter detections(participant, {lease_s});
  const SteadyClock clock;
  SkillKind active = SkillKind::none;
  std::uint64_t active_goal = 0;
  for (int count = 0; clock.nowSeconds() < max_run_s && getppid() == parent; ++count) {
    bool land = false;
    for (const SkillGoal& goal : goals.takeAll()) {
      SkillStatus status{vehicle_id, goal.goal_id, goal.kind, SkillState::accepted, 0.0, goal.duration_s,
                         clock.nowSeconds(), SkillFailure::none, ""};
      const Status<BusCode> accepted = statuses.publish(status);
      status.state = SkillState::succeeded;
      status.progress = 1.0;
      status.reason = "echo " + std::string(skillKindName(goal.kind)) + (goal.cancel ? " cancel" : "");
      const Status<BusCode> succeeded = statuses.publish(status);
      DetectionMessage echo{vehicle_id, clock.nowSeconds(), goal.target, goal.normal, goal.force_n,
                            static_cast<int>(goal.goal_id), goal.cancel};
      const Status<BusCode> detected = detections.publish(echo);
      if (!accepted.ok() || !succeeded.ok() || !detected.ok()) {
        std::fprintf(stderr, "bus_peer: publish failed: %s%s%s\n", accepted.message().c_str(),
                     succeeded.message().c_str(), detected.message().c_str());
        return 1;
      }
      active = goal.kind;
      active_goal = goal.goal_id;
      land = land || goal.kind == SkillKind::land;
    }
    if (land) return 0;
    VehicleStateMessage state = peerState(vehicle_id, count, clock.nowSeconds());
    state.active_skill = active;
    state.active_goal_id = active_goal;
    if (const Status<BusCode> result = states.publish(state); !result.ok()) {
      std::fprintf(stderr, "bus_peer: %s\n", result.message().c_str());
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: bus_peer DOMAIN_ID VEHICLE_ID LEASE_S MAX_RUN_S\n");
    return 2;
  }
  try {
    return run(static_cast<std::uint32_t>(std::stoul(argv[1])), argv[2], std::stod(argv[3]), std::stod(argv[4]));
  } catch (const std::exception& error) {
    std::fprintf(stderr, "bus_peer: %s\n", error.what());
    return 1;
  }
}
