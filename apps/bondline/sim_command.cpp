#include "sim_command.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <optional>

#include "bondline/agents/skills/skill_agent.hpp"
#include "bondline/bus/bus_configuration.hpp"
#include "bondline/bus/bus_error.hpp"
#include "bondline/bus/bus_participant.hpp"
#include "bondline/bus/bus_writer.hpp"
#include "bondline/core/clock.hpp"
#include "bondline/core/mission_messages.hpp"
#include "bondline/runner/run_loop.hpp"
#include "bondline/runner/sensor_truth_recorder.hpp"
#include "bondline/runner/simulated_fleet.hpp"

namespace bondline::apps {
namespace {

constexpr int kExitDone = 0;
constexpr int kExitFailed = 1;
constexpr int kExitBadInput = 2;
constexpr double kExchangePeriod_s = 0.01;  // the same bus timing as `bondline run` and `serve`
constexpr double kStateRate_hz = 20.0;
constexpr double kProgressPeriod_s = 0.25;  // wall time between progress lines

// Set by SIGINT/SIGTERM; the loop ends at its next step.
std::atomic<int> stop_signal{0};

extern "C" void requestStop(int signal_number) { stop_signal.store(signal_number); }

void installStopHandlers() {
  struct sigaction action {};
  action.sa_handler = requestStop;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

std::string progressLine(const std::string& scenario_name, const runner::SimulatedFleet& fleet, double wall_s) {
  const double now = fleet.timeSeconds();
  char head[128];
  std::snprintf(head, sizeof head, "[sim %s] t = %.1f s, %.1fx, orchestrator %s", scenario_name.c_str(), now,
                now / std::max(wall_s, 1e-9), fleet.agentsConnected() ? "connected" : "not connected");
  std::string text = head;
  for (std::size_t i = 0; i < fleet.agentCount(); ++i) {
    const skills::SkillAgent& agent = fleet.agent(i);
    const std::uint64_t goal = agent.executor().activeGoalId();
    text += " | " + agent.id() + ": " + skillKindName(agent.executor().activeKind());
    if (goal != 0) text += " (goal " + std::to_string(goal) + ")";
  }
  return text;
}

}  // namespace

struct SimCommand::State {
  CLI::App* command = nullptr;
  ScenarioLoader loader;
  std::string scenario_argument;
  std::uint32_t domain_id = bus::kDefaultDomainId;
  double real_time_factor = 1.0;
  std::string dds_config_path;
  std::optional<double> duration_s;
  bool quiet = false;

  int run() const;
};

SimCommand::SimCommand(CLI::App& app, ScenarioLoader loader) : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.loader = std::move(loader);
  s.command = app.add_subcommand(
      "sim", "World and agents only, on a DDS domain, for `bondline serve --external-agents` in another process");
  s.command->add_option("scenario", s.scenario_argument, "Scenario YAML file, or the name of an embedded scenario")
      ->required();
  s.command
      ->add_option("--domain", s.domain_id,
                   "DDS domain id, 0.." + std::to_string(bus::kMaxDomainId) + " (the same as serve's --domain)")
      ->check(CLI::Range(std::uint32_t{0}, bus::kMaxDomainId))
      ->capture_default_str();
  s.command->add_option("--rtf", s.real_time_factor, "Real-time factor: 1 = wall time, 0 = as fast as possible")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  s.command->add_option("--dds-config", s.dds_config_path,
                        "Cyclone DDS XML for a deployment over several machines (docs/DDS.md); default: the pinned "
                        "loopback configuration, nothing leaves 127.0.0.1");
  s.command->add_option("--duration", s.duration_s, "Stop after this many seconds of simulation time (default: never)")
      ->check(CLI::PositiveNumber);
  s.command->add_flag("--quiet", s.quiet, "No progress line");
}

SimCommand::~SimCommand() = default;

bool SimCommand::selected() const { return state_->command->parsed(); }

int SimCommand::run() const { return state_->run(); }

int SimCommand::State::run() const {
  // Throws ConfigError naming every bad field; main turns that into exit 2.
  const ScenarioParameters scenario = loader(scenario_argument);
  if (scenario.vehicles.empty()) {
    std::cerr << "error: " << scenario_argument << ": vehicles: the scenario has no vehicle to simulate\n";
    return kExitBadInput;
  }

  std::optional<bus::BusConfiguration> configuration;
  try {
    configuration = dds_config_path.empty() ? bus::BusConfiguration::loopback()
                                            : bus::BusConfiguration::fromFile(dds_config_path);
  } catch (const bus::BusError& error) {
    std::cerr << "error: --dds-config " << dds_config_path << ": " << error.what() << "\n";
    return kExitBadInput;
  }
  if (const auto problem = configuration->problemFor(domain_id)) {
    std::cerr << "error: --dds-config " << configuration->source() << " with --domain " << domain_id << ": "
              << *problem << "\n";
    return kExitBadInput;
  }

  // Handlers before the domain exists: a signal during start-up still ends
  // the process through the clean path.
  installStopHandlers();
  std::optional<bus::BusDomain> domain;
  std::unique_ptr<runner::SimulatedFleet> fleet;
  // The truth record for reports (bondline_sensor_truth): no agent reads it.
  std::optional<bus::BusParticipant> truth_participant;
  std::optional<bus::SensorTruthWriter> truth_writer;
  try {
    domain.emplace(domain_id, *configuration);
    fleet = std::make_unique<runner::SimulatedFleet>(scenario, *domain,
                                                     runner::SimulatedFleetOptions{kExchangePeriod_s, kStateRate_hz});
    truth_participant.emplace(*domain, bus::ParticipantOptions{"bondline-sim-truth"});
    truth_writer.emplace(*truth_participant);
  } catch (const bus::BusError& error) {
    std::cerr << "error: DDS domain " << domain_id << " (" << configuration->source() << "): " << error.what()
              << "\n";
    return kExitFailed;
  }
  std::printf("bondline sim: %zu vehicles on DDS domain %u\n", fleet->agentCount(), domain_id);
  std::fflush(stdout);

  const SteadyClock wall_clock;
  const double start_sim_s = fleet->timeSeconds();
  runner::RunLoopHooks hooks;
  hooks.stop_requested = [] { return stop_signal.load() != 0; };
  runner::SensorTruthRecorder truth;
  hooks.after_exchange = [&](double) {
    for (const SensorTruthMessage& record : truth.update(*fleet)) {
      if (const auto published = truth_writer->publish(record); !published) {
        std::fprintf(stderr, "bondline sim: the truth record of %s's sensor %u was not published: %s\n",
                     record.vehicle_id.c_str(), record.release_index, published.message().c_str());
      }
    }
  };
  hooks.progress = [&](double) { return progressLine(scenario.name, *fleet, wall_clock.nowSeconds()); };
  runner::RunLoopOptions loop;
  loop.real_time_factor = real_time_factor;
  loop.show_progress = !quiet;
  loop.progress_period_s = kProgressPeriod_s;
  if (duration_s) loop.until_s = start_sim_s + *duration_s;
  runner::runFleet(*fleet, loop, hooks);
  const int signal_number = stop_signal.load();
  std::fprintf(stderr, "bondline sim: stopped after %.1f s of simulation time (%s)\n",
               fleet->timeSeconds() - start_sim_s,
               signal_number == SIGINT    ? "SIGINT"
               : signal_number == SIGTERM ? "SIGTERM"
                                          : "--duration reached");
  // The fleet's writers dispose their instances on destruction: the
  // orchestrator sees a clean exit, not a lost vehicle.
  fleet.reset();
  truth_writer.reset();
  return kExitDone;
}

}  // namespace bondline::apps
