#include "bondline/runner/sensor_truth_recorder.hpp"

#include "bondline/runner/mission_measurement.hpp"
#include "bondline/runner/simulated_fleet.hpp"
#include "bondline/sim/world.hpp"

namespace bondline::runner {

std::vector<SensorTruthMessage> SensorTruthRecorder::update(SimulatedFleet& fleet) {
  const double now = fleet.timeSeconds();
  const std::vector<sim::ReleasedSensorTruth> released = fleet.world().releasedSensors();
  std::map<std::string, std::uint32_t> counted;
  for (const sim::ReleasedSensorTruth& sensor : released) {
    const std::uint32_t index = counted[sensor.vehicle_id]++;
    if (index < noticed_[sensor.vehicle_id]) continue;
    noticed_[sensor.vehicle_id] = index + 1;
    const auto last = last_release_s_.find(sensor.vehicle_id);
    pending_.push_back({sensor.vehicle_id, index, now,
                        last == last_release_s_.end() ? std::nullopt : std::optional<double>(last->second)});
    last_release_s_[sensor.vehicle_id] = now;
  }
  std::vector<SensorTruthMessage> measured;
  for (auto pending = pending_.begin(); pending != pending_.end();) {
    if (now - pending->released_s < settle_s_) {
      ++pending;
      continue;
    }
    // The sensor's own axis stands in for the mission's normal, which the sim
    // does not know: only the given-normal figure depends on it, and the
    // service computes that one from `axis` itself.
    const sim::ReleasedSensorTruth* sensor = nullptr;
    std::uint32_t seen = 0;
    for (const sim::ReleasedSensorTruth& candidate : released) {
      if (candidate.vehicle_id == pending->vehicle_id && seen++ == pending->release_index) sensor = &candidate;
    }
    const Vector3 axis = sensor ? Vector3(sensor->pose.orientation * Vector3::UnitX()) : Vector3(Vector3::UnitX());
    MissionRunReport entry;
    MissionTruthWindow window;
    window.sensors_released_before = pending->release_index;
    window.paint_since_s = pending->paint_since_s.value_or(0.0);
    window.paint_until_s = pending->released_s;
    measureMissionTruth(fleet, pending->vehicle_id, -axis, entry, window);
    SensorTruthMessage message;
    message.vehicle_id = pending->vehicle_id;
    message.release_index = pending->release_index;
    message.time_s = now;
    message.sensor = entry.sensor;
    message.bond_formed = entry.bond == "formed";
    message.bond_reason = entry.bond_reason;
    message.position = entry.sensor_position_m.value_or(Vector3::Zero());
    message.axis = axis;
    message.face = entry.face;
    if (entry.sensor_position_m) {
      message.orientation_dot = entry.orientation_dot;
      if (entry.face >= 0) message.placement_depth_m = entry.placement_depth_m;
      if (entry.paint_centroid_m) message.placement_error_m = entry.placement_error_m;
    }
    message.paint_centroid = entry.paint_centroid_m;
    measured.push_back(std::move(message));
    pending = pending_.erase(pending);
  }
  return measured;
}

}  // namespace bondline::runner
