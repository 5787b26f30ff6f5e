#include "mission_run.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

#include "bondline/agents/skills/skill_agent.hpp"
#include "bondline/behaviors/mission_policy.hpp"
#include "bondline/bus/bus_participant.hpp"
#include "bondline/bus/domain_claim.hpp"
#include "bondline/core/clock.hpp"
#include "bondline/orchestrator/bus_vehicle_link.hpp"
#include "bondline/orchestrator/orchestrator.hpp"
#include "bondline/runner/mission_measurement.hpp"
#include "bondline/runner/simulated_fleet.hpp"
#include "bondline/sim/world.hpp"
#include "mission_telemetry.hpp"
#include "plot_writer.hpp"

namespace bondline::runner {
namespace {

constexpr double kExchangePeriod = 0.01;      // s of simulation time between bus exchanges
constexpr double kStateRateHz = 20.0;         // vehicle state on the bus
constexpr double kDiscoveryTimeout = 10.0;    // s of wall time for DDS discovery
constexpr double kSettleAfterEnd = 2.0;       // s of simulation time after everything ended

// Each mission as the orchestrator takes it; the problems found are appended.
std::vector<MissionSpec> missionSpecs(const ScenarioParameters& scenario, std::vector<std::string>& problems) {
  std::vector<MissionSpec> specs;
  for (const ScheduledMission& scheduled : scenario.missions) {
    for (const FieldIssue& issue : validateMissionSpec(scheduled.mission)) {
      problems.push_back("missions." + scheduled.mission.id + "." + issue.text());
    }
    specs.push_back(scheduled.mission);
  }
  return specs;
}

}  // namespace

std::vector<std::string> missionProblems(const ScenarioParameters& scenario) {
  std::vector<std::string> problems;
  missionSpecs(scenario, problems);
  return problems;
}

RunReport runMissionScenario(const ScenarioParameters& scenario, const RunOptions& options) {
  const SteadyClock wall_clock;
  RunReport report;
  report.scenario = scenario.name;

  // Every mission is checked before anything starts.
  std::vector<std::string> problems;
  const std::vector<MissionSpec> specs = missionSpecs(scenario, problems);
  if (!problems.empty()) {
    report.outcome = "failed";
    for (std::size_t i = 0; i < problems.size(); ++i) report.reason += (i ? "; " : "") + problems[i];
    return report;
  }

  // The bus: a private loopback domain of this run, one participant per agent
  // and one for the orchestrator.
  std::optional<bus::DomainClaim> claim = bus::DomainClaim::claim(bus::kPrivateDomainFirst, bus::kPrivateDomainCount);
  if (!claim) throw std::runtime_error("no free DDS domain id for this run (all of 100..229 are taken)");
  const bus::BusDomain domain(claim->id());
  SimulatedFleet fleet(scenario, domain, SimulatedFleetOptions{kExchangePeriod, kStateRateHz});
  sim::World& world = fleet.world();
  const bus::BusParticipant orchestrator_participant(domain, bus::ParticipantOptions{"bondline-orchestrator"});
  orchestrator::BusVehicleLink link(orchestrator_participant);
  orchestrator::Orchestrator orchestrator(link, behaviors::MissionPolicy{});
  // Discovery takes wall time; the simulation waits for it rather than let
  // the first states and goals go nowhere.
  while (wall_clock.nowSeconds() < kDiscoveryTimeout) {
    if (fleet.agentsConnected() && link.matchedAgents() >= static_cast<int>(fleet.agentCount())) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }

  const bool write_files = !options.output_directory.empty();
  if (write_files) std::filesystem::create_directories(options.output_directory);
  std::vector<std::unique_ptr<MissionTelemetry>> telemetry;
  if (write_files) {
    for (const VehicleSetup& setup : scenario.vehicles) {
      const std::string name = "telemetry_" + setup.vehicle.id + ".csv";
      telemetry.push_back(std::make_unique<MissionTelemetry>(options.output_directory + "/" + name));
      report.files.push_back(name);
    }
  }

  std::vector<CureForceStatistics> cures(specs.size());
  std::vector<bool> submitted(specs.size(), false);
  const std::int64_t limit_ns = secondsToNanoseconds(scenario.max_duration_s);
  double next_progress_wall = 0.0;
  std::optional<double> ended_at;
  const bool progress = options.show_progress && isatty(STDERR_FILENO);

  while (world.clock().nowNanoseconds() < limit_ns) {
    const double time_s = world.timeSeconds();
    for (std::size_t i = 0; i < specs.size(); ++i) {
      if (submitted[i] || time_s < scenario.missions[i].submit_at_s) continue;
      submitted[i] = true;
      for (const auto& error : orchestrator.submit(specs[i], time_s)) {
        problems.push_back("missions." + specs[i].id + "." + error.text());
      }
    }
    if (!fleet.step()) continue;

    const double now = world.timeSeconds();
    link.setTime(now);
    orchestrator.update(now);
    for (std::size_t i = 0; i < specs.size(); ++i) {
      const auto mission = orchestrator.report(specs[i].id);
      if (!mission || mission->state_path != behaviors::MissionState::cure_hold) continue;
      cures[i].sample(fleet, fleet.indexOf(specs[i].manipulator_id), specs[i].normal, kExchangePeriod);
    }
    for (std::size_t v = 0; v < telemetry.size(); ++v) {
      telemetry[v]->write(now, fleet.agent(v), world.vehicle(v).truth());
    }
    if (options.real_time_factor > 0.0) {
      const double ahead = now / options.real_time_factor - wall_clock.nowSeconds();
      if (ahead > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(ahead));
    }
    if (progress && wall_clock.nowSeconds() >= next_progress_wall) {
      next_progress_wall = wall_clock.nowSeconds() + 0.25;
      std::string text = "[" + scenario.name + "] t = " + std::to_string(static_cast<int>(now)) + " s, " +
                         std::to_string(static_cast<int>(now / std::max(wall_clock.nowSeconds(), 1e-9))) + "x";
      for (const auto& spec : specs) {
        const auto mission = orchestrator.report(spec.id);
        if (!mission) continue;
        text += " | " + spec.id + ": " + mission->state_path.text();
        if (mission->state_path.in(behaviors::MissionPhase::cure)) {
          text += " " + std::to_string(static_cast<int>(mission->cure.remaining_s)) + " s left";
        }
      }
      std::fprintf(stderr, "\r\033[K%s", text.c_str());
    }
    const bool all_submitted = std::all_of(submitted.begin(), submitted.end(), [](bool s) { return s; });
    if (all_submitted && orchestrator.allFinished()) {
      if (!ended_at) ended_at = now;
      if (now - *ended_at >= kSettleAfterEnd) break;
    }
  }
  if (progress) std::fprintf(stderr, "\n");

  report.sim_time_s = world.timeSeconds();
  report.wall_time_s = wall_clock.nowSeconds();
  report.real_time_factor = report.sim_time_s / std::max(report.wall_time_s, 1e-9);
  for (std::size_t i = 0; i < fleet.agentCount(); ++i) {
    const sim::VehicleTruth& truth = world.vehicle(i).truth();
    const skills::SkillAgent& agent = fleet.agent(i);
    VehicleReport vehicle;
    vehicle.id = agent.id();
    vehicle.type = toString(scenario.vehicles[i].vehicle.type);
    vehicle.final_phase = skillKindName(agent.executor().activeKind());
    vehicle.energy_j = truth.energy_used_j;
    vehicle.remaining_flight_time_s = truth.battery.remaining_flight_time_s;
    vehicle.collisions = truth.collisions;
    vehicle.finished = !agent.state(report.sim_time_s).armed;
    if (vehicle.collisions > 0) problems.push_back(vehicle.id + " collided " + std::to_string(vehicle.collisions) + " time(s)");
    report.vehicles.push_back(vehicle);
  }
  for (std::size_t i = 0; i < specs.size(); ++i) {
    MissionRunReport entry;
    entry.id = specs[i].id;
    const auto mission = orchestrator.report(specs[i].id);
    if (mission) {
      entry.outcome = behaviors::missionOutcomeName(mission->outcome);
      entry.reason = mission->reason;
      for (const auto& phase : mission->phases) {
        entry.phases.push_back(
            PhaseSpan{behaviors::missionPhaseName(phase.phase), phase.start_s, phase.end_s.value_or(report.sim_time_s)});
      }
      entry.cure.contact_lost_count = mission->cure.contact_lost_count;
      entry.blob_estimate_m = mission->results.blob_position;
      entry.blob_normal = mission->results.blob_normal;
    } else {
      entry.outcome = "failed";
      entry.reason = "never submitted";
    }
    cures[i].writeTo(entry.cure);
    measureMissionTruth(fleet, scenario, specs[i].manipulator_id, specs[i].normal, entry);
    if (entry.outcome != "completed") problems.push_back(entry.id + " " + entry.outcome + ": " + entry.reason);
    if (entry.bond != "formed") problems.push_back(entry.id + ": bond " + entry.bond + " (" + entry.bond_reason + ")");
    report.missions.push_back(entry);
  }
  report.outcome = problems.empty() ? "completed" : "failed";
  for (std::size_t i = 0; i < problems.size(); ++i) report.reason += (i ? "; " : "") + problems[i];

  if (write_files) {
    telemetry.clear();  // flush before plotting
    if (options.write_plots) {
      std::vector<std::string> ids;
      for (std::size_t v = 0; v < fleet.agentCount(); ++v) ids.push_back(fleet.agent(v).id());
      for (const std::string& plot : writeFlightPlots(options.output_directory, scenario, ids)) report.files.push_back(plot);
      for (std::size_t i = 0; i < specs.size(); ++i) {
        const auto mission = orchestrator.report(specs[i].id);
        if (!mission || !mission->cure.start_s) continue;
        for (const std::string& plot : writeCurePlot(options.output_directory, specs[i].id, specs[i].manipulator_id,
                                                     *mission->cure.start_s, specs[i].force_n)) {
          report.files.push_back(plot);
        }
      }
    }
  }
  return report;
}

}  // namespace bondline::runner
