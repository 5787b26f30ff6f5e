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

// What a run measures and writes besides the fleet, vehicle by vehicle: the
// telemetry, the tracking statistics and, for a scripted contact task or
// detection, their statistics against the truth.
class RunObservers {
 public:
  RunObservers(const ScenarioParameters& scenario, SimulatedFleet& fleet, bool missions, const RunOptions& options,
               std::vector<std::string>& files)
      : scenario_(scenario),
        fleet_(fleet),
        options_(options),
        tracking_(fleet.agentCount()),
        contact_(fleet.agentCount()),
        detection_(fleet.agentCount()),
        telemetry_period_ns_(secondsToNanoseconds(1.0 / scenario.telemetry_rate_hz)) {
    if (!options.output_directory.empty()) std::filesystem::create_directories(options.output_directory);
    for (std::size_t i = 0; i < fleet.agentCount(); ++i) {
      const VehicleSetup& setup = scenario.vehicles[i];
      if (!missions && setup.contact && setup.vehicle.arm) {
        contact_[i] = std::make_unique<ContactStatistics>(setup, scenario.world);
      }
      if (!missions && setup.perception && setup.vehicle.camera) {
        detection_[i] = std::make_unique<DetectionStatistics>(setup.vehicle.id);
      }
      if (options.output_directory.empty()) continue;
      const std::string name = "telemetry_" + setup.vehicle.id + ".csv";
      telemetry_.push_back(std::make_unique<TelemetryWriter>(options.output_directory + "/" + name, setup.vehicle,
                                                             scenario.world.gravity));
      files.push_back(name);
    }
    observe_every_step_ = std::any_of(contact_.begin(), contact_.end(), [](const auto& c) { return c != nullptr; }) ||
                          std::any_of(detection_.begin(), detection_.end(), [](const auto& d) { return d != nullptr; });
  }

  // After every world step: the contact and detection statistics; at the
  // telemetry rate the tracking and the CSV.
  void afterStep() {
    sim::World& world = fleet_.world();
    const double now = world.timeSeconds();
    // A route flight has no statistics per step: one test, not a pass over the vehicles.
    for (std::size_t i = 0; observe_every_step_ && i < fleet_.agentCount(); ++i) {
      const skills::SkillAgent& agent = fleet_.agent(i);
      if (contact_[i]) contact_[i]->observe(now, world.vehicle(i).truth(), agent);
      if (detection_[i]) {
        detection_[i]->observe(agent.perceptionReports(), agent.perception()->latestDetectedImage(), world.paint());
      }
    }
    if (world.clock().nowNanoseconds() < next_telemetry_ns_) return;
    next_telemetry_ns_ += telemetry_period_ns_;
    for (std::size_t i = 0; i < fleet_.agentCount(); ++i) {
      const sim::VehicleTruth& truth = world.vehicle(i).truth();
      const flight::FlightCommand& command = fleet_.agent(i).lastTick().command;
      tracking_[i].max_tilt = std::max(tracking_[i].max_tilt, tiltAngle(truth.pose.orientation));
      if (command.tracking) tracking_[i].add((truth.pose.position - command.setpoint.translation.position).norm());
      if (!telemetry_.empty()) telemetry_[i]->write(now, phaseOf(fleet_, i), fleet_.agent(i), truth);
    }
  }

  // The vehicle's entry of the report; what went wrong is appended to `problems`.
  VehicleReport vehicleReport(std::size_t i, double end_s, RunReport& report, std::vector<std::string>& problems) {
    const sim::VehicleTruth& truth = fleet_.world().vehicle(i).truth();
    const skills::SkillAgent& agent = fleet_.agent(i);
    const skills::GoalSequence* script = fleet_.script(i);
    VehicleReport vehicle;
    vehicle.id = agent.id();
    vehicle.type = toString(scenario_.vehicles[i].vehicle.type);
    vehicle.final_phase = phaseOf(fleet_, i);
    vehicle.tracking_rms_m = tracking_[i].rms();
    vehicle.max_tracking_error_m = tracking_[i].max_error;
    vehicle.max_tilt_rad = tracking_[i].max_tilt;
    vehicle.energy_j = truth.energy_used_j;
    vehicle.remaining_flight_time_s = truth.battery.remaining_flight_time_s;
    vehicle.collisions = truth.collisions;
    vehicle.agent_tick_wall_us = fleet_.agentTickTimes(i);
    vehicle.finished = script ? script->finished() && !script->failed() : !agent.state(end_s).armed;
    const std::string failure = script && script->failed() ? script->failure()->reason : std::string();
    if (contact_[i]) {
      vehicle.contact = contact_[i]->finish(agent, failure);
      if (!vehicle.contact->contact_made) problems.push_back(vehicle.id + ": " + vehicle.contact->failure);
      if (vehicle.contact->contact_lost_count > 0) {
        problems.push_back(vehicle.id + " lost contact " + std::to_string(vehicle.contact->contact_lost_count) +
                           " time(s) during the hold");
      }
    }
    if (detection_[i] && !report.detection) {
      report.detection = detection_[i]->finish(fleet_.world().paint());
      if (!report.detection->locked) problems.push_back(vehicle.id + ": the blob estimate never locked");
    }
    if (script && script->failed() && !(vehicle.contact && !vehicle.contact->contact_made)) {
      problems.push_back(vehicle.id + ": " + skillKindName(script->failure()->kind) + " failed: " + failure);
    } else if (script && !script->finished()) {
      problems.push_back(vehicle.id + " did not finish its task (" + vehicle.final_phase + ")");
    }
    if (vehicle.collisions > 0) {
      problems.push_back(vehicle.id + " collided " + std::to_string(vehicle.collisions) + " time(s)");
    }
    if (truth.battery.remaining_energy_j <= 0.0) problems.push_back(vehicle.id + " ran out of battery");
    return vehicle;
  }

  // Detections, flight, force and cure plots, after the telemetry is flushed.
  void writeFiles(const MissionDriver* missions, RunReport& report) {
    if (options_.output_directory.empty()) return;
    telemetry_.clear();  // flush before plotting
    const std::string& directory = options_.output_directory;
    const auto add = [&](const std::vector<std::string>& names) {
      report.files.insert(report.files.end(), names.begin(), names.end());
    };
    for (const auto& detection : detection_) {
      if (detection) add(detection->writeFiles(directory, scenario_.name, options_.write_plots));
    }
    if (!options_.write_plots) return;
    std::vector<std::string> ids;
    for (std::size_t i = 0; i < fleet_.agentCount(); ++i) ids.push_back(fleet_.agent(i).id());
    add(writeFlightPlots(directory, scenario_, ids));
    for (std::size_t i = 0; i < report.vehicles.size(); ++i) {
      const auto& contact = report.vehicles[i].contact;
      if (!contact) continue;
      add(writeForcePlot(directory, scenario_.name, ids[i],
                         contact->contact_made ? std::optional<double>(contact->contact_time_s) : std::nullopt));
    }
    if (missions) add(missions->writeCurePlots(directory));
  }

 private:
  const ScenarioParameters& scenario_;
  SimulatedFleet& fleet_;
  const RunOptions& options_;
  std::vector<TrackingStatistics> tracking_;
  std::vector<std::unique_ptr<ContactStatistics>> contact_;
  std::vector<std::unique_ptr<DetectionStatistics>> detection_;
  std::vector<std::unique_ptr<TelemetryWriter>> telemetry_;
  std::int64_t telemetry_period_ns_;
  std::int64_t next_telemetry_ns_ = 0;
  bool observe_every_step_ = false;  // some vehicle has contact or detection statistics
};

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
  RunObservers observers(scenario, fleet, parts.missions != nullptr, options, report.files);

  RunLoopHooks hooks;
  hooks.after_step = [&] { observers.afterStep(); };
  if (parts.missions) hooks.after_exchange = [&](double now) { parts.missions->exchange(now); };
  hooks.done = [&](double now) { return parts.missions ? parts.missions->done(now) : fleet.scriptsFinished(); };
  hooks.progress = [&](double now) {
    char head[256];
    std::snprintf(head, sizeof head, "[%s] t = %.1f s of at most %.0f s, %.0fx real time", scenario.name.c_str(), now,
                  scenario.max_duration_s, now / std::max(wall_clock.nowSeconds(), 1e-9));
    std::string text = head;
    if (parts.missions) return text + parts.missions->progress();
    for (std::size_t i = 0; i < fleet.agentCount(); ++i) text += " | " + fleet.agent(i).id() + ": " + phaseOf(fleet, i);
    return text;
  };
  RunLoopOptions loop;
  loop.real_time_factor = options.real_time_factor;
  loop.until_s = scenario.max_duration_s;
  loop.show_progress = options.show_progress;
  runFleet(fleet, loop, hooks);

  report.sim_time_s = fleet.timeSeconds();
  report.wall_time_s = wall_clock.nowSeconds();
  report.real_time_factor = report.sim_time_s / std::max(report.wall_time_s, 1e-9);
  std::vector<std::string> problems;
  for (std::size_t i = 0; i < fleet.agentCount(); ++i) {
    report.vehicles.push_back(observers.vehicleReport(i, report.sim_time_s, report, problems));
  }
  if (parts.missions) report.missions = parts.missions->reports(report.sim_time_s, problems);
  report.outcome = problems.empty() ? "completed" : "failed";
  report.reason = joined(problems);
  observers.writeFiles(parts.missions.get(), report);
  return report;
}

}  // namespace bondline::runner
