// The whole sensor-mount mission, camera included (issue 6's speed goal:
// >= 100x real time on one core): world, both skill agents, perception and the
// orchestrator over DDS on loopback, one process. The cure is the scenario's
// full 300 s unless BONDLINE_BENCH_CURE_S says otherwise. Also reports the
// agents' control tick wall time (issue 13's goal over the whole mission:
// p99 <= 200 us, max <= 5 ms), the worst vehicle's, the worst iteration's.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <string>

#include "bondline/scenario/scenario_parameters.hpp"
#include "bondline/runner/scenario_run.hpp"

namespace {

void BM_BridgeMission(benchmark::State& state) {
  bondline::ScenarioParameters scenario =
      bondline::loadScenarioFile(std::string(BONDLINE_SOURCE_DIR) + "/configs/scenarios/bridge_mission.yaml");
  if (const char* cure = std::getenv("BONDLINE_BENCH_CURE_S")) {
    scenario.world.bond.cure_s = std::atof(cure);
    for (auto& scheduled : scenario.missions) scheduled.mission.cure_s = std::atof(cure);
  }
  double simulated = 0.0;
  double wall = 0.0;
  bool completed = true;
  double tick_p50_us = 0.0;
  double tick_p99_us = 0.0;
  double tick_max_us = 0.0;
  for (auto _ : state) {
    const bondline::runner::RunReport report = bondline::runner::runScenario(scenario, bondline::runner::RunOptions{});
    simulated += report.sim_time_s;
    wall += report.wall_time_s;
    completed = completed && report.outcome == "completed";
    // A failed mission's real-time factor is not the mission's: no figures then.
    if (report.outcome != "completed") {
      state.SkipWithError(("mission " + report.outcome + ": " + report.reason).c_str());
      break;
    }
    for (const auto& vehicle : report.vehicles) {
      tick_p50_us = std::max(tick_p50_us, vehicle.agent_tick_wall_us.p50_us);
      tick_p99_us = std::max(tick_p99_us, vehicle.agent_tick_wall_us.p99_us);
      tick_max_us = std::max(tick_max_us, vehicle.agent_tick_wall_us.max_us);
    }
  }
  if (!completed) return;
  state.counters["agent_tick_p50_us"] = tick_p50_us;
  state.counters["agent_tick_p99_us"] = tick_p99_us;
  state.counters["agent_tick_max_us"] = tick_max_us;
  state.counters["real_time_factor"] = simulated / wall;
  state.counters["simulated_s"] = simulated / static_cast<double>(state.iterations());
}
BENCHMARK(BM_BridgeMission)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
