#include "service_metrics.hpp"

#include <cmath>

#include "bondline/behaviors/mission_state.hpp"
#include "bondline/core/logging.hpp"

namespace bondline::service {
namespace {

using behaviors::MissionState;
using behaviors::MissionStatePath;

// Mission time: phases last from a fraction of a second (preflight) to an
// hour (the longest cure a request may ask for).
const std::vector<double> kPhaseBounds{0.5, 1, 2, 5, 10, 20, 30, 60, 120, 300, 600, 1200, 1800, 3600};
// Wall time: a GET is tens of microseconds, a submit with its journal commit milliseconds.
const std::vector<double> kRequestBounds{0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005, 0.01,
                                         0.025,  0.05,    0.1,    0.25,  0.5,    1.0,  2.5};
// Wall time: an fsync'd SQLite commit, a millisecond or a few on a disk, more under load.
const std::vector<double> kCommitBounds{0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005, 0.01,
                                        0.025,  0.05,    0.1,    0.25,  0.5,    1.0};
constexpr double kRateWindowWall_s = 1.0;

const logging::Logger kLog(logging::Component::api);

// Every state a mission can show, queued to interrupted (not_started never leaves the process).
std::vector<std::string> allStateTexts() {
  std::vector<std::string> texts;
  for (int state = static_cast<int>(MissionState::queued); state <= static_cast<int>(MissionState::interrupted);
       ++state) {
    texts.push_back(MissionStatePath(static_cast<MissionState>(state)).text());
  }
  return texts;
}

}  // namespace

ServiceMetrics::ServiceMetrics(double since_mission_time_s)
    : missions_(registry_.gauge("bondline_missions", "Missions by state (the state machine's path, e.g. cure/hold)",
                                {"state"})),
      phase_durations_(registry_.histogram(
          "bondline_mission_phase_duration_seconds",
          "Mission time each finished phase of a mission lasted (counted once the phase has ended)", {"phase"},
          kPhaseBounds)),
      cure_force_(registry_.gauge("bondline_cure_force_newtons",
                                  "Pressing force of a mission in its cure: the manipulator's filtered force along "
                                  "the site normal",
                                  {"mission", "vehicle"})),
      cure_force_reference_(registry_.gauge("bondline_cure_force_reference_newtons",
                                            "The force the mission asked for (force_n), during its cure",
                                            {"mission", "vehicle"})),
      cure_force_error_(registry_.gauge("bondline_cure_force_error_newtons",
                                        "Cure force minus its reference, during the cure", {"mission", "vehicle"})),
      battery_(registry_.gauge("bondline_vehicle_battery_state_of_charge_ratio",
                               "State of charge the vehicle last reported, 0..1 (its battery model)", {"vehicle"})),
      flight_time_left_(registry_.gauge("bondline_vehicle_flight_time_remaining_seconds",
                                        "Flight time left the vehicle last reported", {"vehicle"})),
      vehicle_health_(registry_.gauge("bondline_vehicle_health",
                                      "1 for the vehicle's liveliness (alive, lost, unknown), 0 for the others",
                                      {"vehicle", "health"})),
      last_heard_(registry_.gauge("bondline_vehicle_last_heard_mission_time_seconds",
                                  "Mission time of the vehicle's latest state", {"vehicle"})),
      requests_(registry_.counter("bondline_http_requests_total", "HTTP requests answered, by route template and status",
                                  {"method", "route", "status"})),
      refusals_(registry_.counter("bondline_http_refusals_total",
                                  "Connections and requests the HTTP server refused itself before any route, by "
                                  "reason (connection_limit, header_too_large, host_missing, ...) and status",
                                  {"reason", "status"})),
      request_durations_(registry_.histogram("bondline_http_request_duration_seconds",
                                             "Wall time the router took to answer a request", {"method", "route"},
                                             kRequestBounds)),
      commits_(registry_.counter("bondline_journal_commits_total", "Journal commits, stored or failed", {"result"})),
      commit_durations_(registry_.histogram("bondline_journal_commit_duration_seconds",
                                            "Wall time a caller waited for a journal commit (durable on return)", {},
                                            kCommitBounds)),
      real_time_factor_(registry_.gauge("bondline_simulation_real_time_factor",
                                        "Simulated (agent) seconds per wall second over the last second or more")),
      mission_time_(registry_.gauge("bondline_mission_time_seconds", "The service's mission time")),
      since_mission_time_s_(since_mission_time_s) {
  registry_.addCollector([this] { collect(); });
}

void ServiceMetrics::onRequest(const api::RequestRecord& record) {
  requests_.increment({record.method, record.route, std::to_string(record.status)});
  request_durations_.observe({record.method, record.route}, record.seconds);
  if (kLog.enabled(logging::Level::debug)) {
    kLog.debug(record.method + " " + record.route + " " + std::to_string(record.status) + " in " +
               logging::fixed(record.seconds * 1e3, 3) + " ms");
  }
}

void ServiceMetrics::onRefusal(const std::string& reason, int status) {
  refusals_.increment({reason, std::to_string(status)});
  if (kLog.enabled(logging::Level::debug)) kLog.debug("refused (" + reason + ") with " + std::to_string(status));
}

void ServiceMetrics::onCommit(std::chrono::nanoseconds waited, bool stored) {
  commits_.increment({stored ? "stored" : "failed"});
  commit_durations_.observe({}, std::chrono::duration<double>(waited).count());
}

void ServiceMetrics::onSimulationTime(double simulation_s, double wall_s) {
  std::lock_guard lock(rate_mutex_);
  if (!rate_window_start_) {
    rate_window_start_ = {simulation_s, wall_s};
    return;
  }
  const auto [start_simulation_s, start_wall_s] = *rate_window_start_;
  if (wall_s - start_wall_s < kRateWindowWall_s) return;
  real_time_factor_.set({}, (simulation_s - start_simulation_s) / (wall_s - start_wall_s));
  rate_window_start_ = {simulation_s, wall_s};
}

void ServiceMetrics::collect() {
  if (!desk_) return;
  const std::vector<orchestrator::MissionRecord> records = desk_->records();
  const std::vector<orchestrator::FleetEntry> fleet = desk_->fleet();
  mission_time_.set({}, desk_->health().now_s);

  std::map<std::string, double> by_state;
  for (const std::string& text : allStateTexts()) by_state[text] = 0.0;
  cure_force_.clear();
  cure_force_reference_.clear();
  cure_force_error_.clear();
  for (const orchestrator::MissionRecord& record : records) {
    const behaviors::MissionReport& report = record.report;
    by_state[report.state_path.text()] += 1.0;
    for (std::size_t i = 0; i < report.phases.size(); ++i) {
      const behaviors::PhaseRecord& phase = report.phases[i];
      if (!phase.end_s || *phase.end_s < since_mission_time_s_) continue;
      if (!counted_phases_.emplace(record.id, i).second) continue;
      phase_durations_.observe({behaviors::missionPhaseName(phase.phase)}, *phase.end_s - phase.start_s);
    }
    if (!record.live || !report.state_path.in(behaviors::MissionPhase::cure)) continue;
    const std::string& manipulator = record.spec.manipulator_id;
    for (const orchestrator::FleetEntry& entry : fleet) {
      if (entry.vehicle_id != manipulator || !entry.state) continue;
      // Along the normal: the part of the measured force that presses on the surface.
      const double pressing_n = std::abs(entry.state->filtered_force_world.dot(record.spec.normal.normalized()));
      cure_force_.set({record.id, manipulator}, pressing_n);
      cure_force_reference_.set({record.id, manipulator}, record.spec.force_n);
      cure_force_error_.set({record.id, manipulator}, pressing_n - record.spec.force_n);
    }
  }
  for (const auto& [state, count] : by_state) missions_.set({state}, count);

  battery_.clear();
  flight_time_left_.clear();
  vehicle_health_.clear();
  last_heard_.clear();
  for (const orchestrator::FleetEntry& entry : fleet) {
    for (const auto health : {orchestrator::VehicleHealth::alive, orchestrator::VehicleHealth::lost,
                              orchestrator::VehicleHealth::unknown}) {
      vehicle_health_.set({entry.vehicle_id, orchestrator::vehicleHealthName(health)}, entry.health == health ? 1 : 0);
    }
    if (!entry.state) continue;  // nothing reported yet: no battery figure to show
    battery_.set({entry.vehicle_id}, entry.state->state_of_charge);
    flight_time_left_.set({entry.vehicle_id}, entry.state->remaining_flight_time_s);
    last_heard_.set({entry.vehicle_id}, entry.last_heard_s);
  }
}

}  // namespace bondline::service
