// Costs of the foundation: one world step with both vehicles flying, one
// control-stack step, and the real-time factor of the embedded fly scenario.
#include <benchmark/benchmark.h>

#include <cmath>

#include "bondline/agents/control/flight_control_stack.hpp"
#include "bondline/runner/scenario_run.hpp"
#include "bondline/runner/simulated_fleet.hpp"
#include "bondline/sim/world.hpp"
#include "embedded_configs.hpp"

namespace {

bondline::ScenarioParameters flyScenario() {
  return bondline::loadScenarioText(bondline::embedded::embeddedFile("fly"), "embedded:fly");
}

// Both vehicles airborne on their routes: each iteration is one second of
// simulation (1000 world steps plus both agents and their scripted goal
// sequences), from t = 6 s to t = 16 s.
void BM_SimulatedSecondBothVehiclesFlying(benchmark::State& state) {
  const bondline::ScenarioParameters scenario = flyScenario();
  bondline::runner::SimulatedFleet fleet(scenario, bondline::runner::ScriptedAgents{});
  bondline::sim::World& world = fleet.world();
  const auto advance = [&](int steps) {
    for (int i = 0; i < steps; ++i) fleet.step();
  };
  advance(6000);  // both have taken off
  for (auto _ : state) {
    advance(1000);
    benchmark::DoNotOptimize(world.vehicle(0).truth().pose.position.x());
  }
  state.counters["world_steps_per_s"] = benchmark::Counter(1000.0 * static_cast<double>(state.iterations()),
                                                           benchmark::Counter::kIsRate);
  state.counters["collisions"] = world.vehicle(0).truth().collisions + world.vehicle(1).truth().collisions;
}
BENCHMARK(BM_SimulatedSecondBothVehiclesFlying)->Unit(benchmark::kMillisecond)->Iterations(10);

void BM_ControlStackStep(benchmark::State& state) {
  const bondline::ScenarioParameters scenario = flyScenario();
  const auto& setup = scenario.vehicles.front();
  bondline::control::FlightControlStack stack(setup.vehicle, setup.controller, scenario.world.gravity);
  stack.arm();
  bondline::control::FlightSetpoint setpoint;
  // Holding hover on the setpoint: with a frozen estimate any error would wind
  // the integrators up until the allocator saturates, and the benchmark would
  // measure its saturation search instead of the nominal path.
  setpoint.translation.position = bondline::Vector3(0.0, 0.0, 2.0);
  if (!stack.setFlightSetpoint(setpoint)) state.SkipWithError("the hover setpoint was rejected");
  bondline::control::VehicleEstimate estimate;
  estimate.valid = true;
  estimate.pose.position = bondline::Vector3(0.0, 0.0, 2.0);
  double time = 0.0;
  for (auto _ : state) {
    // Every call at the physics rate, so the slower loops run on their share of calls.
    time += 0.001;
    benchmark::DoNotOptimize(stack.update(time, estimate).rotor_speeds.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ControlStackStep);

void BM_FlyScenarioRealTimeFactor(benchmark::State& state) {
  const bondline::ScenarioParameters scenario = flyScenario();
  double simulated = 0.0;
  double wall = 0.0;
  for (auto _ : state) {
    const bondline::runner::RunReport report = bondline::runner::runScenario(scenario, {});
    if (report.outcome != "completed") state.SkipWithError(report.reason.c_str());
    simulated += report.sim_time_s;
    wall += report.wall_time_s;
  }
  state.counters["real_time_factor"] = simulated / wall;
  state.counters["sim_s_per_run"] = simulated / static_cast<double>(state.iterations());
}
BENCHMARK(BM_FlyScenarioRealTimeFactor)->Unit(benchmark::kMillisecond)->Iterations(5);

// The contact goals of issue 3 across surface stiffness the controller does not
// know: the embedded contact_wall scenario with a 30 s hold, one run per
// stiffness; the figures come out as counters next to the run's cost.
void BM_ContactWallUnknownStiffness(benchmark::State& state) {
  bondline::ScenarioParameters scenario =
      bondline::loadScenarioText(bondline::embedded::embeddedFile("contact_wall"), "embedded:contact_wall");
  const double stiffness = std::pow(10.0, static_cast<double>(state.range(0)));
  for (auto& element : scenario.world.bridge) element.material.stiffness = stiffness;
  for (auto& setup : scenario.vehicles) {
    if (setup.contact) setup.contact->hold_s = 30.0;
  }
  bondline::runner::RunReport report;
  for (auto _ : state) report = bondline::runner::runScenario(scenario, {});
  const auto& contact = report.vehicles.front().contact;
  if (report.outcome != "completed" || !contact) {
    state.SkipWithError(report.reason.c_str());
    return;
  }
  state.counters["stiffness_n_per_m"] = stiffness;
  state.counters["force_error_pct"] = contact->force_mean_error_pct;
  state.counters["force_std_n"] = contact->force_std_n;
  state.counters["settling_s"] = contact->settling_time_s;
  state.counters["overshoot_pct"] = contact->overshoot_pct;
  state.counters["contact_lost"] = contact->contact_lost_count;
  state.counters["orientation_dot"] = contact->orientation_dot;
  state.counters["placement_mm"] = 1000.0 * contact->contact_point_error_m;
  // The agent's measurement of the wall; the bound only when it could not resolve the depth.
  state.counters["measured_stiffness_n_per_m"] = contact->stiffness_estimate_n_per_m;
  state.counters["measured_is_lower_bound"] = contact->stiffness_estimate_kind == "lower_bound" ? 1.0 : 0.0;
  state.counters["real_time_factor"] = report.real_time_factor;
}
BENCHMARK(BM_ContactWallUnknownStiffness)->DenseRange(2, 5)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
