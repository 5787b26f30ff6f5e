#include "truth_record_results.hpp"

#include <algorithm>

#include "result_posting.hpp"

namespace bondline::service {

using nlohmann::json;

namespace {

json point(const std::optional<Vector3>& p) { return p ? json{p->x(), p->y(), p->z()} : json(nullptr); }
json number(const std::optional<double>& value) { return value ? json(*value) : json(nullptr); }

}  // namespace

TruthRecordResults::TruthRecordResults(orchestrator::MissionDesk& desk, std::uint64_t after_event_id)
    : desk_(desk), last_event_id_(after_event_id) {}

void TruthRecordResults::onRecord(const SensorTruthMessage& record) {
  std::uint32_t& heard = releases_heard_[record.vehicle_id];
  heard = std::max(heard, record.release_index + 1);
  records_[{record.vehicle_id, record.release_index}] = record;
}

TruthRecordResults::Followed& TruthRecordResults::follow(const std::string& mission_id) {
  const auto found = missions_.find(mission_id);
  if (found != missions_.end()) return found->second;
  Followed& followed = missions_[mission_id];
  if (const std::optional<orchestrator::MissionRecord> record = desk_.record(mission_id)) {
    followed.manipulator_id = record->spec.manipulator_id;
    followed.normal = record->spec.normal;
  }
  return followed;
}

void TruthRecordResults::update(double now_s) {
  using orchestrator::MissionEventType;
  for (;;) {
    const orchestrator::MissionEventPage page = desk_.events("", last_event_id_, 256);
    for (const orchestrator::MissionLogEvent& event : page.events) {
      last_event_id_ = event.id;
      if (event.mission_id.empty()) continue;
      if (event.type == MissionEventType::state && event.to != behaviors::MissionState::queued) {
        Followed& followed = follow(event.mission_id);
        if (!followed.release_index) followed.release_index = releases_heard_[followed.manipulator_id];
      } else if (event.type == MissionEventType::finished) {
        follow(event.mission_id).finished_s = now_s;
      }
    }
    if (page.events.size() < 256) break;
  }
  for (auto entry = missions_.begin(); entry != missions_.end();) {
    const Followed& followed = entry->second;
    const SensorTruthMessage* record = nullptr;
    if (followed.release_index) {
      const auto found = records_.find({followed.manipulator_id, *followed.release_index});
      if (found != records_.end()) record = &found->second;
    }
    if (followed.finished_s && (record || now_s - *followed.finished_s >= kWaitForRecord)) {
      post(entry->first, followed, record);
      entry = missions_.erase(entry);
    } else {
      ++entry;
    }
  }
}

void TruthRecordResults::post(const std::string& mission_id, const Followed& followed,
                              const SensorTruthMessage* record) {
  json result;
  result["measured_by"] = "the sim's truth record (bondline_sensor_truth)";
  const std::optional<orchestrator::MissionRecord> mission = desk_.record(mission_id);
  result["blob_estimate_m"] = point(mission ? mission->report.results.blob_position : std::nullopt);
  result["blob_normal"] = point(mission ? mission->report.results.blob_normal : std::nullopt);
  if (!record) {
    result["bond"] = "failed";
    result["bond_reason"] = "no truth record of a sensor released in this mission";
    for (const char* key : {"sensor", "sensor_position_m", "face", "placement_error_m", "placement_depth_m",
                            "orientation_dot", "orientation_dot_given_normal", "paint_centroid_m"}) {
      result[key] = nullptr;
    }
  } else {
    result["bond"] = record->bond_formed ? "formed" : "failed";
    if (!record->bond_reason.empty()) result["bond_reason"] = record->bond_reason;
    result["sensor"] = record->sensor.empty() ? json(nullptr) : json(record->sensor);
    result["sensor_position_m"] = point(record->position);
    result["face"] = record->face >= 0 ? json(record->face) : json(nullptr);
    result["placement_error_m"] = number(record->placement_error_m);
    result["placement_depth_m"] = number(record->placement_depth_m);
    result["orientation_dot"] = number(record->orientation_dot);
    result["orientation_dot_given_normal"] = -record->axis.dot(followed.normal.normalized());
    result["paint_centroid_m"] = point(record->paint_centroid);
    result["measured_at_s"] = record->time_s;  // the sim's clock
  }
  if (postMissionResult(desk_, mission_id, std::move(result))) ++posted_;
}

}  // namespace bondline::service
