#include "bondline/runner/scenario_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>

#include "bondline/agents/skills/goal_sequence.hpp"
#include "bondline/agents/skills/skill_agent.hpp"
#include "bondline/bus/bus_participant.hpp"
#include "bondline/bus/domain_claim.hpp"
#include "bondline/core/clock.hpp"
#include "bondline/runner/run_loop.hpp"
#include "bondline/runner/simulated_fleet.hpp"
#include "bondline/sim/world.hpp"
#include "contact_statistics.hpp"
#include "detection_statistics.hpp"
#include "mission_run.hpp"
#include "plot_writer.hpp"
#include "pressing_force.hpp"
#include "telemetry_writer.hpp"

namespace bondline::runner {
namespace {

constexpr double kExchangePeriod = 0.01;    // s of simulation time between exchanges (serve and sim use the same)
constexpr double kStateRateHz = 20.0;       // vehicle state on the bus
constexpr double kDiscoveryTimeout = 10.0;  // s of wall time for DDS discovery

struct TrackingStatistics {
  double squared_error_sum = 0.0;
  double max_error = 0.0;
  std::size_t samples = 0;
  double max_tilt = 0.0;
  void add(double error) {
    squared_error_sum += error * error;
    max_error = std::max(max_error, error);
    ++samples;
  }
  double rms() const { return samples ? std::sqrt(squared_error_sum / static_cast<double>(samples)) : 0.0; }
};

std::string joined(const std::vector<std::string>& problems) {
  std::string text;
  for (std::size_t i = 0; i < problems.size(); ++i) text += (i ? "; " : "") + problems[i];
  return text;
}

// What a scenario run puts around the fleet: with missions, the bus (a
// private loopback domain of this run) and the orchestrator; without, nothing.
struct RunParts {
  std::optional<bus::DomainClaim> claim;
  std::unique_ptr<bus::BusDomain> domain;
  std::unique_ptr<SimulatedFleet> fleet;
  std::unique_ptr<MissionDriver> missions;
};

RunParts buildRun(const ScenarioParameters& scenario) {
  RunParts parts;
  const SimulatedFleetOptions options{kExchangePeriod, kStateRateHz};
  if (scenario.missions.empty()) {
    parts.fleet = std::make_unique<SimulatedFleet>(scenario, ScriptedAgents{}, options);
    return parts;
  }
  parts.claim = bus::DomainClaim::claim(bus::kPrivateDomainFirst, bus::kPrivateDomainCount);
  if (!parts.claim) throw std::runtime_error("no free DDS domain id for this run (all of 100..229 are taken)");
  parts.domain = std::make_unique<bus::BusDomain>(parts.claim->id());
  parts.fleet = std::make_unique<SimulatedFleet>(scenario, *parts.domain, options);
  parts.missions = std::make_unique<MissionDriver>(scenario, *parts.domain, *parts.fleet);
  if (!parts.missions->awaitDiscovery(kDiscoveryTimeout)) {
    throw std::runtime_error("the agents and the orchestrator did not discover each other over DDS within " +
                             std::to_string(static_cast<int>(kDiscoveryTimeout)) + " s");
  }
  return parts;
}

// What the vehicle is doing, for the telemetry and the progress line.
std::string phaseOf(const SimulatedFleet& fleet, std::size_t index) {
  if (const skills::GoalSequence* script = fleet.script(index)) return script->phaseName();
  return skillKindName(fleet.agent(index).executor().activeKind());
}

}  // namespace

RunReport runScenario(const ScenarioParameters& scenario, const RunOptions& options) {
  const SteadyClock wall_clock;
  RunReport report;
  report.scenario = scenario.name;
  // Every mission is checked before anything starts.
  if (std::vector<std::string> problems = missionProblems(scenario); !problems.empty()) {
    report.outcome = "failed";
    report.reason = joined(problems);
    return report;
  }
  RunParts parts = buildRun(scenario);
  SimulatedFleet& fleet = *parts.fleet;
  sim::World& world = fleet.world();
  const std::size_t vehicles = fleet.agentCount();

  const bool write_files = !options.output_directory.empty();
  if (write_files) std::filesystem::create_directories(options.output_directory);
  std::vector<std::unique_ptr<TelemetryWriter>> telemetry;
  std::vector<TrackingStatistics> tracking(vehicles);
  std::vector<std::unique_ptr<ContactStatistics>> contact_statistics(vehicles);
  std::vector<std::unique_ptr<DetectionStatistics>> detection_statistics(vehicles);
  for (std::size_t i = 0; i < vehicles; ++i) {
    const VehicleSetup& setup = scenario.vehicles[i];
    if (!parts.missions && setup.contact && setup.vehicle.arm) {
      contact_statistics[i] = std::make_unique<ContactStatistics>(setup, scenario.world);
    }
    if (!parts.missions && setup.perception && setup.vehicle.camera) {
      detection_statistics[i] = std::make_unique<DetectionStatistics>(setup.vehicle.id);
    }
    if (write_files) {
      const std::string name = "telemetry_" + setup.vehicle.id + ".csv";
      const double tool_weight =
          setup.vehicle.arm ? toolWeightNewtons(*setup.vehicle.arm, scenario.world.gravity) : 0.0;
      telemetry.push_back(
          std::make_unique<TelemetryWriter>(options.output_directory + "/" + name, setup.vehicle, tool_weight));
      report.files.push_back(name);
    }
  }

  const std::int64_t telemetry_period_ns = secondsToNanoseconds(1.0 / scenario.telemetry_rate_hz);
  std::int64_t next_telemetry_ns = 0;
  RunLoopHooks hooks;
  hooks.after_step = [&] {
    const double now = world.timeSeconds();
    for (std::size_t i = 0; i < vehicles; ++i) {
      if (contact_statistics[i]) contact_statistics[i]->observe(now, world.vehicle(i).truth(), fleet.agent(i));
      if (detection_statistics[i]) {
        const skills::SkillAgent& agent = fleet.agent(i);
        detection_statistics[i]->observe(agent.perceptionReports(), *agent.perception(), world.paint());
      }
    }
    if (world.clock().nowNanoseconds() < next_telemetry_ns) return;
    next_telemetry_ns += telemetry_period_ns;
    for (std::size_t i = 0; i < vehicles; ++i) {
      const sim::VehicleTruth& truth = world.vehicle(i).truth();
      const flight::FlightCommand& command = fleet.agent(i).lastTick().command;
      tracking[i].max_tilt = std::max(tracking[i].max_tilt, tiltAngle(truth.pose.orientation));
      if (command.tracking) tracking[i].add((truth.pose.position - command.setpoint.translation.position).norm());
      if (write_files) telemetry[i]->write(now, phaseOf(fleet, i), fleet.agent(i), truth);
    }
  };
  if (parts.missions) hooks.after_exchange = [&](double now) { parts.missions->exchange(now); };
  hooks.done = [&](double now) { return parts.missions ? parts.missions->done(now) : fleet.scriptsFinished(); };
  hooks.progress = [&](double now) {
    char head[256];
    std::snprintf(head, sizeof head, "[%s] t = %.1f s of at most %.0f s, %.0fx real time", scenario.name.c_str(), now,
                  scenario.max_duration_s, now / std::max(wall_clock.nowSeconds(), 1e-9));
    std::string text = head;
    if (parts.missions) return text + parts.missions->progress();
    for (std::size_t i = 0; i < vehicles; ++i) text += " | " + fleet.agent(i).id() + ": " + phaseOf(fleet, i);
    return text;
  };
  RunLoopOptions loop;
  loop.real_time_factor = options.real_time_factor;
  loop.until_s = scenario.max_duration_s;
  loop.show_progress = options.show_progress;
  runFleet(fleet, loop, hooks);

  report.sim_time_s = world.timeSeconds();
  report.wall_time_s = wall_clock.nowSeconds();
  report.real_time_factor = report.sim_time_s / std::max(report.wall_time_s, 1e-9);
  std::vector<std::string> problems;
  for (std::size_t i = 0; i < vehicles; ++i) {
    const sim::VehicleTruth& truth = world.vehicle(i).truth();
    const skills::SkillAgent& agent = fleet.agent(i);
    const skills::GoalSequence* script = fleet.script(i);
    VehicleReport vehicle;
    vehicle.id = agent.id();
    vehicle.type = toString(scenario.vehicles[i].vehicle.type);
    vehicle.final_phase = phaseOf(fleet, i);
    vehicle.tracking_rms_m = tracking[i].rms();
    vehicle.max_tracking_error_m = tracking[i].max_error;
    vehicle.max_tilt_rad = tracking[i].max_tilt;
    vehicle.energy_j = truth.energy_used_j;
    vehicle.remaining_flight_time_s = truth.battery.remaining_flight_time_s;
    vehicle.collisions = truth.collisions;
    vehicle.agent_tick_wall_us = fleet.agentTickTimes(i);
    vehicle.finished = script ? script->finished() && !script->failed() : !agent.state(report.sim_time_s).armed;
    const std::string failure = script && script->failed() ? script->failure()->reason : std::string();
    if (contact_statistics[i]) {
      vehicle.contact = contact_statistics[i]->finish(agent, failure);
      if (!vehicle.contact->contact_made) problems.push_back(vehicle.id + ": " + vehicle.contact->failure);
      if (vehicle.contact->contact_lost_count > 0) {
        problems.push_back(vehicle.id + " lost contact " + std::to_string(vehicle.contact->contact_lost_count) +
                           " time(s) during the hold");
      }
    }
    if (detection_statistics[i] && !report.detection) {
      report.detection = detection_statistics[i]->finish(world.paint());
      if (!report.detection->locked) problems.push_back(vehicle.id + ": the blob estimate never locked");
    }
    if (script && script->failed() && !(vehicle.contact && !vehicle.contact->contact_made)) {
      problems.push_back(vehicle.id + ": " + skillKindName(script->failure()->kind) + " failed: " + failure);
    } else if (script && !script->finished()) {
      problems.push_back(vehicle.id + " did not finish its task (" + vehicle.final_phase + ")");
    }
    if (vehicle.collisions > 0) problems.push_back(vehicle.id + " collided " + std::to_string(vehicle.collisions) + " time(s)");
    if (truth.battery.remaining_energy_j <= 0.0) problems.push_back(vehicle.id + " ran out of battery");
    report.vehicles.push_back(vehicle);
  }
  if (parts.missions) report.missions = parts.missions->reports(report.sim_time_s, problems);
  report.outcome = problems.empty() ? "completed" : "failed";
  report.reason = joined(problems);

  if (write_files) {
    telemetry.clear();  // flush before plotting
    for (std::size_t i = 0; i < vehicles; ++i) {
      if (!detection_statistics[i]) continue;
      for (const std::string& file :
           detection_statistics[i]->writeFiles(options.output_directory, scenario.name, options.write_plots)) {
        report.files.push_back(file);
      }
    }
    if (options.write_plots) {
      std::vector<std::string> ids;
      for (std::size_t i = 0; i < vehicles; ++i) ids.push_back(fleet.agent(i).id());
      for (const std::string& plot : writeFlightPlots(options.output_directory, scenario, ids)) {
        report.files.push_back(plot);
      }
      for (std::size_t i = 0; i < vehicles; ++i) {
        const auto& contact = report.vehicles[i].contact;
        if (!contact) continue;
        for (const std::string& plot :
             writeForcePlot(options.output_directory, scenario.name, fleet.agent(i).id(),
                            contact->contact_made ? std::optional<double>(contact->contact_time_s) : std::nullopt)) {
          report.files.push_back(plot);
        }
      }
      if (parts.missions) {
        for (const std::string& plot : parts.missions->writeCurePlots(options.output_directory)) {
          report.files.push_back(plot);
        }
      }
    }
  }
  return report;
}

}  // namespace bondline::runner
