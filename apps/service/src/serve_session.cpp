#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "bondline/api/mission_view.hpp"
#include "bondline/api/orchestrator_mission_service.hpp"
#include "bondline/behaviors/mission_policy.hpp"
#include "bondline/bus/bus_error.hpp"
#include "bondline/bus/bus_reader.hpp"
#include "bondline/bus/bus_participant.hpp"
#include "bondline/bus/domain_claim.hpp"
#include "bondline/core/clock.hpp"
#include "bondline/core/logging.hpp"
#include "bondline/bus/bus_vehicle_link.hpp"
#include "bondline/orchestrator/journal.hpp"
#include "bondline/orchestrator/journal_resume.hpp"
#include "bondline/orchestrator/journaling_vehicle_link.hpp"
#include "bondline/orchestrator/mission_desk.hpp"
#include "bondline/orchestrator/orchestrator.hpp"
#include "bondline/runner/run_loop.hpp"
#include "bondline/runner/simulated_fleet.hpp"
#include "bondline/service/fleet_gate.hpp"
#include "bondline/service/mission_clock.hpp"
#include "bondline/service/serve.hpp"
#include "bondline/service/mission_clock_link.hpp"
#include "mission_results.hpp"
#include "truth_record_results.hpp"
#include "service_metrics.hpp"

namespace bondline::service {
namespace {

using nlohmann::json;

constexpr double kExchangePeriod = 0.01;   // s of simulation time between bus exchanges (as `bondline run`)
constexpr double kStateRateHz = 20.0;      // vehicle state on the bus
constexpr double kExternalPollPeriod = 0.01;  // s of wall time between steps without a world
constexpr double kProgressPeriod = 0.25;   // s of wall time between status lines
// The embedded world's pace while idle (worldIdle) when --rtf asks for faster (0: as fast as possible).
constexpr double kIdleRealTimeFactor = 1.0;
// The journal's mission time mark runs this far ahead of the time the service
// shows, renewed when the shown time is within half of it: one small write
// (no fsync of its own) per 5 s of mission time.
constexpr double kMissionTimeMarkLead = 10.0;  // s of mission time

const char* kEmbeddedRestartReason =
    "the service restarted with a new simulated world: the mission's vehicles were reset";
const char* kExternalRestartReason = "the service restarted and no agent confirmed the mission's goals";

// The latest mission time the journal holds (its last event, its missions' last updates).
double lastJournaledTime(const orchestrator::Journal& journal) {
  double latest = 0.0;
  for (const orchestrator::JournalMission& mission : journal.missions()) {
    latest = std::max({latest, mission.submitted_s, mission.updated_s});
  }
  if (const std::uint64_t last = journal.lastEventId(); last > 0) {
    for (const orchestrator::JournalEvent& event : journal.events(last - 1, 1)) latest = std::max(latest, event.time_s);
  }
  return latest;
}

ServeSession::Start failed(int exit_code, std::string error) {
  ServeSession::Start start;
  start.error = std::move(error);
  start.exit_code = exit_code;
  return start;
}

}  // namespace

SiteCatalog siteCatalog(const ScenarioParameters& scenario) { return SiteCatalog(scenario.sites); }

api::MissionRequestContext missionRequests(const ScenarioParameters& scenario) {
  api::MissionRequestContext context{siteCatalog(scenario), {}, {}, {}, {}, scenario.sensors};
  // Shared by the copies of the check (it is a std::function): one arm
  // kinematics per manipulator and sensor for the service's life.
  context.world_issues = [world = scenario.world, vehicles = scenario.vehicles, sensors = scenario.sensors,
                          kinematics = std::make_shared<ReachKinematics>()](const MissionSpec& spec) {
    return missionWorldIssues(spec, world, vehicles, &sensors, kinematics.get());
  };
  for (const VehicleSetup& setup : scenario.vehicles) context.vehicle_types[setup.vehicle.id] = setup.vehicle.type;
  // A request that names no vehicle gets the scenario's one of each type; with
  // two of a type it must say which.
  for (const auto& [type, id] : {std::pair{VehicleType::sprayer, &context.default_sprayer_id},
                                 {VehicleType::manipulator, &context.default_manipulator_id}}) {
    const auto of_type = [type = type](const VehicleSetup& setup) { return setup.vehicle.type == type; };
    const auto count = std::count_if(scenario.vehicles.begin(), scenario.vehicles.end(), of_type);
    if (count == 1) *id = std::find_if(scenario.vehicles.begin(), scenario.vehicles.end(), of_type)->vehicle.id;
  }
  return context;
}

api::WorldDescription worldDescription(const ScenarioParameters& scenario) {
  api::WorldDescription world{scenario.world.bridge, scenario.world.bond, scenario.sites, {}};
  for (const VehicleSetup& setup : scenario.vehicles) {
    world.vehicles.push_back({setup.vehicle.id, setup.vehicle.type, setup.start_position});
  }
  return world;
}

struct ServeSession::Implementation {
  explicit Implementation(const ServeOptions& given) : options(given), clock(0.0) {}

  ServeOptions options;
  std::vector<std::string> expected_vehicles;
  StartupSummary summary;
  std::unique_ptr<ServiceMetrics> metrics;  // before the journal: its observer outlives it
  std::unique_ptr<orchestrator::Journal> journal;
  std::optional<bus::DomainClaim> claim;
  std::unique_ptr<bus::BusDomain> domain;
  std::unique_ptr<runner::SimulatedFleet> fleet;  // embedded only
  std::unique_ptr<bus::BusParticipant> participant;
  std::unique_ptr<bus::BusVehicleLink> bus_link;
  std::unique_ptr<orchestrator::JournalingVehicleLink> journaling_link;
  std::unique_ptr<MissionClockLink> clock_link;
  std::unique_ptr<orchestrator::Orchestrator> orchestrator;
  std::unique_ptr<orchestrator::MissionDesk> desk;
  std::unique_ptr<api::OrchestratorMissionService> service;
  std::unique_ptr<FleetGate> gate;
  std::unique_ptr<MissionResults> results;  // embedded: measured on the world
  // External: from the sim's truth record.
  std::unique_ptr<bus::SensorTruthReader> truth_reader;
  std::unique_ptr<TruthRecordResults> truth_results;
  MissionClock clock;

  std::thread loop;
  std::atomic<bool> stop_requested{false};
  std::atomic<bool> loop_failed{false};
  std::atomic<double> mission_time_s{0.0};
  double mission_time_mark = 0.0;  // the journal's (Journal::missionTimeMark)
  bool mark_failure_shown = false;
  mutable std::mutex failure_mutex;
  std::string failure;

  std::optional<bus::BusConfiguration> configuration;
  void connectBus(const std::function<bool()>& cancelled);
  void waitForExternalAgents(const std::function<bool()>& cancelled);
  Status<orchestrator::JournalCode> reconcile();
  void runEmbedded();
  void markMissionTime(double now_s);
  void runExternal();
  void stepService(double now_s);
  // Nothing for the embedded world to do: the fleet is connected, no mission
  // is queued or under way or being measured, every vehicle is disarmed with
  // no skill running. An idle world is paced at real time even at --rtf 0.
  bool worldIdle() const;
  // A mission whose machine refuses the mission time waits where it is; the
  // operator is told once per change of what is refused, not at every step.
  void noteRefusals(const Status<orchestrator::OrchestratorCode>& updated);
  std::string shown_refusals;
  void showProgress(const SteadyClock& wall, double& next_progress_wall);
  void fail(const std::string& reason) {
    {
      std::lock_guard lock(failure_mutex);
      failure = reason;
    }
    loop_failed.store(true);
  }
};

void ServeSession::Implementation::noteRefusals(const Status<orchestrator::OrchestratorCode>& updated) {
  const std::string& refused = updated.message();
  if (refused == shown_refusals) return;
  shown_refusals = refused;
  if (refused.empty()) return;
  const bool progress_line = options.show_progress && isatty(STDERR_FILENO);
  std::fprintf(stderr, "%sbondline serve: %s\n", progress_line ? "\r\033[K" : "", refused.c_str());
}

// Before any view shows `now_s`: the journal holds a mark past it, so a
// service killed now starts again at or after every time it has shown.
void ServeSession::Implementation::markMissionTime(double now_s) {
  if (now_s <= mission_time_mark - 0.5 * kMissionTimeMarkLead) return;
  orchestrator::JournalWrite write;
  write.mission_time_mark = now_s + kMissionTimeMarkLead;
  // Staged, not synced: a killed process keeps it; the next durable write syncs it.
  if (const auto staged = journal->stage(write); !staged) {
    if (!mark_failure_shown) {
      logging::logger(logging::Component::service)
          .warn("the mission time mark was not journaled (a restart may show earlier times): " + staged.message());
    }
    mark_failure_shown = true;
    return;
  }
  mission_time_mark = *write.mission_time_mark;
}

void ServeSession::Implementation::stepService(double now_s) {
  markMissionTime(now_s);
  clock_link->setMissionTime(now_s);
  mission_time_s.store(now_s);
  noteRefusals(desk->step(now_s));
  if (gate->isOpen()) return;
  const auto matched = static_cast<std::size_t>(std::max(0, bus_link->matchedAgents()));
  if (gate->update(expected_vehicles, desk->fleet(), matched)) {
    const bool progress_line = options.show_progress && isatty(STDERR_FILENO);
    std::fprintf(stderr, "%sbondline serve: the fleet is connected (%zu vehicles) at t = %.1f s\n",
                 progress_line ? "\r\033[K" : "", expected_vehicles.size(), now_s);
    logging::logger(logging::Component::service)
        .info("the fleet is connected (" + std::to_string(expected_vehicles.size()) + " vehicles) at mission time " +
              logging::fixed(now_s) + " s");
  }
}

void ServeSession::Implementation::showProgress(const SteadyClock& wall, double& next_progress_wall) {
  if (!options.show_progress || !isatty(STDERR_FILENO) || wall.nowSeconds() < next_progress_wall) return;
  next_progress_wall = wall.nowSeconds() + kProgressPeriod;
  const double now = mission_time_s.load();
  std::string text = "[serve] t = " + std::to_string(static_cast<int>(now)) + " s";
  if (const double elapsed = wall.nowSeconds(); elapsed > 1.0) {
    text += ", " + std::to_string(static_cast<int>((now - summary.mission_time_s) / elapsed)) + "x";
  }
  if (!gate->isOpen()) text += " | " + gate->waitingFor();
  std::size_t queued = 0;
  for (const orchestrator::MissionRecord& mission : desk->records()) {
    const behaviors::MissionReport& report = mission.report;
    if (report.state_path == behaviors::MissionState::queued) ++queued;
    if (report.outcome != behaviors::MissionOutcome::in_progress || report.state_path == behaviors::MissionState::queued ||
        report.state_path == behaviors::MissionState::paused) {
      continue;
    }
    text += " | " + mission.id + ": " + report.state_path.text();
    if (report.state_path.in(behaviors::MissionPhase::cure)) {
      text += " " + std::to_string(static_cast<int>(behaviors::cureRemaining(report))) + " s left";
    }
  }
  if (queued > 0) text += " | " + std::to_string(queued) + " queued";
  std::fprintf(stderr, "\r\033[K%s", text.c_str());
}

bool ServeSession::Implementation::worldIdle() const {
  if (!gate->isOpen() || desk->hasWork() || results->measuring()) return false;
  const std::vector<orchestrator::FleetEntry> vehicles = desk->fleet();
  return !vehicles.empty() && std::all_of(vehicles.begin(), vehicles.end(), [](const orchestrator::FleetEntry& entry) {
    return entry.state && !entry.state->armed && entry.state->active_skill == SkillKind::none;
  });
}

void ServeSession::Implementation::runEmbedded() {
  const SteadyClock wall;
  double next_progress_wall = 0.0;
  runner::RunLoopHooks hooks;
  hooks.after_exchange = [&](double agent_time_s) {
    const double now = clock.onAgentTime(agent_time_s);
    metrics->onSimulationTime(agent_time_s, wall.nowSeconds());
    stepService(now);
    results->update(now, fleet->exchangePeriodSeconds());
    showProgress(wall, next_progress_wall);
  };
  hooks.stop_requested = [&] { return stop_requested.load(); };
  hooks.idle = [&] { return worldIdle(); };
  runner::RunLoopOptions loop;
  loop.real_time_factor = options.real_time_factor;
  loop.idle_real_time_factor = kIdleRealTimeFactor;
  runner::runFleet(*fleet, loop, hooks);
}

void ServeSession::Implementation::runExternal() {
  const SteadyClock wall;
  double next_progress_wall = 0.0;
  while (!stop_requested.load()) {
    stepService(clock.now());
    for (const SensorTruthMessage& record : truth_reader->takeAll()) truth_results->onRecord(record);
    truth_results->update(clock.now());
    if (const auto agent = clock_link->latestAgentTime()) {
      clock.onAgentTime(*agent);
      metrics->onSimulationTime(*agent, wall.nowSeconds());
    }
    showProgress(wall, next_progress_wall);
    std::this_thread::sleep_for(std::chrono::duration<double>(kExternalPollPeriod));
  }
}

void ServeSession::Implementation::connectBus(const std::function<bool()>& cancelled) {
  std::uint32_t domain_id = 0;
  if (options.domain_id) {
    domain_id = *options.domain_id;
  } else {
    claim = bus::DomainClaim::claim(bus::kPrivateDomainFirst, bus::kPrivateDomainCount);
    if (!claim) throw std::runtime_error("no free private DDS domain id (all of 100..229 are taken); give --domain");
    domain_id = claim->id();
  }
  summary.domain_id = domain_id;
  domain = std::make_unique<bus::BusDomain>(domain_id, *configuration);
  if (!options.external_agents) {
    fleet = std::make_unique<runner::SimulatedFleet>(options.scenario, *domain,
                                                     runner::SimulatedFleetOptions{kExchangePeriod, kStateRateHz});
  }
  participant = std::make_unique<bus::BusParticipant>(*domain, bus::ParticipantOptions{"bondline-serve"});
  bus_link = std::make_unique<bus::BusVehicleLink>(*participant);
  journaling_link = std::make_unique<orchestrator::JournalingVehicleLink>(*bus_link, *journal);
  clock_link = std::make_unique<MissionClockLink>(*journaling_link, [this](double now_s) {
    bus_link->setTime(now_s);
    journaling_link->setTime(now_s);
  });
  clock_link->setMissionTime(clock.now());
  orchestrator = std::make_unique<orchestrator::Orchestrator>(*clock_link, options.scenario.mission_policy,
                                                              journal->lastGoalId() + 1);
  if (fleet) {
    // Discovery takes wall time; the world waits for it rather than let the
    // first states and goals go nowhere.
    const SteadyClock wall;
    while (!(fleet->agentsConnected() && bus_link->matchedAgents() >= static_cast<int>(fleet->agentCount()))) {
      if (wall.nowSeconds() > options.discovery_timeout_s) {
        throw std::runtime_error("the embedded agents did not connect over DDS within " +
                                 std::to_string(static_cast<int>(options.discovery_timeout_s)) + " s");
      }
      if (cancelled && cancelled()) throw std::runtime_error("stopped while waiting for DDS discovery");
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
}

// External agents that kept running while the service was down: hear from
// them before deciding which in-flight missions they still carry.
void ServeSession::Implementation::waitForExternalAgents(const std::function<bool()>& cancelled) {
  std::set<std::string> needed;
  for (const orchestrator::JournalMission& mission : journal->missions()) {
    MissionSpec spec;
    if (mission.outcome != "in_progress" || !mission.started || !missionSpecFromJson(mission.spec, spec).empty()) continue;
    needed.insert(spec.sprayer_id);
    needed.insert(spec.manipulator_id);
  }
  if (needed.empty()) return;
  const SteadyClock wall;
  while (wall.nowSeconds() < options.reattach_wait_s && !(cancelled && cancelled())) {
    clock_link->setMissionTime(clock.now());
    noteRefusals(orchestrator->update(clock.now()));
    if (const auto agent = clock_link->latestAgentTime()) clock.onAgentTime(*agent);
    const bool heard = std::all_of(needed.begin(), needed.end(), [&](const std::string& id) {
      const orchestrator::FleetEntry* entry = orchestrator->fleet().find(id);
      return entry && entry->state;
    });
    if (heard) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  summary.warnings.push_back("no state within " + std::to_string(static_cast<int>(options.reattach_wait_s)) +
                             " s from the vehicles of the in-flight missions");
}

Status<orchestrator::JournalCode> ServeSession::Implementation::reconcile() {
  orchestrator::JournalResumeOptions resume;
  resume.agents_may_still_run = options.external_agents;  // an embedded world starts afresh
  resume.interrupted_reason = options.external_agents ? kExternalRestartReason : kEmbeddedRestartReason;
  auto resumed = orchestrator::resumeFromJournal(*orchestrator, *journal, resume, clock.now());
  if (!resumed) return std::move(resumed).status();
  summary.reattached = std::move(resumed.value().reattached);
  summary.interrupted = std::move(resumed.value().interrupted);
  summary.requeued = std::move(resumed.value().requeued);
  for (std::string& warning : resumed.value().warnings) summary.warnings.push_back(std::move(warning));
  return {};
}

ServeSession::Start ServeSession::start(const ServeOptions& options, const std::function<bool()>& cancelled) {
  if (options.external_agents && !options.domain_id) {
    return failed(2, "--domain: required with --external-agents (the domain `bondline sim --domain N` runs on)");
  }
  if (!std::isfinite(options.real_time_factor) || options.real_time_factor < 0.0) {
    return failed(2, "--rtf: must be a finite number >= 0");
  }
  if (options.domain_id && *options.domain_id > bus::kMaxDomainId) {
    return failed(2, "--domain: must be within [0, " + std::to_string(bus::kMaxDomainId) + "]");
  }
  auto implementation = std::make_unique<Implementation>(options);
  Implementation& self = *implementation;
  for (const VehicleSetup& setup : options.scenario.vehicles) self.expected_vehicles.push_back(setup.vehicle.id);
  self.summary.vehicles = self.expected_vehicles.size();

  // The DDS file is read before the journal is touched: bad input starts nothing.
  try {
    self.configuration = options.dds_config_path.empty() ? bus::BusConfiguration::loopback()
                                                         : bus::BusConfiguration::fromFile(options.dds_config_path);
    if (options.domain_id) {
      if (const auto problem = self.configuration->problemFor(*options.domain_id)) {
        return failed(2, "--dds-config " + options.dds_config_path + ": " + *problem);
      }
    }
  } catch (const bus::BusError& error) {
    return failed(2, "--dds-config " + options.dds_config_path + ": " + error.what());
  }
  auto opened = orchestrator::Journal::open(options.journal_path);
  if (!opened) return failed(2, "--journal " + options.journal_path + ": " + opened.message());
  self.journal = std::move(opened.value());
  self.summary.journaled_missions = self.journal->missions().size();
  self.summary.last_event_id = self.journal->lastEventId();
  self.mission_time_mark = self.journal->missionTimeMark();
  self.clock = MissionClock(std::max(lastJournaledTime(*self.journal), self.mission_time_mark));
  self.metrics = std::make_unique<ServiceMetrics>(self.clock.now());
  self.journal->observeCommits(
      [metrics = self.metrics.get()](std::chrono::nanoseconds waited, bool stored) { metrics->onCommit(waited, stored); });

  try {
    self.connectBus(cancelled);
  } catch (const bus::BusError& error) {
    return failed(2, std::string(options.dds_config_path.empty() ? "--domain" : "--dds-config") + ": " + error.what());
  } catch (const std::exception& error) {
    return failed(1, error.what());
  }
  if (options.external_agents) self.waitForExternalAgents(cancelled);
  if (const auto reconciled = self.reconcile(); !reconciled) return failed(1, reconciled.message());
  self.summary.mission_time_s = self.clock.now();
  self.mission_time_s.store(self.clock.now());

  orchestrator::MissionDeskOptions desk_options;
  desk_options.presenter = &api::missionPresenter();
  desk_options.policy = options.scenario.mission_policy;
  auto desk = orchestrator::MissionDesk::create(*self.orchestrator, *self.journal, desk_options);
  if (!desk) return failed(2, "--journal " + options.journal_path + ": " + desk.message());
  self.desk = std::move(desk.value());
  self.metrics->watch(*self.desk);
  auto created = api::OrchestratorMissionService::create(
      *self.desk, {missionRequests(options.scenario), api::worldView(worldDescription(options.scenario))});
  if (!created) return failed(2, "--scenario: " + created.message());
  self.service = std::move(created.value());
  self.gate = std::make_unique<FleetGate>(*self.service);
  if (self.fleet) {
    self.results = std::make_unique<MissionResults>(*self.desk, *self.fleet, self.options.scenario,
                                                    self.journal->lastEventId());
  } else {
    try {
      self.truth_reader = std::make_unique<bus::SensorTruthReader>(*self.participant);
    } catch (const bus::BusError& error) {
      return failed(1, std::string("the truth record reader: ") + error.what());
    }
    self.truth_results = std::make_unique<TruthRecordResults>(*self.desk, self.journal->lastEventId());
  }
  self.loop = std::thread([&self] {
    try {
      if (self.fleet) {
        self.runEmbedded();
      } else {
        self.runExternal();
      }
    } catch (const std::exception& error) {
      self.fail(std::string("the run loop stopped: ") + error.what());
    }
  });
  Start start;
  start.session.reset(new ServeSession(std::move(implementation)));
  return start;
}

ServeSession::ServeSession(std::unique_ptr<Implementation> implementation)
    : implementation_(std::move(implementation)) {}

ServeSession::~ServeSession() { stop(); }

void ServeSession::stop() {
  if (!implementation_) return;
  implementation_->stop_requested.store(true);
  if (!implementation_->loop.joinable()) return;
  implementation_->loop.join();
  if (implementation_->options.show_progress && isatty(STDERR_FILENO)) std::fprintf(stderr, "\n");
}

api::MissionService& ServeSession::service() { return *implementation_->gate; }
bool ServeSession::fleetConnected() const { return implementation_->gate->isOpen(); }
bool ServeSession::running() const { return !implementation_->loop_failed.load(); }
std::string ServeSession::failure() const {
  std::lock_guard lock(implementation_->failure_mutex);
  return implementation_->failure;
}
double ServeSession::missionTime() const { return implementation_->mission_time_s.load(); }
const StartupSummary& ServeSession::startup() const { return implementation_->summary; }
std::string ServeSession::metricsPage() const { return implementation_->metrics->page(); }
void ServeSession::onRequest(const api::RequestRecord& record) { implementation_->metrics->onRequest(record); }
void ServeSession::onRefusal(const std::string& reason, int status) {
  implementation_->metrics->onRefusal(reason, status);
}

}  // namespace bondline::service
