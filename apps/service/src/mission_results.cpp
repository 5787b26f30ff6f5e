#include "mission_results.hpp"


#include "result_posting.hpp"
#include "bondline/runner/simulated_fleet.hpp"

namespace bondline::service {

using nlohmann::json;

MissionResults::MissionResults(orchestrator::MissionDesk& desk, runner::SimulatedFleet& fleet,
                               const ScenarioParameters& scenario, std::uint64_t after_event_id)
    : desk_(desk), fleet_(fleet), scenario_(scenario), last_event_id_(after_event_id) {}

MissionResults::Followed& MissionResults::follow(const std::string& mission_id) {
  const auto found = missions_.find(mission_id);
  if (found != missions_.end()) return found->second;
  Followed& followed = missions_[mission_id];
  if (const std::optional<orchestrator::MissionRecord> record = desk_.record(mission_id)) {
    followed.manipulator_id = record->spec.manipulator_id;
    followed.normal = record->spec.normal;
  }
  return followed;
}

void MissionResults::update(double now_s, double dt_s) {
  using orchestrator::MissionEventType;
  for (;;) {
    const orchestrator::MissionEventPage page = desk_.events("", last_event_id_, 256);
    for (const orchestrator::MissionLogEvent& event : page.events) {
      last_event_id_ = event.id;
      if (event.mission_id.empty()) continue;
      if (event.type == MissionEventType::state) {
        Followed& followed = follow(event.mission_id);
        followed.curing = event.to == behaviors::MissionState::cure_hold;
        followed.surface_phase = runner::surfacePhase(event.to);
        if (!followed.window && event.to != behaviors::MissionState::queued) {
          followed.window = runner::missionTruthWindowFromNow(fleet_, followed.manipulator_id);
        }
      } else if (event.type == MissionEventType::finished) {
        Followed& followed = follow(event.mission_id);
        followed.curing = false;
        followed.surface_phase.reset();
        followed.finished_s = now_s;
        if (followed.window) runner::closeMissionTruthWindow(fleet_, *followed.window);
      }
    }
    if (page.events.size() < 256) break;
  }
  for (auto& [id, followed] : missions_) {
    if (!followed.finished_s) followed.impact.sample(fleet_, fleet_.indexOf(followed.manipulator_id), followed.surface_phase);
    if (followed.curing) followed.cure.sample(fleet_, fleet_.indexOf(followed.manipulator_id), followed.normal, dt_s);
  }
  for (auto entry = missions_.begin(); entry != missions_.end();) {
    Followed& followed = entry->second;
    if (followed.finished_s && now_s - *followed.finished_s >= kSettleAfterFinish) {
      post(entry->first, followed);
      entry = missions_.erase(entry);
    } else {
      ++entry;
    }
  }
}

bool MissionResults::measuring() const {
  for (const auto& [id, followed] : missions_) {
    if (followed.curing || followed.finished_s) return true;
  }
  return false;
}

void MissionResults::post(const std::string& mission_id, Followed& followed) {
  runner::MissionRunReport entry;
  entry.id = mission_id;
  const std::optional<orchestrator::MissionRecord> record = desk_.record(mission_id);
  followed.cure.writeTo(entry.cure, record ? record->spec.force_n : 0.0);
  entry.max_impact_n = followed.impact.maximum();
  entry.max_impact_by_phase_n = followed.impact.byPhase();
  if (record) {
    entry.cure.contact_lost_count = record->report.cure.contact_lost_count;
    entry.blob_estimate_m = record->report.results.blob_position;
    entry.blob_normal = record->report.results.blob_normal;
    entry.blob_radius_m = record->report.results.blob_radius_m;
    entry.release_face_overlap = record->report.results.release_face_overlap;
    entry.cure.outside_resin_window_s = record->report.cure.outside_resin_window_s;
    entry.cure.outside_resin_window_agent_s = record->report.cure.outside_resin_window_agent_s;
    entry.cure.min_face_overlap = record->report.cure.min_face_overlap;
  }
  runner::measureMissionTruth(fleet_, followed.manipulator_id, followed.normal, entry,
                              followed.window.value_or(runner::MissionTruthWindow{}));
  // The view has the outcome, reason and phases already; the result is what was measured.
  json result = json::parse(runner::missionReportJson(entry).dump());
  for (const char* key : {"id", "outcome", "reason", "phases"}) result.erase(key);
  if (!entry.sensor_position_m) {
    // No sensor of this mission to measure: no placement, no orientation.
    for (const char* key : {"placement_error_m", "placement_depth_m", "orientation_dot", "orientation_dot_given_normal"}) {
      result[key] = nullptr;
    }
  }
  if (postMissionResult(desk_, mission_id, std::move(result))) ++posted_;
}

}  // namespace bondline::service
