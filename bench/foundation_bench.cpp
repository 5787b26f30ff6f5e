// Costs of the foundation: one world step with both vehicles flying, one
// control-stack step (best case and flying), and the real-time factor of the
// embedded fly scenario.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <tuple>
#include <vector>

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

// The best case: a frozen estimate on its setpoint. Nothing moves, so every
// loop's error is zero; it times the stack's arithmetic on its nominal path,
// not what a flying vehicle costs (BM_ControlStackStepFlying is that).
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
  state.SetLabel("best case: frozen estimate on its setpoint");
}
BENCHMARK(BM_ControlStackStep);

// What one physics-rate call costs on a vehicle that flies: 12 s of the fly
// scenario's first vehicle under its own stack in an empty world (take-off to
// 2 m, then a 1 m circle at 0.5 rad/s with velocity feed-forward), recorded
// once: each step's sensor readings and setpoint. Each iteration replays one
// step: the setpoint set, the readings absorbed into the estimate
// (absorbReadings) and the stack updated -- what the agent does per tick for
// flight. Replayed from t = 0 on a fresh stack, so the stack computes what it
// computed in the recording: a moving state, real errors, integrators working.
struct FlightRecording {
  std::vector<bondline::SensorReadings> readings;
  std::vector<bondline::control::FlightSetpoint> setpoints;
  std::vector<double> times;
  double worst_tracking_m = 0.0;  // on the circle (t >= 6 s): that it really flew
};

bondline::control::FlightSetpoint circleSetpoint(double time_s) {
  bondline::control::FlightSetpoint setpoint;
  constexpr double kClimb_s = 4.0;
  constexpr double kRadius = 1.0;
  constexpr double kRate = 0.5;  // rad/s: 0.5 m/s along the circle
  if (time_s < kClimb_s) {
    setpoint.translation.position = bondline::Vector3(kRadius, 0.0, 2.0);
    return setpoint;
  }
  const double angle = kRate * (time_s - kClimb_s);
  setpoint.translation.position = bondline::Vector3(kRadius * std::cos(angle), kRadius * std::sin(angle), 2.0);
  setpoint.translation.velocity =
      bondline::Vector3(-kRadius * kRate * std::sin(angle), kRadius * kRate * std::cos(angle), 0.0);
  setpoint.yaw = angle;
  return setpoint;
}

FlightRecording recordCircleFlight(const bondline::ScenarioParameters& scenario) {
  const auto& setup = scenario.vehicles.front();
  bondline::WorldParameters world_parameters = scenario.world;
  world_parameters.bridge.clear();
  bondline::sim::World world(world_parameters, scenario.seed);
  bondline::sim::SimulatedVehicle& vehicle = world.addVehicle(setup.vehicle, bondline::Vector3(1.0, 0.0, 0.0), 0.0);
  bondline::control::FlightControlStack stack(setup.vehicle, setup.controller, world_parameters.gravity);
  stack.arm();
  bondline::control::VehicleEstimate estimate;
  FlightRecording recording;
  const int steps = static_cast<int>(std::lround(12.0 / world.stepSeconds()));
  for (int i = 0; i < steps; ++i) {
    const double time_s = world.timeSeconds();
    recording.times.push_back(time_s);
    recording.setpoints.push_back(circleSetpoint(time_s));
    recording.readings.push_back(vehicle.read());
    std::ignore = stack.setFlightSetpoint(recording.setpoints.back());
    bondline::control::absorbReadings(estimate, recording.readings.back());
    vehicle.write(stack.update(time_s, estimate));
    world.step();
    if (time_s >= 6.0) {
      const double error = (vehicle.truth().pose.position - recording.setpoints.back().translation.position).norm();
      recording.worst_tracking_m = std::max(recording.worst_tracking_m, error);
    }
  }
  return recording;
}

void BM_ControlStackStepFlying(benchmark::State& state) {
  const bondline::ScenarioParameters scenario = flyScenario();
  const auto& setup = scenario.vehicles.front();
  const FlightRecording recording = recordCircleFlight(scenario);
  // A recording of a vehicle that did not fly the circle would time something else.
  if (!(recording.worst_tracking_m < 0.3)) {
    state.SkipWithError("the recorded flight did not track its circle within 0.3 m");
    return;
  }
  std::optional<bondline::control::FlightControlStack> stack;
  bondline::control::VehicleEstimate estimate;
  const auto restart = [&] {
    stack.emplace(setup.vehicle, setup.controller, scenario.world.gravity);
    stack->arm();
    estimate = {};
  };
  restart();
  std::size_t step = 0;
  for (auto _ : state) {
    if (step == recording.times.size()) {
      state.PauseTiming();  // once per 12 000 calls
      restart();
      step = 0;
      state.ResumeTiming();
    }
    std::ignore = stack->setFlightSetpoint(recording.setpoints[step]);
    bondline::control::absorbReadings(estimate, recording.readings[step]);
    benchmark::DoNotOptimize(stack->update(recording.times[step], estimate).rotor_speeds.data());
    ++step;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["recorded_worst_tracking_m"] = recording.worst_tracking_m;
  state.SetLabel("flying: moving estimate from replayed readings");
}
BENCHMARK(BM_ControlStackStepFlying);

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
