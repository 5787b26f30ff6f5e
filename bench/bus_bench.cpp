// Costs of the bus (issue 6), on the pinned loopback configuration:
//  - goal -> status round trip, orchestrator and agent as two participants in
//    one process (Cyclone delivers inside the process, no socket), and with the
//    agent in a second process (this executable, started with --bus-peer), so
//    both messages cross the loopback interface;
//  - vehicle state throughput: publish and take in one process, and a peer
//    streaming states flat out to this process.
// Domain 230 by default (tests use 100..229); --bus-domain=N to change it.
#include <benchmark/benchmark.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "bondline/bus/bus_participant.hpp"
#include "bondline/bus/bus_reader.hpp"
#include "bondline/bus/bus_writer.hpp"

extern char** environ;

namespace {

using namespace bondline;
using namespace bondline::bus;
using namespace std::chrono_literals;

constexpr int kStreamVehicles = 8;
constexpr int kStreamLength = 2000;  // states per streaming iteration

std::uint32_t domain_id = 230;
std::string executable;

SkillGoal goalFor(std::uint64_t id, SkillKind kind = SkillKind::go_to) {
  SkillGoal goal;
  goal.vehicle_id = "manipulator";
  goal.goal_id = id;
  goal.kind = kind;
  goal.target = Vector3(6.0, 0.5, 4.0);
  goal.force_n = 5.0;
  return goal;
}

VehicleStateMessage stateFor(int index) {
  VehicleStateMessage state;
  state.vehicle_id = "vehicle_" + std::to_string(index % kStreamVehicles);
  state.time_s = 0.02 * index;
  state.pose.position = Vector3(0.001 * index, 0.0, 3.0);
  return state;
}

// The agent side of the two-process benchmarks. A go_to goal is answered with
// a succeeded status at once; a hover goal with `duration_s` = n makes it
// publish n states as fast as it can, then answer. It ends on a land goal or
// when its parent is gone.
int runPeer() {
  const pid_t parent = getppid();
  BusDomain domain(domain_id);
  BusParticipant participant(domain, {"bus_bench peer"});
  SkillGoalReader goals(participant);
  SkillStatusWriter statuses(participant);
  VehicleStateWriter states(participant);
  while (getppid() == parent) {
    if (!goals.waitForData(200ms)) continue;
    for (const SkillGoal& goal : goals.takeAll()) {
      if (goal.kind == SkillKind::land) return 0;
      if (goal.kind == SkillKind::hover) {
        for (int index = 0; index < static_cast<int>(goal.duration_s); ++index) (void)states.publish(stateFor(index));
      }
      (void)statuses.publish({goal.vehicle_id, goal.goal_id, goal.kind, SkillState::succeeded, 1.0, 0.0, 0.0, SkillFailure::none, ""});
    }
  }
  return 0;
}

struct Bench {
  Bench() : domain(domain_id), orchestrator(domain, {"bench orchestrator"}), agent(domain, {"bench agent"}) {}

  BusDomain domain;
  BusParticipant orchestrator;
  BusParticipant agent;
  pid_t peer = -1;
};
std::unique_ptr<Bench> bench;

Bench& world() {
  if (!bench) bench = std::make_unique<Bench>();
  return *bench;
}

template <typename Predicate>
bool waitUntil(Predicate done, std::chrono::milliseconds timeout = 5000ms) {
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start < timeout) {
    if (done()) return true;
    std::this_thread::sleep_for(1ms);
  }
  return false;
}

// Takes statuses until one for `goal_id` arrived (or 1 s passed).
bool awaitStatus(SkillStatusReader& reader, std::uint64_t goal_id) {
  for (int attempt = 0; attempt < 1000; ++attempt) {
    for (const SkillStatus& status : reader.takeAll()) {
      if (status.goal_id == goal_id) return true;
    }
    reader.waitForData(1ms);
  }
  return false;
}

void BM_GoalToStatusRoundTripInProcess(benchmark::State& state) {
  Bench& b = world();
  SkillGoalWriter goals(b.orchestrator);
  SkillStatusReader statuses(b.orchestrator);
  SkillGoalReader agent_goals(b.agent);
  SkillStatusWriter agent_statuses(b.agent);
  if (!waitUntil([&] { return goals.matchedReaderCount() > 0 && agent_statuses.matchedReaderCount() > 0; })) {
    state.SkipWithError("no match");
    return;
  }
  std::uint64_t id = 1000000;
  for (auto _ : state) {
    ++id;
    (void)goals.publish(goalFor(id));
    std::vector<SkillGoal> received;
    while (received.empty()) {
      agent_goals.waitForData(100ms);
      received = agent_goals.takeAll();
    }
    (void)agent_statuses.publish({"manipulator", received.back().goal_id, SkillKind::go_to, SkillState::succeeded,
                                  1.0, 0.0, 0.0, SkillFailure::none, ""});
    if (!awaitStatus(statuses, id)) {
      state.SkipWithError("status lost");
      return;
    }
  }
}
BENCHMARK(BM_GoalToStatusRoundTripInProcess)->Unit(benchmark::kMicrosecond)->MinTime(2.0)->UseRealTime();

bool startPeer(SkillGoalWriter& goals) {
  Bench& b = world();
  if (b.peer < 0) {
    const std::string domain_argument = "--bus-domain=" + std::to_string(domain_id);
    std::string peer_flag = "--bus-peer";
    std::vector<char*> argv{executable.data(), const_cast<char*>(domain_argument.c_str()), peer_flag.data(), nullptr};
    if (posix_spawn(&b.peer, executable.c_str(), nullptr, nullptr, argv.data(), environ) != 0) return false;
  }
  return waitUntil([&] { return goals.matchedReaderCount() > 0; }, 10000ms);
}

void BM_GoalToStatusRoundTripTwoProcesses(benchmark::State& state) {
  Bench& b = world();
  SkillGoalWriter goals(b.orchestrator);
  SkillStatusReader statuses(b.orchestrator);
  if (!startPeer(goals) || !waitUntil([&] { return statuses.matchedWriterCount() > 0; })) {
    state.SkipWithError("peer did not come up");
    return;
  }
  std::uint64_t id = 2000000;
  for (auto _ : state) {
    (void)goals.publish(goalFor(++id));
    if (!awaitStatus(statuses, id)) {
      state.SkipWithError("status lost");
      return;
    }
  }
}
BENCHMARK(BM_GoalToStatusRoundTripTwoProcesses)->Unit(benchmark::kMicrosecond)->MinTime(2.0)->UseRealTime();

void BM_StatePublishAndTakeInProcess(benchmark::State& state) {
  Bench& b = world();
  VehicleStateWriter writer(b.agent);
  VehicleStateReader reader(b.orchestrator);
  if (!waitUntil([&] { return writer.matchedReaderCount() > 0; })) {
    state.SkipWithError("no match");
    return;
  }
  std::int64_t published = 0;
  std::int64_t received = 0;
  for (auto _ : state) {
    (void)writer.publish(stateFor(static_cast<int>(published++)));
    if (published % kStreamVehicles == 0) received += static_cast<std::int64_t>(reader.takeAll().size());
  }
  state.SetItemsProcessed(published);
  state.counters["delivered_fraction"] = static_cast<double>(received) / static_cast<double>(published);
}
BENCHMARK(BM_StatePublishAndTakeInProcess)->MinTime(2.0)->UseRealTime();

void BM_StateStreamFromPeerProcess(benchmark::State& state) {
  Bench& b = world();
  SkillGoalWriter goals(b.orchestrator);
  SkillStatusReader statuses(b.orchestrator);
  VehicleStateReader states(b.orchestrator);
  if (!startPeer(goals) || !waitUntil([&] { return states.matchedWriterCount() > 0; })) {
    state.SkipWithError("peer did not come up");
    return;
  }
  std::uint64_t id = 3000000;
  std::int64_t received = 0;
  for (auto _ : state) {
    SkillGoal stream = goalFor(++id, SkillKind::hover);
    stream.duration_s = kStreamLength;
    (void)goals.publish(stream);
    bool done = false;
    for (int attempt = 0; attempt < 5000 && !done; ++attempt) {
      states.waitForData(1ms);
      received += static_cast<std::int64_t>(states.takeAll().size());
      for (const SkillStatus& status : statuses.takeAll()) done = done || status.goal_id == id;
    }
    received += static_cast<std::int64_t>(states.takeAll().size());
    if (!done) {
      state.SkipWithError("stream did not finish");
      return;
    }
  }
  const auto published = static_cast<std::int64_t>(state.iterations()) * kStreamLength;
  state.SetItemsProcessed(published);
  state.counters["received_per_s"] = benchmark::Counter(static_cast<double>(received), benchmark::Counter::kIsRate);
  state.counters["delivered_fraction"] = static_cast<double>(received) / static_cast<double>(published);
}
BENCHMARK(BM_StateStreamFromPeerProcess)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

void stopPeer() {
  if (!bench || bench->peer < 0) return;
  {
    SkillGoalWriter goals(bench->orchestrator);
    waitUntil([&] { return goals.matchedReaderCount() > 0; }, 2000ms);
    (void)goals.publish(goalFor(1, SkillKind::land));
    int status = 0;
    if (!waitUntil([&] { return waitpid(bench->peer, &status, WNOHANG) == bench->peer; }, 3000ms)) {
      kill(bench->peer, SIGKILL);
      waitpid(bench->peer, &status, 0);
    }
  }
  bench->peer = -1;
}

}  // namespace

int main(int argc, char** argv) {
  executable = argv[0];
  bool peer = false;
  std::vector<char*> remaining;
  for (int index = 0; index < argc; ++index) {
    if (std::strncmp(argv[index], "--bus-domain=", 13) == 0) {
      domain_id = static_cast<std::uint32_t>(std::stoul(argv[index] + 13));
    } else if (std::strcmp(argv[index], "--bus-peer") == 0) {
      peer = true;
    } else {
      remaining.push_back(argv[index]);
    }
  }
  if (peer) return runPeer();
  int remaining_count = static_cast<int>(remaining.size());
  benchmark::Initialize(&remaining_count, remaining.data());
  benchmark::RunSpecifiedBenchmarks();
  stopPeer();
  bench.reset();  // before static destruction: DDS entities go while DDS is up
  benchmark::Shutdown();
  return 0;
}
