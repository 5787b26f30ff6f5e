#pragma once
// What `bondline serve` shows at GET /metrics (docs/API.md lists every
// family): missions by state, phase durations, the cure force and its error,
// the fleet's batteries and liveliness, the HTTP requests, the journal's
// commit latency and the simulation's real-time factor.
//
// Counted as they happen: requests (the router's hook), journal commits (the
// journal's observer), the real-time factor (the run loop). Read at scrape
// time from the desk: missions, phases, the cure, the fleet.
#include <chrono>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <utility>

#include "bondline/api/metrics_registry.hpp"
#include "bondline/api/router.hpp"
#include "bondline/orchestrator/mission_desk.hpp"

namespace bondline::service {

class ServiceMetrics {
 public:
  // Phases that ended before `since_mission_time_s` (before this process
  // started, shown again from the journal) are not counted again.
  explicit ServiceMetrics(double since_mission_time_s);
  ServiceMetrics(const ServiceMetrics&) = delete;
  ServiceMetrics& operator=(const ServiceMetrics&) = delete;

  // The desk to read at scrape time; set once, before the HTTP server starts.
  void watch(const orchestrator::MissionDesk& desk) { desk_ = &desk; }

  void onRequest(const api::RequestRecord& record);
  // A refusal the HTTP server answered itself, before any route (connection
  // limit, header too large, bad framing, ...): bondline_http_refusals_total.
  void onRefusal(const std::string& reason, int status);
  void onCommit(std::chrono::nanoseconds waited, bool stored);
  // The run loop's simulation (or agent) time against its wall time; the
  // factor is taken over windows of at least a second of wall time.
  void onSimulationTime(double simulation_s, double wall_s);

  std::string page() const { return registry_.render(); }

 private:
  void collect();

  api::MetricsRegistry registry_;
  api::GaugeFamily& missions_;
  api::HistogramFamily& phase_durations_;
  api::GaugeFamily& cure_force_;
  api::GaugeFamily& cure_force_reference_;
  api::GaugeFamily& cure_force_error_;
  api::GaugeFamily& battery_;
  api::GaugeFamily& flight_time_left_;
  api::GaugeFamily& vehicle_health_;
  api::GaugeFamily& last_heard_;
  api::CounterFamily& requests_;
  api::CounterFamily& refusals_;
  api::HistogramFamily& request_durations_;
  api::CounterFamily& commits_;
  api::HistogramFamily& commit_durations_;
  api::GaugeFamily& real_time_factor_;
  api::GaugeFamily& mission_time_;

  const orchestrator::MissionDesk* desk_ = nullptr;
  double since_mission_time_s_;
  std::set<std::pair<std::string, std::size_t>> counted_phases_;  // (mission, phase index); collect() only

  std::mutex rate_mutex_;
  std::optional<std::pair<double, double>> rate_window_start_;  // (simulation s, wall s)
};

}  // namespace bondline::service
