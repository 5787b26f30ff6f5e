#include <nlohmann/json.hpp>

#include <cmath>

#include "bondline/runner/mission_measurement.hpp"
#include "bondline/runner/scenario_run.hpp"

namespace bondline::runner {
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
    entry["agent_tick_wall_us"] = {{"p50", vehicle.agent_tick_wall_us.p50_us},
                                   {"p99", vehicle.agent_tick_wall_us.p99_us},
                                   {"max", vehicle.agent_tick_wall_us.max_us},
                                   {"mean", vehicle.agent_tick_wall_us.mean_us},
                                   {"count", vehicle.agent_tick_wall_us.count}};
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
