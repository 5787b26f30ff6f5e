#include "fake_mission_service.hpp"

#include <algorithm>

#include "bondline/api/mission_view.hpp"

namespace bondline::testing {

using api::ServiceReply;
using api::ServiceStatus;
using behaviors::MissionOutcome;
using behaviors::MissionState;
using behaviors::MissionStatePath;
using nlohmann::json;

FakeMissionService::FakeMissionService()
    : requests_{SiteCatalog({{"pier-wall", Vector3(6.0, 0.0, 3.0), -Vector3::UnitX(), "pier wall, 3 m up"},
                             {"girder-underside", Vector3(2.0, 0.0, 7.6), Vector3(0.0, -0.3746, -0.9272),
                              "68 degree face"}}),
                "sprayer", "manipulator", {},
                {{"sprayer", VehicleType::sprayer}, {"manipulator", VehicleType::manipulator}},
                std::nullopt} {
  for (const auto& [id, flight_time] : {std::pair{"sprayer", 1500.0}, {"manipulator", 1500.0}}) {
    orchestrator::FleetEntry entry;
    entry.vehicle_id = id;
    entry.health = orchestrator::VehicleHealth::alive;
    entry.last_heard_s = 0.0;
    VehicleStateMessage state;
    state.vehicle_id = id;
    state.remaining_flight_time_s = flight_time;
    state.state_of_charge = 0.95;
    entry.state = state;
    fleet_.push_back(entry);
  }
}

FakeMissionService::Mission* FakeMissionService::find(const std::string& id) {
  const auto found = index_.find(id);
  return found == index_.end() ? nullptr : &missions_[found->second];
}

json FakeMissionService::view(const Mission& mission) const {
  behaviors::MissionReport report = mission.report;
  report.now_s = now_s_;
  return api::missionView({mission.request, report, mission.submitted_s, nullptr});
}

void FakeMissionService::emit(const std::string& mission_id, const std::string& type, json data) {
  // Every change of a mission comes with an event: the cached view is stale.
  if (Mission* mission = find(mission_id)) mission->cached_view.clear();
  const std::uint64_t id = events_.empty() ? 1 : events_.back().id + 1;
  events_.push_back({id, mission_id, type, now_s_, std::move(data)});
}

void FakeMissionService::transition(Mission& mission, MissionStatePath to) {
  const MissionStatePath from = mission.report.state_path;
  mission.report.state_path = to;
  auto& phases = mission.report.phases;
  const bool new_phase = to.phase() && mission.report.outcome == MissionOutcome::in_progress &&
                         (phases.empty() || phases.back().phase != *to.phase());
  if (new_phase) {
    if (!phases.empty() && !phases.back().end_s) phases.back().end_s = now_s_;
    phases.push_back({*to.phase(), now_s_, std::nullopt});
  }
  emit(mission.report.id, "mission.state", {{"from", from.text()}, {"to", to.text()}});
}

// Missions start in submission order, one at a time (the benchmark submits
// hundreds of thousands: no scans of the whole list).
void FakeMissionService::startNextQueued() {
  if (active_ != SIZE_MAX) {
    const behaviors::MissionReport& report = missions_[active_].report;
    if (report.outcome == MissionOutcome::in_progress && report.state_path != MissionState::queued) return;
  }
  for (; queue_cursor_ < missions_.size(); ++queue_cursor_) {
    Mission& mission = missions_[queue_cursor_];
    if (mission.report.state_path == MissionState::queued && mission.report.outcome == MissionOutcome::in_progress) {
      active_ = queue_cursor_++;
      transition(mission, MissionState::preflight);
      return;
    }
  }
  active_ = SIZE_MAX;
}

ServiceReply FakeMissionService::submit(const json& request) {
  std::lock_guard lock(mutex_);
  const std::string generated = "m-" + std::to_string(missions_.size() + 1);
  api::ParsedMissionRequest parsed = api::readMissionRequest(request, requests_);
  if (parsed.spec.id.empty()) parsed.spec.id = generated;
  const json normalized = api::missionRequestJson(parsed.spec, parsed.site_name);
  if (parsed.errors.empty()) {
    if (auto error = orchestrator::checkCureFitsFlightTime(parsed.spec, fleet_[1].state->remaining_flight_time_s, policy_)) {
      parsed.errors.push_back(*error);
    }
  }
  if (!parsed.errors.empty()) {
    return ServiceReply::failure(ServiceStatus::invalid, "the mission request has invalid fields", parsed.errors);
  }
  if (find(parsed.spec.id)) {
    return ServiceReply::failure(ServiceStatus::conflict, "a mission '" + parsed.spec.id + "' exists already");
  }
  Mission mission;
  mission.request = normalized;
  mission.submitted_s = now_s_;
  mission.report.id = parsed.spec.id;
  mission.report.state_path = MissionState::queued;
  mission.report.cure.cure_s = parsed.spec.cure_s;
  mission.report.cure.remaining_s = parsed.spec.cure_s;
  mission.report.vehicles = {{parsed.spec.sprayer_id, VehicleType::sprayer, behaviors::DutyStage::in_mission},
                             {parsed.spec.manipulator_id, VehicleType::manipulator, behaviors::DutyStage::in_mission}};
  index_[parsed.spec.id] = missions_.size();
  missions_.push_back(std::move(mission));
  ++mutations_;
  emit(parsed.spec.id, "mission.submitted", {{"request", normalized}});
  startNextQueued();
  return ServiceReply::success(view(missions_.back()), ServiceStatus::created);
}

ServiceReply FakeMissionService::list(const std::string& state_filter) {
  std::lock_guard lock(mutex_);
  json missions = json::array();
  const auto filter = api::StateFilter::parse(state_filter);
  if (!filter) return ServiceReply::failure(ServiceStatus::invalid, "unknown state filter");
  for (const Mission& mission : missions_) {
    if (filter->matches(mission.report.state_path, mission.report.outcome)) {
      missions.push_back(api::missionSummary(view(mission)));
    }
  }
  return ServiceReply::success({{"missions", std::move(missions)}});
}

ServiceReply FakeMissionService::get(const std::string& mission_id) {
  std::lock_guard lock(mutex_);
  Mission* mission = find(mission_id);
  if (!mission) return ServiceReply::failure(ServiceStatus::not_found, "no mission '" + mission_id + "'");
  if (mission->cached_view.empty()) mission->cached_view = view(*mission).dump();
  return ServiceReply::serialized(mission->cached_view);
}

ServiceReply FakeMissionService::command(const std::string& mission_id, const behaviors::MissionCommand& command) {
  std::lock_guard lock(mutex_);
  Mission* mission = find(mission_id);
  if (!mission) return ServiceReply::failure(ServiceStatus::not_found, "no mission '" + mission_id + "'");
  switch (command.kind) {
    case behaviors::MissionCommandKind::pause: return pause(*mission);
    case behaviors::MissionCommandKind::resume: return resume(*mission);
    case behaviors::MissionCommandKind::abort: return abort(*mission, command.reason);
  }
  return ServiceReply::failure(ServiceStatus::conflict, "unknown command");
}

ServiceReply FakeMissionService::pause(Mission& mission_record) {
  Mission* mission = &mission_record;
  const std::string& mission_id = mission->report.id;
  behaviors::MissionReport& report = mission->report;
  if (report.outcome != MissionOutcome::in_progress) {
    return ServiceReply::failure(ServiceStatus::conflict, "cannot pause: the mission has ended");
  }
  if (report.state_path == MissionState::queued) {
    return ServiceReply::failure(ServiceStatus::conflict, "cannot pause: still queued");
  }
  if (report.state_path == MissionState::paused) {
    return ServiceReply::failure(ServiceStatus::conflict, "cannot pause: paused already");
  }
  report.paused_in = report.state_path;
  report.pauses.push_back({report.state_path, now_s_, std::nullopt});
  emit(mission_id, "mission.command", {{"command", "pause"}});
  transition(*mission, MissionState::paused);
  ++mutations_;
  return ServiceReply::success(view(*mission));
}

ServiceReply FakeMissionService::resume(Mission& mission_record) {
  Mission* mission = &mission_record;
  const std::string& mission_id = mission->report.id;
  behaviors::MissionReport& report = mission->report;
  if (report.state_path != MissionState::paused || !report.paused_in) {
    return ServiceReply::failure(ServiceStatus::conflict, "cannot resume: the mission is " + report.state_path.text() +
                                                              ", not paused");
  }
  const MissionStatePath back = *report.paused_in;
  report.paused_in.reset();
  if (!report.pauses.empty()) report.pauses.back().end_s = now_s_;
  emit(mission_id, "mission.command", {{"command", "resume"}});
  transition(*mission, back);
  ++mutations_;
  return ServiceReply::success(view(*mission));
}

ServiceReply FakeMissionService::abort(Mission& mission_record, const std::string& reason) {
  Mission* mission = &mission_record;
  const std::string& mission_id = mission->report.id;
  if (mission->report.outcome != MissionOutcome::in_progress) {
    return ServiceReply::failure(ServiceStatus::conflict,
                                 std::string("cannot abort: the mission has ended (") +
                                     behaviors::missionOutcomeName(mission->report.outcome) + ")");
  }
  emit(mission_id, "mission.command", {{"command", "abort"}, {"reason", reason}});
  transition(*mission, MissionState::aborted);
  mission->report.outcome = MissionOutcome::aborted;
  mission->report.reason = reason;
  emit(mission_id, "mission.finished", {{"outcome", "aborted"}, {"reason", reason}});
  ++mutations_;
  startNextQueued();
  return ServiceReply::success(view(*mission));
}

api::EventPage FakeMissionService::events(const std::string& mission_id, std::uint64_t after_id, std::size_t limit) {
  std::lock_guard lock(mutex_);
  api::EventPage page;
  const Mission* mission = nullptr;
  if (!mission_id.empty()) {
    mission = find(mission_id);
    if (!mission) {
      page.found = false;
      return page;
    }
  }
  auto next = std::upper_bound(events_.begin(), events_.end(), after_id,
                               [](std::uint64_t id, const api::MissionEvent& event) { return id < event.id; });
  for (; next != events_.end() && page.events.size() < limit; ++next) {
    if (mission_id.empty() || next->mission_id == mission_id) page.events.push_back(*next);
  }
  if (mission && mission->report.outcome != MissionOutcome::in_progress) {
    page.complete = std::none_of(next, events_.end(),
                                 [&](const api::MissionEvent& event) { return event.mission_id == mission_id; });
  }
  return page;
}

ServiceReply FakeMissionService::fleet() {
  std::lock_guard lock(mutex_);
  json vehicles = json::array();
  for (const auto& entry : fleet_) vehicles.push_back(api::vehicleView(entry));
  return ServiceReply::success({{"vehicles", std::move(vehicles)}});
}

ServiceReply FakeMissionService::vehicle(const std::string& vehicle_id) {
  std::lock_guard lock(mutex_);
  for (const auto& entry : fleet_) {
    if (entry.vehicle_id == vehicle_id) return ServiceReply::success(api::vehicleView(entry));
  }
  return ServiceReply::failure(ServiceStatus::not_found, "no vehicle '" + vehicle_id + "'");
}

ServiceReply FakeMissionService::health() {
  std::lock_guard lock(mutex_);
  return ServiceReply::success({{"status", "ok"}, {"time_s", now_s_}, {"missions", missions_.size()}});
}

void FakeMissionService::moveTo(const std::string& mission_id, MissionStatePath state_path) {
  std::lock_guard lock(mutex_);
  if (Mission* mission = find(mission_id)) transition(*mission, state_path);
}

void FakeMissionService::setCureRemaining(const std::string& mission_id, double remaining_s) {
  std::lock_guard lock(mutex_);
  Mission* mission = find(mission_id);
  if (!mission) return;
  mission->report.cure.start_s = mission->report.cure.start_s.value_or(now_s_);
  mission->report.cure.remaining_s = remaining_s;
  emit(mission_id, "mission.progress",
       {{"state", mission->report.state_path.text()}, {"cure_s", mission->report.cure.cure_s}, {"cure_remaining_s", remaining_s}});
}

void FakeMissionService::finish(const std::string& mission_id, MissionOutcome outcome, const std::string& reason) {
  std::lock_guard lock(mutex_);
  Mission* mission = find(mission_id);
  if (!mission) return;
  transition(*mission, outcome == MissionOutcome::completed ? MissionState::completed
                       : outcome == MissionOutcome::aborted ? MissionState::aborted
                                                            : MissionState::failed);
  if (!mission->report.phases.empty()) mission->report.phases.back().end_s = now_s_;
  mission->report.outcome = outcome;
  mission->report.reason = reason;
  for (auto& vehicle : mission->report.vehicles) vehicle.stage = behaviors::DutyStage::landed;
  emit(mission_id, "mission.finished", {{"outcome", behaviors::missionOutcomeName(outcome)}, {"reason", reason}});
  startNextQueued();
}

void FakeMissionService::emitServiceEvents(int count) {
  std::lock_guard lock(mutex_);
  for (int i = 0; i < count; ++i) emit("", "service.tick", {{"n", i}});
}

void FakeMissionService::setTime(double now_s) {
  std::lock_guard lock(mutex_);
  now_s_ = now_s;
  for (Mission& mission : missions_) mission.cached_view.clear();
}

int FakeMissionService::mutations() const {
  std::lock_guard lock(mutex_);
  return mutations_;
}

std::size_t FakeMissionService::missionCount() const {
  std::lock_guard lock(mutex_);
  return missions_.size();
}

std::uint64_t FakeMissionService::lastEventId() const {
  std::lock_guard lock(mutex_);
  return events_.empty() ? 0 : events_.back().id;
}

}  // namespace bondline::testing
