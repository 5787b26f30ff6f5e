#include "mission_run.hpp"

#include <algorithm>
#include <chrono>
#include <optional>
#include <thread>

#include "bondline/behaviors/mission_policy.hpp"
#include "bondline/bus/bus_participant.hpp"
#include "bondline/core/clock.hpp"
#include "bondline/bus/bus_vehicle_link.hpp"
#include "bondline/orchestrator/orchestrator.hpp"
#include "bondline/runner/mission_measurement.hpp"
#include "bondline/runner/simulated_fleet.hpp"
#include "plot_writer.hpp"

namespace bondline::runner {
namespace {

constexpr double kSettleAfterEnd = 2.0;  // s of simulation time after everything ended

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

struct MissionDriver::Implementation {
  Implementation(const ScenarioParameters& given, const bus::BusDomain& domain, SimulatedFleet& simulated)
      : scenario(given),
        fleet(simulated),
        participant(domain, bus::ParticipantOptions{"bondline-orchestrator"}),
        link(participant),
        orchestrator(link, scenario.mission_policy) {
    std::vector<std::string> problems;
    specs = missionSpecs(scenario, problems);
    cures.resize(specs.size());
    impacts.resize(specs.size());
    windows.resize(specs.size());
    submitted.assign(specs.size(), false);
  }

  const ScenarioParameters& scenario;
  SimulatedFleet& fleet;
  bus::BusParticipant participant;
  bus::BusVehicleLink link;
  orchestrator::Orchestrator orchestrator;
  std::vector<MissionSpec> specs;
  std::vector<CureForceStatistics> cures;
  std::vector<ImpactWatch> impacts;
  // What of the world is each mission's: opened when it leaves the queue,
  // closed when it ends, so queued missions are measured each on its own.
  std::vector<std::optional<MissionTruthWindow>> windows;
  std::vector<bool> submitted;
  std::vector<std::string> submit_problems;
  // What the missions' machines refused (each distinct message once): in a
  // run on one clock nothing should be, so the run fails with it.
  std::vector<std::string> refusals;
  std::optional<double> ended_at_s;
};

MissionDriver::MissionDriver(const ScenarioParameters& scenario, const bus::BusDomain& domain, SimulatedFleet& fleet)
    : implementation_(std::make_unique<Implementation>(scenario, domain, fleet)) {}

MissionDriver::~MissionDriver() = default;

bool MissionDriver::awaitDiscovery(double timeout_s) {
  Implementation& self = *implementation_;
  const SteadyClock wall;
  while (wall.nowSeconds() < timeout_s) {
    if (self.fleet.agentsConnected() && self.link.matchedAgents() >= static_cast<int>(self.fleet.agentCount())) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

void MissionDriver::exchange(double now_s) {
  Implementation& self = *implementation_;
  for (std::size_t i = 0; i < self.specs.size(); ++i) {
    if (self.submitted[i] || now_s < self.scenario.missions[i].submit_at_s) continue;
    self.submitted[i] = true;
    for (const auto& error : self.orchestrator.submit(self.specs[i], now_s)) {
      self.submit_problems.push_back("missions." + self.specs[i].id + "." + error.text());
    }
  }
  self.link.setTime(now_s);
  if (const auto updated = self.orchestrator.update(now_s); !updated) {
    if (std::find(self.refusals.begin(), self.refusals.end(), updated.message()) == self.refusals.end()) {
      self.refusals.push_back(updated.message());
    }
  }
  for (std::size_t i = 0; i < self.specs.size(); ++i) {
    const auto mission = self.orchestrator.report(self.specs[i].id);
    if (!mission) continue;
    std::optional<MissionTruthWindow>& window = self.windows[i];
    if (!window && mission->state_path != behaviors::MissionState::queued) {
      window = missionTruthWindowFromNow(self.fleet, self.specs[i].manipulator_id);
    }
    if (window && mission->outcome != behaviors::MissionOutcome::in_progress) closeMissionTruthWindow(self.fleet, *window);
    self.impacts[i].sample(self.fleet, self.fleet.indexOf(self.specs[i].manipulator_id), surfacePhase(mission->state_path));
    if (mission->state_path != behaviors::MissionState::cure_hold) continue;
    self.cures[i].sample(self.fleet, self.fleet.indexOf(self.specs[i].manipulator_id), self.specs[i].normal,
                         self.fleet.exchangePeriodSeconds());
  }
}

bool MissionDriver::done(double now_s) {
  Implementation& self = *implementation_;
  const bool all_submitted = std::all_of(self.submitted.begin(), self.submitted.end(), [](bool s) { return s; });
  if (!all_submitted || !self.orchestrator.allFinished()) return false;
  if (!self.ended_at_s) self.ended_at_s = now_s;
  return now_s - *self.ended_at_s >= kSettleAfterEnd;
}

std::string MissionDriver::progress() const {
  std::string text;
  for (const auto& spec : implementation_->specs) {
    const auto mission = implementation_->orchestrator.report(spec.id);
    if (!mission) continue;
    text += " | " + spec.id + ": " + mission->state_path.text();
    if (mission->state_path.in(behaviors::MissionPhase::cure)) {
      text += ' ';
      text += std::to_string(static_cast<int>(mission->cure.remaining_s));
      text += " s left";
    }
  }
  return text;
}

std::vector<MissionRunReport> MissionDriver::reports(double end_s, std::vector<std::string>& problems) const {
  const Implementation& self = *implementation_;
  problems.insert(problems.end(), self.submit_problems.begin(), self.submit_problems.end());
  problems.insert(problems.end(), self.refusals.begin(), self.refusals.end());
  std::vector<MissionRunReport> entries;
  for (std::size_t i = 0; i < self.specs.size(); ++i) {
    MissionRunReport entry;
    entry.id = self.specs[i].id;
    const auto mission = self.orchestrator.report(self.specs[i].id);
    if (mission) {
      entry.outcome = behaviors::missionOutcomeName(mission->outcome);
      entry.reason = mission->reason;
      for (const auto& phase : mission->phases) {
        entry.phases.push_back(
            PhaseSpan{behaviors::missionPhaseName(phase.phase), phase.start_s, phase.end_s.value_or(end_s)});
      }
      entry.cure.contact_lost_count = mission->cure.contact_lost_count;
      entry.cure.outside_resin_window_s = mission->cure.outside_resin_window_s;
      entry.cure.outside_resin_window_agent_s = mission->cure.outside_resin_window_agent_s;
      entry.cure.min_face_overlap = mission->cure.min_face_overlap;
      entry.blob_estimate_m = mission->results.blob_position;
      entry.blob_normal = mission->results.blob_normal;
      entry.blob_radius_m = mission->results.blob_radius_m;
      entry.release_face_overlap = mission->results.release_face_overlap;
    } else {
      entry.outcome = "failed";
      entry.reason = "never submitted";
    }
    self.cures[i].writeTo(entry.cure, self.specs[i].force_n);
    entry.max_impact_n = self.impacts[i].maximum();
    entry.max_impact_by_phase_n = self.impacts[i].byPhase();
    measureMissionTruth(self.fleet, self.specs[i].manipulator_id, self.specs[i].normal, entry,
                        self.windows[i].value_or(MissionTruthWindow{}));
    if (entry.outcome != "completed") problems.push_back(entry.id + " " + entry.outcome + ": " + entry.reason);
    if (entry.bond != "formed") problems.push_back(entry.id + ": bond " + entry.bond + " (" + entry.bond_reason + ")");
    entries.push_back(entry);
  }
  return entries;
}

std::vector<std::string> MissionDriver::writeCurePlots(const std::string& directory) const {
  std::vector<std::string> files;
  for (const auto& spec : implementation_->specs) {
    const auto mission = implementation_->orchestrator.report(spec.id);
    if (!mission || !mission->cure.start_s) continue;
    for (const std::string& plot :
         writeCurePlot(directory, spec.id, spec.manipulator_id, *mission->cure.start_s, spec.force_n)) {
      files.push_back(plot);
    }
  }
  return files;
}

}  // namespace bondline::runner
