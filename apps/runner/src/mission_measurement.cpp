#include "bondline/runner/mission_measurement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "bondline/agents/skills/skill_agent.hpp"
#include "bondline/runner/simulated_fleet.hpp"
#include "pressing_force.hpp"
#include "bondline/sim/paint_map.hpp"
#include "bondline/sim/scene_raycaster.hpp"
#include "bondline/sim/world.hpp"

namespace bondline::runner {

void CureForceStatistics::sample(SimulatedFleet& fleet, std::size_t manipulator_index, const Vector3& surface_normal,
                                 double dt_s) {
  if (manipulator_index >= fleet.agentCount()) return;
  const sim::SimulatedVehicle& vehicle = fleet.world().vehicle(manipulator_index);
  if (!vehicle.parameters().arm) return;
  const double tool_weight_n =
      toolWeightNewtons(*vehicle.parameters().arm, vehicle.truth(), fleet.world().parameters().gravity);
  add(-pressingForce(vehicle.truth(), tool_weight_n).dot(surface_normal.normalized()), dt_s);
}

void CureForceStatistics::add(double force_n, double dt_s) {
  sum_ += force_n;
  squares_ += force_n * force_n;
  minimum_ = std::min(minimum_, force_n);
  maximum_ = std::max(maximum_, force_n);
  ++samples_;
  seconds_ += dt_s;
}

void CureForceStatistics::writeTo(CureReport& cure, double reference_force_n) const {
  cure.force_reference_n = reference_force_n;
  if (samples_ > 0) {
    const double mean = sum_ / static_cast<double>(samples_);
    cure.force_mean_n = mean;
    cure.force_std_n = std::sqrt(std::max(0.0, squares_ / static_cast<double>(samples_) - mean * mean));
    cure.force_min_n = minimum_;
    cure.force_max_n = maximum_;
    cure.force_error_n = mean - reference_force_n;
    cure.force_error_pct = reference_force_n > 0.0 ? 100.0 * cure.force_error_n / reference_force_n : 0.0;
  }
  cure.cure_s = seconds_;
}

void ImpactWatch::sample(SimulatedFleet& fleet, std::size_t manipulator_index,
                         std::optional<behaviors::MissionPhase> phase) {
  // Only the mission at the surface reads and clears the peak (another one of
  // the same manipulator may be queued); its first read clears what the
  // flight before left there, and the read as it leaves the surface counts
  // the last period.
  if (manipulator_index >= fleet.agentCount() || (!phase && !previous_)) {
    previous_.reset();
    return;
  }
  sim::SimulatedVehicle& vehicle = fleet.world().vehicle(manipulator_index);
  if (previous_) {
    using behaviors::MissionPhase;
    const double peak = vehicle.truth().peak_tool_force_n;
    double* slot = *previous_ == MissionPhase::approach  ? &by_phase_.approach
                   : *previous_ == MissionPhase::contact ? &by_phase_.contact
                   : *previous_ == MissionPhase::cure    ? &by_phase_.cure
                                                         : &by_phase_.detach;
    *slot = std::max(*slot, peak);
    maximum_ = std::max(maximum_, peak);
  }
  vehicle.clearPeakToolForce();
  previous_ = phase;
}

std::optional<behaviors::MissionPhase> surfacePhase(const behaviors::MissionStatePath& path) {
  using behaviors::MissionPhase;
  const std::optional<MissionPhase> phase = path.phase();
  if (phase == MissionPhase::approach || phase == MissionPhase::contact || phase == MissionPhase::cure ||
      phase == MissionPhase::detach) {
    return phase;
  }
  return std::nullopt;
}

namespace {

std::size_t sensorsReleasedBy(const sim::World& world, const std::string& vehicle_id) {
  std::size_t count = 0;
  for (const sim::ReleasedSensorTruth& sensor : world.releasedSensors()) count += sensor.vehicle_id == vehicle_id;
  return count;
}

// Mass-weighted centre of the cells whose resin first arrived in [since_s, until_s].
std::optional<Vector3> paintCentroidBetween(const sim::PaintMap& paint, double since_s, double until_s) {
  Vector3 moment = Vector3::Zero();
  double mass = 0.0;
  for (std::size_t face = 0; face < paint.faces().size(); ++face) {
    if (!paint.hasPaint(static_cast<int>(face))) continue;
    const sim::SceneFace& geometry = paint.faces()[face];
    paint.forEachCell(static_cast<int>(face), [&](const sim::FacePoint& centre, const sim::PaintCell& cell) {
      if (cell.mass_kg <= 0.0F || cell.first_deposit_s < since_s || cell.first_deposit_s > until_s) return;
      moment += static_cast<double>(cell.mass_kg) * geometry.pointAt(centre);
      mass += static_cast<double>(cell.mass_kg);
    });
  }
  if (!(mass > 0.0)) return std::nullopt;
  return Vector3(moment / mass);
}

// The face a released sensor is on: the one its bond record names, else the
// nearest (a sensor that fell or was let go in the air).
int faceOfSensor(const sim::SceneRaycaster& scene, const sim::ReleasedSensorTruth& sensor, const Vector3& contact_face) {
  if (sensor.bond.face >= 0 && static_cast<std::size_t>(sensor.bond.face) < scene.faces().size()) return sensor.bond.face;
  const std::optional<sim::NearestFace> nearest = scene.nearestFace(contact_face);
  return nearest ? nearest->face : -1;
}

}  // namespace

MissionTruthWindow missionTruthWindowFromNow(SimulatedFleet& fleet, const std::string& manipulator_id) {
  MissionTruthWindow window;
  sim::World& world = fleet.world();
  window.sensors_released_before = sensorsReleasedBy(world, manipulator_id);
  if (world.paint().revision() > 0) window.paint_since_s = world.timeSeconds();
  return window;
}

void closeMissionTruthWindow(SimulatedFleet& fleet, MissionTruthWindow& window) {
  if (!window.paint_until_s) window.paint_until_s = fleet.world().timeSeconds();
}

void measureMissionTruth(SimulatedFleet& fleet, const std::string& manipulator_id,
                         const Vector3& normal, MissionRunReport& entry, const MissionTruthWindow& window) {
  sim::World& world = fleet.world();
  const std::optional<Vector3> paint_centroid =
      window.paint_since_s || window.paint_until_s
          ? paintCentroidBetween(world.paint(), window.paint_since_s.value_or(-std::numeric_limits<double>::infinity()),
                                 window.paint_until_s.value_or(std::numeric_limits<double>::infinity()))
          : world.paint().centroid();
  entry.paint_centroid_m = paint_centroid;
  entry.bond = "failed";
  const std::size_t manipulator = fleet.indexOf(manipulator_id);
  if (manipulator >= fleet.agentCount()) {
    entry.bond_reason = "no vehicle '" + manipulator_id + "' in the world";
    return;
  }
  if (const skills::ContactSession* session = fleet.agent(manipulator).executor().contactSession()) {
    if (const auto estimate = session->stiffness.estimate()) entry.stiffness = stiffnessMeasurement(*estimate);
  }
  // This mission's sensor: the first its manipulator let go of after the
  // window opened (the ground crew loads a new one once it has landed, so a
  // later mission's sensor follows it in the list).
  const std::vector<sim::ReleasedSensorTruth> released = world.releasedSensors();
  const sim::ReleasedSensorTruth* sensor = nullptr;
  std::size_t seen = 0;
  for (const sim::ReleasedSensorTruth& candidate : released) {
    if (candidate.vehicle_id != manipulator_id) continue;
    if (seen++ == window.sensors_released_before) {
      sensor = &candidate;
      break;
    }
  }
  if (!sensor) {
    entry.bond_reason = "the sensor was never released in this mission";
    return;
  }
  entry.bond = sensor->bond.state == sim::BondState::formed ? "formed" : "failed";
  entry.bond_reason = sensor->bond.reason;
  const Vector3 axis = sensor->pose.orientation * Vector3::UnitX();
  const Vector3 face_centre = sensor->contactFaceCentre();
  entry.sensor = sensor->sensor.name;
  entry.sensor_position_m = face_centre;
  entry.orientation_dot_given_normal = -axis.dot(normal.normalized());
  entry.face = faceOfSensor(world.scene(), *sensor, face_centre);
  // Scored against the face the sensor is on; with no face at all (an empty
  // scene), against the given normal.
  const Vector3 face_normal = entry.face >= 0 ? world.scene().face(entry.face).normal : Vector3(normal.normalized());
  entry.orientation_dot = -axis.dot(face_normal);
  if (entry.face >= 0) entry.placement_depth_m = -(face_centre - world.scene().face(entry.face).center).dot(face_normal);
  if (paint_centroid) {
    const Vector3 offset = face_centre - *paint_centroid;
    entry.placement_error_m = (offset - offset.dot(face_normal) * face_normal).norm();
  }
}

StiffnessMeasurement stiffnessMeasurement(const contact::SurfaceStiffnessEstimate& estimate) {
  StiffnessMeasurement measured;
  measured.kind = estimate.resolved ? "estimate" : "lower_bound";
  measured.stiffness_n_per_m = estimate.stiffness_n_per_m;
  measured.lower_bound_n_per_m = estimate.lower_bound_n_per_m;
  measured.upper_bound_n_per_m = estimate.upper_bound_n_per_m;
  measured.settled = estimate.settled;
  measured.pressed_depth_m = estimate.travel_m;
  measured.pressed_depth_std_m = estimate.travel_std_m;
  return measured;
}

nlohmann::ordered_json stiffnessJson(const StiffnessMeasurement& stiffness) {
  const auto finite = [](double value) {
    return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
  };
  return {{"kind", stiffness.kind},
          {"stiffness_n_per_m", finite(stiffness.stiffness_n_per_m)},
          {"lower_bound_n_per_m", finite(stiffness.lower_bound_n_per_m)},
          {"upper_bound_n_per_m", finite(stiffness.upper_bound_n_per_m)},
          {"settled", stiffness.settled},
          {"pressed_depth_m", finite(stiffness.pressed_depth_m)},
          {"pressed_depth_std_m", finite(stiffness.pressed_depth_std_m)}};
}

nlohmann::ordered_json missionReportJson(const MissionRunReport& mission) {
  nlohmann::ordered_json entry;
  entry["id"] = mission.id;
  entry["outcome"] = mission.outcome;
  entry["reason"] = mission.reason;
  entry["phases"] = nlohmann::ordered_json::array();
  for (const PhaseSpan& phase : mission.phases) {
    entry["phases"].push_back({{"name", phase.name}, {"start_s", phase.start_s}, {"end_s", phase.end_s}});
  }
  entry["placement_error_m"] = mission.placement_error_m;
  entry["placement_depth_m"] = mission.placement_depth_m;
  entry["orientation_dot"] = mission.orientation_dot;
  entry["orientation_dot_given_normal"] = mission.orientation_dot_given_normal;
  entry["face"] = mission.face >= 0 ? nlohmann::ordered_json(mission.face) : nlohmann::ordered_json(nullptr);
  entry["bond"] = mission.bond;
  if (!mission.bond_reason.empty()) entry["bond_reason"] = mission.bond_reason;
  const auto point = [](const std::optional<Vector3>& p) {
    return p ? nlohmann::ordered_json{p->x(), p->y(), p->z()} : nlohmann::ordered_json(nullptr);
  };
  entry["paint_centroid_m"] = point(mission.paint_centroid_m);
  entry["blob_estimate_m"] = point(mission.blob_estimate_m);
  entry["blob_normal"] = point(mission.blob_normal);
  const auto optional = [](const std::optional<double>& value) {
    return value ? nlohmann::ordered_json(*value) : nlohmann::ordered_json(nullptr);
  };
  entry["blob_radius_m"] = optional(mission.blob_radius_m);
  entry["release_face_overlap"] = optional(mission.release_face_overlap);
  entry["sensor_position_m"] = point(mission.sensor_position_m);
  entry["max_impact_n"] = mission.max_impact_n;
  entry["max_impact_by_phase_n"] = {{"approach", mission.max_impact_by_phase_n.approach},
                                    {"contact", mission.max_impact_by_phase_n.contact},
                                    {"cure", mission.max_impact_by_phase_n.cure},
                                    {"detach", mission.max_impact_by_phase_n.detach}};
  entry["sensor"] = mission.sensor.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(mission.sensor);
  entry["cure"] = {{"force_mean_n", mission.cure.force_mean_n}, {"force_std_n", mission.cure.force_std_n},
                   {"force_min_n", mission.cure.force_min_n},   {"force_max_n", mission.cure.force_max_n},
                   {"contact_lost_count", mission.cure.contact_lost_count},
                   {"outside_resin_window_s", mission.cure.outside_resin_window_s},
                   {"outside_resin_window_agent_s", mission.cure.outside_resin_window_agent_s},
                   {"min_face_overlap", optional(mission.cure.min_face_overlap)}, {"cure_s", mission.cure.cure_s},
                   {"force_reference_n", mission.cure.force_reference_n},
                   {"force_error_n", mission.cure.force_error_n},
                   {"force_error_pct", mission.cure.force_error_pct}};
  // The agent's own measurement of the surface in the cure's hold (null: none).
  entry["stiffness"] = mission.stiffness ? stiffnessJson(*mission.stiffness) : nlohmann::ordered_json(nullptr);
  return entry;
}

}  // namespace bondline::runner
