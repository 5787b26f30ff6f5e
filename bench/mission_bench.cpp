// The whole sensor-mount mission, camera included (issue 6's speed goal:
// >= 100x real time on one core): world, both skill agents, perception and the
// orchestrator over DDS on loopback, one process. The cure is the scenario's
// full 300 s unless BONDLINE_BENCH_CURE_S says otherwise.
#include <benchmark/benchmark.h>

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
  for (auto _ : state) {
    const bondline::runner::RunReport report = bondline::runner::runScenario(scenario, bondline::runner::RunOptions{});
    simulated += report.sim_time_s;
    wall += report.wall_time_s;
    completed = completed && report.outcome == "completed";
  }
  state.counters["real_time_factor"] = simulated / wall;
  state.counters["simulated_s"] = simulated / static_cast<double>(state.iterations());
  state.counters["completed"] = completed ? 1.0 : 0.0;
}
BENCHMARK(BM_BridgeMission)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
