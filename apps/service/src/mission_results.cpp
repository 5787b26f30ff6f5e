#include "mission_results.hpp"

#include <cstdio>

#include "bondline/runner/simulated_fleet.hpp"

namespace bondline::service {

using nlohmann::json;

MissionResults::MissionResults(api::OrchestratorMissionService& service, runner::SimulatedFleet& fleet,
                               const ScenarioParameters& scenario, std::uint64_t after_event_id)
    : service_(service), fleet_(fleet), scenario_(scenario), last_event_id_(after_event_id) {}

MissionResults::Followed& MissionResults::follow(const std::string& mission_id) {
  const auto found = missions_.find(mission_id);
  if (found != missions_.end()) return found->second;
  Followed& followed = missions_[mission_id];
  const json view = service_.get(mission_id).bodyJson();
  const json request = view.value("request", json::object());
  followed.manipulator_id = request.value("manipulator", "");
  const json site = request.value("site", json::object());
  if (site.is_object() && site.contains("normal") && site["normal"].is_array() && site["normal"].size() == 3) {
    followed.normal = Vector3(site["normal"][0].get<double>(), site["normal"][1].get<double>(),
                              site["normal"][2].get<double>());
  }
  return followed;
}

void MissionResults::update(double now_s, double dt_s) {
  for (;;) {
    const api::EventPage page = service_.events("", last_event_id_, 256);
    for (const api::MissionEvent& event : page.events) {
      last_event_id_ = event.id;
      if (event.mission_id.empty()) continue;
      if (event.type == "mission.state") {
        Followed& followed = follow(event.mission_id);
        const std::string to = event.data.value("to", "");
        followed.curing = to == "cure/hold";
        if (!followed.window && to != "queued") {
          followed.window = runner::missionTruthWindowFromNow(fleet_, followed.manipulator_id);
        }
      } else if (event.type == "mission.finished") {
        Followed& followed = follow(event.mission_id);
        followed.curing = false;
        followed.finished_s = now_s;
      }
    }
    if (page.events.size() < 256) break;
  }
  for (auto& [id, followed] : missions_) {
    if (followed.curing) followed.cure.sample(fleet_, fleet_.indexOf(followed.manipulator_id), dt_s);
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

void MissionResults::post(const std::string& mission_id, Followed& followed) {
  const json view = service_.get(mission_id).bodyJson();
  runner::MissionRunReport entry;
  entry.id = mission_id;
  followed.cure.writeTo(entry.cure);
  entry.cure.contact_lost_count = view.value("cure", json::object()).value("contact_lost_count", 0);
  const json results = view.value("results", json::object());
  const auto vector = [](const json& value) -> std::optional<Vector3> {
    if (!value.is_array() || value.size() != 3) return std::nullopt;
    return Vector3(value[0].get<double>(), value[1].get<double>(), value[2].get<double>());
  };
  entry.blob_estimate_m = vector(results.value("blob_position", json()));
  entry.blob_normal = vector(results.value("blob_normal", json()));
  runner::measureMissionTruth(fleet_, scenario_, followed.manipulator_id, followed.normal, entry,
                              followed.window.value_or(runner::MissionTruthWindow{}));
  // The view has the outcome, reason and phases already; the result is what was measured.
  json result = json::parse(runner::missionReportJson(entry).dump());
  for (const char* key : {"id", "outcome", "reason", "phases"}) result.erase(key);
  if (!entry.sensor_position_m) {
    // No sensor of this mission to measure: no placement, no orientation.
    result["placement_error_m"] = nullptr;
    result["orientation_dot"] = nullptr;
  }
  const api::ServiceReply reply = service_.setMissionResult(mission_id, result);
  if (reply.status != api::ServiceStatus::ok) {
    std::fprintf(stderr, "bondline serve: the result of %s was not recorded: %s\n", mission_id.c_str(),
                 reply.message.c_str());
    return;
  }
  ++posted_;
}

}  // namespace bondline::service
