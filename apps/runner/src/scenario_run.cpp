#include "bondline/runner/scenario_run.hpp"

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>

#include "bondline/agents/vehicle_agent.hpp"
#include "bondline/core/clock.hpp"
#include "bondline/runner/mission_measurement.hpp"
#include "bondline/sim/world.hpp"
#include "contact_statistics.hpp"
#include "mission_run.hpp"
#include "detection_statistics.hpp"
#include "plot_writer.hpp"
#include "pressing_force.hpp"
#include "telemetry_writer.hpp"

namespace bondline::runner {
namespace {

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

class ProgressLine {
 public:
  explicit ProgressLine(bool enabled) : enabled_(enabled && isatty(STDERR_FILENO)) {}
  void show(const std::string& text) {
    if (!enabled_) return;
    std::fprintf(stderr, "\r\033[K%s", text.c_str());
    std::fflush(stderr);
    shown_ = true;
  }
  ~ProgressLine() {
    if (shown_) std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_;
  bool shown_ = false;
};

}  // namespace

RunReport runScenario(const ScenarioParameters& scenario, const RunOptions& options) {
  if (!scenario.missions.empty()) return runMissionScenario(scenario, options);
  const SteadyClock wall_clock;
  sim::World world(scenario.world, scenario.seed);
  std::vector<std::unique_ptr<VehicleAgent>> agents;
  std::vector<std::unique_ptr<TelemetryWriter>> telemetry;
  std::vector<TrackingStatistics> statistics(scenario.vehicles.size());
  std::vector<std::unique_ptr<ContactStatistics>> contact_statistics(scenario.vehicles.size());
  std::vector<std::unique_ptr<DetectionStatistics>> detection_statistics(scenario.vehicles.size());
  RunReport report;
  report.scenario = scenario.name;

  const bool write_files = !options.output_directory.empty();
  if (write_files) std::filesystem::create_directories(options.output_directory);
  for (const VehicleSetup& setup : scenario.vehicles) {
    sim::SimulatedVehicle& vehicle = world.addVehicle(setup.vehicle, setup.start_position, setup.start_yaw);
    agents.push_back(std::make_unique<VehicleAgent>(vehicle, setup, scenario.world.gravity));
    if (agents.back()->contactMission()) {
      contact_statistics[agents.size() - 1] = std::make_unique<ContactStatistics>(setup, scenario.world);
    }
    if (agents.back()->perception()) {
      detection_statistics[agents.size() - 1] = std::make_unique<DetectionStatistics>(setup.vehicle.id);
    }
    if (write_files) {
      const std::string name = "telemetry_" + setup.vehicle.id + ".csv";
      const double tool_weight =
          setup.vehicle.arm ? toolWeightNewtons(*setup.vehicle.arm, scenario.world.gravity) : 0.0;
      telemetry.push_back(std::make_unique<TelemetryWriter>(
          options.output_directory + "/" + name, setup.vehicle.arm.has_value(),
          setup.contact.has_value() && setup.vehicle.arm.has_value(), setup.vehicle.airframe.rotors.size(), tool_weight));
      report.files.push_back(name);
    }
  }

  const std::int64_t telemetry_period_ns = secondsToNanoseconds(1.0 / scenario.telemetry_rate_hz);
  std::int64_t next_telemetry_ns = 0;
  const std::int64_t limit_ns = secondsToNanoseconds(scenario.max_duration_s);
  ProgressLine progress(options.show_progress);
  double next_progress_wall = 0.0;
  bool all_finished = false;
  const std::int64_t pacing_interval_steps =
      std::max<std::int64_t>(1, static_cast<std::int64_t>(std::lround(0.01 / scenario.world.step_s)));
  std::int64_t step_count = 0;

  while (world.clock().nowNanoseconds() < limit_ns) {
    const double time_s = world.timeSeconds();
    for (std::size_t i = 0; i < agents.size(); ++i) {
      agents[i]->update(time_s);
      if (detection_statistics[i]) {
        detection_statistics[i]->observe(agents[i]->perceptionReports(), *agents[i]->perception(), world.paint());
      }
    }
    world.step();
    const std::int64_t now_ns = world.clock().nowNanoseconds();
    for (std::size_t i = 0; i < agents.size(); ++i) {
      if (contact_statistics[i]) {
        contact_statistics[i]->observe(world.timeSeconds(), world.vehicle(i).truth(), *agents[i]->contactMission());
      }
    }

    if (now_ns >= next_telemetry_ns) {
      next_telemetry_ns += telemetry_period_ns;
      for (std::size_t i = 0; i < agents.size(); ++i) {
        const sim::VehicleTruth& truth = world.vehicle(i).truth();
        const flight::RouteCommand& command = agents[i]->lastCommand();
        statistics[i].max_tilt = std::max(statistics[i].max_tilt, tiltAngle(truth.pose.orientation));
        if (command.tracking) {
          statistics[i].add((truth.pose.position - command.setpoint.translation.position).norm());
        }
        if (write_files) telemetry[i]->write(world.timeSeconds(), *agents[i], truth);
      }
      all_finished = std::all_of(agents.begin(), agents.end(), [](const auto& agent) { return agent->finished(); });
      if (all_finished) break;
    }
    // Pacing and progress are checked every 10 ms of simulation time.
    if (++step_count % pacing_interval_steps == 0) {
      const double wall = wall_clock.nowSeconds();
      if (options.real_time_factor > 0.0) {
        const double ahead = world.timeSeconds() / options.real_time_factor - wall;
        if (ahead > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(ahead));
      }
      if (wall >= next_progress_wall) {
        next_progress_wall = wall + 0.25;
        char text[512];
        int written = std::snprintf(text, sizeof text, "[%s] t = %.1f s of at most %.0f s, %.0fx real time",
                                    scenario.name.c_str(), world.timeSeconds(), scenario.max_duration_s,
                                    world.timeSeconds() / std::max(wall, 1e-9));
        for (const auto& agent : agents) {
          if (written < 0 || written >= static_cast<int>(sizeof text)) break;
          written += std::snprintf(text + written, sizeof text - static_cast<std::size_t>(written), " | %s: %s",
                                   agent->id().c_str(), agent->phaseName());
        }
        progress.show(text);
      }
    }
  }

  report.sim_time_s = world.timeSeconds();
  report.wall_time_s = wall_clock.nowSeconds();
  report.real_time_factor = report.sim_time_s / std::max(report.wall_time_s, 1e-9);
  std::vector<std::string> problems;
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const sim::VehicleTruth& truth = world.vehicle(i).truth();
    VehicleReport vehicle;
    vehicle.id = agents[i]->id();
    vehicle.type = toString(scenario.vehicles[i].vehicle.type);
    vehicle.final_phase = agents[i]->phaseName();
    vehicle.tracking_rms_m = statistics[i].rms();
    vehicle.max_tracking_error_m = statistics[i].max_error;
    vehicle.max_tilt_rad = statistics[i].max_tilt;
    vehicle.energy_j = truth.energy_used_j;
    vehicle.remaining_flight_time_s = truth.battery.remaining_flight_time_s;
    vehicle.collisions = truth.collisions;
    vehicle.finished = agents[i]->finished();
    if (contact_statistics[i]) {
      vehicle.contact = contact_statistics[i]->finish(*agents[i]->contactMission());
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
    if (!vehicle.finished) problems.push_back(vehicle.id + " did not finish its route (" + vehicle.final_phase + ")");
    if (vehicle.collisions > 0) problems.push_back(vehicle.id + " collided " + std::to_string(vehicle.collisions) + " time(s)");
    if (truth.battery.remaining_energy_j <= 0.0) problems.push_back(vehicle.id + " ran out of battery");
    report.vehicles.push_back(vehicle);
  }
  report.outcome = problems.empty() ? "completed" : "failed";
  for (std::size_t i = 0; i < problems.size(); ++i) report.reason += (i ? "; " : "") + problems[i];

  if (write_files) {
    telemetry.clear();  // flush before plotting
    for (std::size_t i = 0; i < agents.size(); ++i) {
      if (!detection_statistics[i]) continue;
      for (const std::string& file :
           detection_statistics[i]->writeFiles(options.output_directory, scenario.name, options.write_plots)) {
        report.files.push_back(file);
      }
    }
    if (options.write_plots) {
      std::vector<std::string> ids;
      for (const auto& agent : agents) ids.push_back(agent->id());
      for (const std::string& plot : writeFlightPlots(options.output_directory, scenario, ids)) {
        report.files.push_back(plot);
      }
      for (std::size_t i = 0; i < agents.size(); ++i) {
        const auto& contact = report.vehicles[i].contact;
        if (!contact) continue;
        for (const std::string& plot :
             writeForcePlot(options.output_directory, scenario.name, agents[i]->id(),
                            contact->contact_made ? std::optional<double>(contact->contact_time_s) : std::nullopt)) {
          report.files.push_back(plot);
        }
      }
    }
  }
  return report;
}

namespace {

nlohmann::ordered_json contactJson(const ContactReport& contact) {
  nlohmann::ordered_json json;
  const auto finite = [](double value) { return std::isfinite(value) ? nlohmann::ordered_json(value) : nullptr; };
  json["surface"] = contact.surface;
  json["contact_made"] = contact.contact_made;
  if (!contact.failure.empty()) json["failure"] = contact.failure;
  json["force_ref_n"] = contact.force_ref_n;
  json["force_mean_n"] = contact.force_mean_n;
  json["force_mean_error_pct"] = contact.force_mean_error_pct;
  json["force_std_n"] = contact.force_std_n;
  json["force_min_n"] = contact.force_min_n;
  json["force_max_n"] = contact.force_max_n;
  json["settling_time_s"] = contact.settling_time_s;
  json["overshoot_pct"] = contact.overshoot_pct;
  json["contact_lost_count"] = contact.contact_lost_count;
  json["contact_time_s"] = contact.contact_time_s;
  json["hold_s"] = contact.hold_s;
  json["orientation_dot"] = contact.orientation_dot;
  json["contact_point_error_m"] = contact.contact_point_error_m;
  json["stiffness_true_n_per_m"] = contact.stiffness_true_n_per_m;
  json["stiffness_effective_n_per_m"] = finite(contact.stiffness_effective_n_per_m);
  json["stiffness_estimate_n_per_m"] = finite(contact.stiffness_estimate_n_per_m);
  json["stiffness_estimate_kind"] =
      contact.stiffness_estimate_kind.empty() ? nlohmann::ordered_json(nullptr)
                                              : nlohmann::ordered_json(contact.stiffness_estimate_kind);
  json["stiffness_lower_bound_n_per_m"] = finite(contact.stiffness_lower_bound_n_per_m);
  json["stiffness_upper_bound_n_per_m"] = finite(contact.stiffness_upper_bound_n_per_m);
  json["stiffness_settled"] = contact.stiffness_settled;
  json["compliance_m_per_n"] = finite(contact.compliance_m_per_n);
  json["compliance_std_m_per_n"] = finite(contact.compliance_std_m_per_n);
  json["pressed_depth_m"] = finite(contact.pressed_depth_m);
  json["pressed_depth_std_m"] = finite(contact.pressed_depth_std_m);
  json["kappa_m_per_n"] = contact.kappa_m_per_n;
  json["uav_normal_travel_m"] = contact.uav_normal_travel_m;
  json["arm_joint_travel_rad"] = contact.arm_joint_travel_rad;
  return json;
}

nlohmann::ordered_json detectionJson(const DetectionReport& detection) {
  const auto optionalNumber = [](const std::optional<double>& value) {
    return value && std::isfinite(*value) ? nlohmann::ordered_json(*value) : nlohmann::ordered_json(nullptr);
  };
  const auto optionalPoint = [](const std::optional<Vector3>& point) {
    return point ? nlohmann::ordered_json{point->x(), point->y(), point->z()} : nlohmann::ordered_json(nullptr);
  };
  nlohmann::ordered_json json;
  json["frames"] = detection.frames;
  json["detected_frames"] = detection.detected_frames;
  json["rmse_m"] = optionalNumber(detection.rmse_m);
  json["normal_error_deg"] = optionalNumber(detection.normal_error_deg);
  json["blob_center_truth_m"] = optionalPoint(detection.truth_m);
  json["blob_center_estimate_m"] = optionalPoint(detection.estimate_m);
  json["time_per_frame_ms"] = detection.time_per_frame_ms;
  return json;
}

}  // namespace

std::string toJson(const RunReport& report) {
  nlohmann::ordered_json json;
  json["scenario"] = report.scenario;
  json["outcome"] = report.outcome;
  if (!report.reason.empty()) json["reason"] = report.reason;
  json["sim_time_s"] = report.sim_time_s;
  json["wall_time_s"] = report.wall_time_s;
  json["real_time_factor"] = report.real_time_factor;
  json["vehicles"] = nlohmann::ordered_json::array();
  for (const VehicleReport& vehicle : report.vehicles) {
    nlohmann::ordered_json entry;
    entry["id"] = vehicle.id;
    entry["type"] = vehicle.type;
    entry["tracking_rms_m"] = vehicle.tracking_rms_m;
    entry["max_tracking_error_m"] = vehicle.max_tracking_error_m;
    entry["max_tilt_rad"] = vehicle.max_tilt_rad;
    entry["energy_j"] = vehicle.energy_j;
    entry["remaining_flight_time_s"] = vehicle.remaining_flight_time_s;
    entry["collisions"] = vehicle.collisions;
    entry["final_phase"] = vehicle.final_phase;
    if (vehicle.contact) {
      entry["contact"] = contactJson(*vehicle.contact);
      if (!json.contains("contact")) json["contact"] = entry["contact"];
    }
    json["vehicles"].push_back(entry);
  }
  if (!report.missions.empty()) {
    json["missions"] = nlohmann::ordered_json::array();
    for (const MissionRunReport& mission : report.missions) json["missions"].push_back(missionReportJson(mission));
  }
  if (report.detection) json["detection"] = detectionJson(*report.detection);
  json["files"] = report.files;
  return json.dump(2);
}

}  // namespace bondline::runner
