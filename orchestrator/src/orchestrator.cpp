#include "bondline/orchestrator/orchestrator.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>

#include "bondline/core/logging.hpp"

namespace bondline::orchestrator {
namespace {

void logTransition(const std::string& mission_id, const behaviors::MissionTransition& transition) {
  logging::logger(logging::Component::orchestrator)
      .info(transition.from.text() + " -> " + transition.to.text() + " at mission time " +
                logging::fixed(transition.time_s) + " s",
            {mission_id, {}});
}

}  // namespace

class Orchestrator::Dispatcher final : public behaviors::SkillDispatcher {
 public:
  Dispatcher(VehicleLink& link, std::uint64_t& next_goal_id) : link_(link), next_goal_id_(next_goal_id) {}
  std::uint64_t nextGoalId() override { return next_goal_id_++; }
  void send(const SkillGoal& goal) override { link_.send(goal); }

 private:
  VehicleLink& link_;
  std::uint64_t& next_goal_id_;
};

Orchestrator::Orchestrator(VehicleLink& link, behaviors::MissionPolicy policy, std::uint64_t first_goal_id)
    : link_(link), policy_(std::move(policy)), next_goal_id_(std::max<std::uint64_t>(1, first_goal_id)),
      dispatcher_(std::make_unique<Dispatcher>(link_, next_goal_id_)) {}

Orchestrator::~Orchestrator() = default;

Orchestrator::MissionSlot* Orchestrator::find(const std::string& mission_id) {
  const auto found = by_id_.find(mission_id);
  return found == by_id_.end() ? nullptr : found->second;
}

const Orchestrator::MissionSlot* Orchestrator::find(const std::string& mission_id) const {
  const auto found = by_id_.find(mission_id);
  return found == by_id_.end() ? nullptr : found->second;
}

std::vector<FieldIssue> Orchestrator::submit(const MissionSpec& spec, double now_s) {
  std::vector<FieldIssue> errors = validateMissionSpec(spec);
  if (find(spec.id)) errors.push_back({"id", "a mission '" + spec.id + "' exists already"});
  if (!errors.empty()) return errors;
  auto created = behaviors::SensorMountMission::create(spec, policy_, *dispatcher_);
  if (!created) return {{"mission", created.message()}};
  auto slot = std::make_unique<MissionSlot>();
  slot->spec = spec;
  slot->mission = std::move(created.value());
  slot->submitted_s = now_s;
  const std::string id = spec.id;
  slot->mission->setTransitionListener([this, id](const behaviors::MissionTransition& transition) {
    logTransition(id, transition);
    if (transition_listener_) transition_listener_({id, transition.time_s, transition.from, transition.to});
  });
  by_id_[id] = slot.get();
  missions_.push_back(std::move(slot));
  startQueued(now_s);
  return {};
}

Status<OrchestratorCode> Orchestrator::adopt(const nlohmann::json& snapshot, double submitted_s) {
  auto restored = behaviors::SensorMountMission::restore(snapshot, *dispatcher_);
  if (!restored) return failure(OrchestratorCode::invalid_input, "the snapshot does not restore: " + restored.message());
  auto slot = std::make_unique<MissionSlot>();
  slot->spec = restored.value()->spec();
  slot->mission = std::move(restored.value());
  slot->started = true;
  slot->submitted_s = submitted_s;
  const std::string id = slot->spec.id;
  if (find(id)) return failure(OrchestratorCode::conflict, "a mission '" + id + "' exists already");
  const std::vector<std::string> held = {slot->spec.sprayer_id, slot->spec.manipulator_id};
  for (const std::string& vehicle : held) {
    if (slot->mission->holdsVehicle(vehicle) && !fleet_.isFree(vehicle)) {
      return failure(OrchestratorCode::conflict, "vehicle '" + vehicle + "' is allocated to mission '" +
                                                 fleet_.find(vehicle)->allocated_to + "'");
    }
  }
  for (const std::string& vehicle : held) {
    if (slot->mission->holdsVehicle(vehicle)) fleet_.allocate(vehicle, id);
  }
  slot->mission->setTransitionListener([this, id](const behaviors::MissionTransition& transition) {
    logTransition(id, transition);
    if (transition_listener_) transition_listener_({id, transition.time_s, transition.from, transition.to});
  });
  // What the vehicles did while no orchestrator was there (an agent that
  // detached on its own after the cure) is in their latest states: the
  // mission reads them before its first advance can fire a deadline the
  // agents have already answered.
  for (const std::string& vehicle : held) {
    const FleetEntry* entry = fleet_.find(vehicle);
    if (entry && entry->state && slot->mission->holdsVehicle(vehicle)) slot->mission->onVehicleState(*entry->state);
  }
  by_id_[id] = slot.get();
  missions_.push_back(std::move(slot));
  return {};
}

void Orchestrator::startQueued(double now_s) {
  for (auto& slot : missions_) {
    if (slot->started || !slot->cancelled_reason.empty()) continue;
    // In order: a later mission never overtakes an earlier one that shares a vehicle.
    if (!fleet_.isFree(slot->spec.sprayer_id) || !fleet_.isFree(slot->spec.manipulator_id)) break;
    fleet_.allocate(slot->spec.sprayer_id, slot->spec.id);
    fleet_.allocate(slot->spec.manipulator_id, slot->spec.id);
    slot->started = true;
    ++left_queue_count_;
    if (const auto started = slot->mission->start(now_s); !started) {
      refusals_.push_back("mission '" + slot->spec.id + "' did not start: " + started.message());
    }
  }
}

Status<OrchestratorCode> Orchestrator::update(double now_s) {
  now_s_ = now_s;
  const LinkInbox inbox = link_.poll();
  for (const VehicleStateMessage& state : inbox.states) fleet_.onState(state, now_s);
  for (const std::string& id : inbox.alive_vehicles) fleet_.onAlive(id);
  for (const std::string& id : inbox.lost_vehicles) fleet_.onLost(id);
  for (auto& slot : missions_) {
    // A finished mission still flies its vehicles home: it is fed until it lets go of both.
    if (!slot->started || slot->released) continue;
    behaviors::SensorMountMission& mission = *slot->mission;
    if (const auto advanced = mission.advance(now_s); !advanced) {
      refusals_.push_back("mission '" + slot->spec.id + "' did not advance: " + advanced.message());
    }
    for (const std::string& id : inbox.lost_vehicles) mission.onVehicleLost(id);
    for (const VehicleStateMessage& state : inbox.states) mission.onVehicleState(state);
    for (const DetectionMessage& detection : inbox.detections) mission.onDetection(detection);
    for (const SkillStatus& status : inbox.statuses) mission.onSkillStatus(status);
  }
  for (auto& slot : missions_) {
    if (!slot->started || slot->released) continue;
    // Each vehicle is free as soon as the mission lets go of it: the sprayer
    // while the manipulator is still curing.
    for (const std::string& vehicle : {slot->spec.sprayer_id, slot->spec.manipulator_id}) {
      const FleetEntry* entry = fleet_.find(vehicle);
      if (entry && entry->allocated_to == slot->spec.id && !slot->mission->holdsVehicle(vehicle)) {
        fleet_.allocate(vehicle, "");
      }
    }
    if (slot->mission->finished() && !slot->mission->holdsVehicle(slot->spec.sprayer_id) &&
        !slot->mission->holdsVehicle(slot->spec.manipulator_id)) {
      fleet_.release(slot->spec.id);
      slot->released = true;
    }
  }
  startQueued(now_s);
  if (refusals_.empty()) return {};
  std::string message;
  for (const std::string& refusal : refusals_) message += (message.empty() ? "" : "; ") + refusal;
  refusals_.clear();
  return failure(OrchestratorCode::machine_refused, message);
}

Status<OrchestratorCode> Orchestrator::command(const std::string& mission_id, const behaviors::MissionCommand& command) {
  MissionSlot* slot = find(mission_id);
  if (!slot) return failure(OrchestratorCode::not_found, "no mission '" + mission_id + "'");
  if (slot->started) {
    // The machine's refusal (a resume while running, an abort after the end)
    // is a conflict with the mission's state.
    const Status<behaviors::BehaviorCode> done = slot->mission->command(command);
    if (!done) return failure(OrchestratorCode::conflict, done.message());
    return {};
  }
  if (command.kind != behaviors::MissionCommandKind::abort) {
    return failure(OrchestratorCode::conflict, "mission '" + mission_id + "' has not started");
  }
  if (!slot->cancelled_reason.empty()) {
    return failure(OrchestratorCode::conflict, "mission '" + mission_id + "' is aborted already");
  }
  slot->cancelled_reason = command.reason.empty() ? "aborted while queued" : command.reason;
  ++left_queue_count_;
  return {};
}

std::vector<std::string> Orchestrator::missionIds() const {
  std::vector<std::string> ids;
  for (const auto& slot : missions_) ids.push_back(slot->spec.id);
  return ids;
}

bool Orchestrator::queued(const std::string& mission_id) const {
  const MissionSlot* slot = find(mission_id);
  return slot && !slot->started && slot->cancelled_reason.empty();
}

std::optional<behaviors::MissionReport> Orchestrator::report(const std::string& mission_id) const {
  const MissionSlot* slot = find(mission_id);
  if (!slot) return std::nullopt;
  if (slot->started) return slot->mission->report();
  return waitingReport(*slot);
}

// A mission still in the queue, or aborted there, as its report says it.
behaviors::MissionReport Orchestrator::waitingReport(const MissionSlot& slot) const {
  behaviors::MissionReport report;
  report.id = slot.spec.id;
  report.now_s = now_s_;
  report.cure.cure_s = slot.spec.cure_s;
  report.cure.remaining_s = slot.spec.cure_s;
  report.state_path = behaviors::MissionState::queued;
  if (!slot.cancelled_reason.empty()) {
    report.state_path = behaviors::MissionState::aborted;
    report.outcome = behaviors::MissionOutcome::aborted;
    report.reason = slot.cancelled_reason;
  }
  return report;
}

std::optional<nlohmann::json> Orchestrator::snapshot(const std::string& mission_id) const {
  const MissionSlot* slot = find(mission_id);
  if (!slot || !slot->started) return std::nullopt;
  return slot->mission->snapshot();
}

bool Orchestrator::allFinished() const {
  return std::all_of(missions_.begin(), missions_.end(), [](const auto& slot) {
    return !slot->cancelled_reason.empty() || (slot->started && slot->released);
  });
}

}  // namespace bondline::orchestrator
