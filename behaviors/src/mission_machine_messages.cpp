// Incoming messages: facts are recorded here (what a vehicle last said, what its
// goal last reported) before the table decides anything; stale and foreign
// messages stop here. Also the vehicles' return flights, which run beside the
// mission's own steps.
#include <cmath>

#include "bondline/core/logging.hpp"
#include "mission_machine.hpp"

namespace bondline::behaviors::detail {

VehicleContext* MissionMachine::vehicleById(const std::string& id) {
  if (id == context_.sprayer.id) return &context_.sprayer;
  if (id == context_.manipulator.id) return &context_.manipulator;
  return nullptr;
}

SkillGoal MissionMachine::goalFor(const VehicleContext& vehicle, SkillKind kind) const {
  SkillGoal goal;
  goal.vehicle_id = vehicle.id;
  goal.kind = kind;
  goal.target = spec_.target;
  goal.normal = normal_;
  goal.force_n = (kind == SkillKind::contact || kind == SkillKind::hold) ? spec_.force_n : 0.0;
  return goal;
}

SkillGoal MissionMachine::withBondCheck(SkillGoal goal) const {
  const MissionPolicy::ResinWindow& resin = policy_.resin;
  if (goal.kind == SkillKind::hold && std::isfinite(resin.max_interruption_s) && std::isfinite(resin.force_max_n)) {
    goal.window_min_n = resin.force_min_n;
    goal.window_max_n = resin.force_max_n;
  }
  const double radius = context_.results.blob_radius_m.value_or(0.0);
  if (resin.required_overlap > 0.0 && radius > 0.0 && context_.results.blob_position) {
    goal.blob_radius_m = radius;
    goal.required_overlap = resin.required_overlap;
  }
  return goal;
}

std::uint64_t MissionMachine::send(VehicleContext& vehicle, SkillGoal goal) {
  if (&vehicle == &context_.manipulator) foldReplacedHold();
  goal.goal_id = dispatcher_.nextGoalId();
  vehicle.goal = GoalRecord{};
  vehicle.goal.goal = goal;
  vehicle.goal.sent_at_s = engine_.now();
  vehicle.goal.last_status_at_s = engine_.now();
  dispatcher_.send(goal);
  return goal.goal_id;
}

void MissionMachine::sendCancel(VehicleContext& vehicle) {
  SkillGoal cancel = vehicle.goal.goal;
  cancel.cancel = true;
  dispatcher_.send(cancel);
}

void MissionMachine::startReturn(VehicleContext& vehicle, bool detach_first) {
  if (vehicle.duty != DutyStage::in_mission) return;
  if (detach_first) {
    // A detach already under way is the right first move: keep it.
    if (!(vehicle.goal.live() && vehicle.goal.goal.kind == SkillKind::detach)) {
      SkillGoal detach = goalFor(vehicle, SkillKind::detach);
      detach.target = blobPosition();
      detach.normal = blobNormal();
      // A mission that did not complete has no bond to leave the sensor on
      // (a spoiled cure, a lost press, an abort): it comes home on the rod.
      detach.keep_payload = true;
      send(vehicle, detach);
    }
    vehicle.duty = DutyStage::detaching;
    return;
  }
  if (!vehicle.hasFlown()) {
    vehicle.duty = DutyStage::idle;
    return;
  }
  SkillGoal home = goalFor(vehicle, SkillKind::go_to);
  home.target = vehicle.home_hover.value_or(vehicle.position);
  send(vehicle, home);
  vehicle.duty = DutyStage::returning;
}

void MissionMachine::advanceReturn(VehicleContext& vehicle, const SkillStatus& status) {
  if (status.state == SkillState::accepted || status.state == SkillState::running) return;
  if (vehicle.duty == DutyStage::lost || vehicle.duty == DutyStage::failed) return;
  if (status.state != SkillState::succeeded) {
    context_.warnings.push_back(vehicle.id + " " + dutyStageName(vehicle.duty) + ": " +
                                skillKindName(vehicle.goal.goal.kind) + " " + skillStateName(status.state) +
                                (status.reason.empty() ? std::string() : ": " + status.reason));
    logging::logger(logging::Component::behaviors).warn(context_.warnings.back(), {spec_.id, vehicle.id});
    vehicle.duty = DutyStage::failed;
    return;
  }
  if (vehicle.duty == DutyStage::detaching) {
    SkillGoal home = goalFor(vehicle, SkillKind::go_to);
    home.target = vehicle.home_hover.value_or(vehicle.position);
    send(vehicle, home);
    vehicle.duty = DutyStage::returning;
  } else if (vehicle.duty == DutyStage::returning) {
    SkillGoal land = goalFor(vehicle, SkillKind::land);
    land.target = vehicle.home_hover.value_or(vehicle.position);
    send(vehicle, land);
    vehicle.duty = DutyStage::landing;
  } else if (vehicle.duty == DutyStage::landing) {
    vehicle.duty = DutyStage::landed;
  }
}

void MissionMachine::onSkillStatus(const SkillStatus& status) {
  if (engine_.running() && lateWordOfReplacedHold(status)) return;
  VehicleContext* vehicle = vehicleById(status.vehicle_id);
  if (vehicle == nullptr || !engine_.running() || status.goal_id == 0 || status.goal_id != vehicle->goal.goal.goal_id ||
      !std::isfinite(status.remaining_s) || !std::isfinite(status.progress)) {
    ++context_.ignored_messages;
    return;
  }
  GoalRecord& record = vehicle->goal;
  if (record.state && !record.live()) {  // a second word on a goal that has ended
    ++context_.ignored_messages;
    return;
  }
  record.state = status.state;
  record.remaining_s = status.remaining_s;
  record.failure = status.failure;
  record.reason = status.reason;
  record.last_status_at_s = engine_.now();
  const bool spoiled = vehicle == &context_.manipulator && takeBondFigures(status);
  if (vehicle->duty != DutyStage::in_mission) {
    advanceReturn(*vehicle, status);
    return;
  }
  if (record.goal.kind == SkillKind::hold && status.state == SkillState::running) {
    context_.cure.remaining_s = std::max(0.0, status.remaining_s);
    context_.cure_status_at_s = engine_.now();
  }
  // Spoiled by what the hold counted: that verdict comes before the hold's
  // own word (a hold that ended its time on a spoiled bond did not cure it).
  if (spoiled && !finished()) {
    engine_.dispatch(Event(kResinSpoiledEvent));
    if (finished()) return;
  }
  SkillStatus checked = status;
  checked.kind = record.goal.kind;  // what we asked for, whatever the agent echoed
  engine_.dispatch(Event(kSkillStatusEvent, checked));
}

void MissionMachine::onVehicleState(const VehicleStateMessage& state) {
  VehicleContext* vehicle = vehicleById(state.vehicle_id);
  if (vehicle == nullptr || !engine_.running() || !allFinite(state.pose.position) ||
      !std::isfinite(state.remaining_flight_time_s)) {
    ++context_.ignored_messages;
    return;
  }
  vehicle->has_state = true;
  vehicle->state_received_at_s = engine_.now();
  vehicle->position = state.pose.position;
  vehicle->armed = state.armed;
  vehicle->in_contact = state.in_contact;
  if (state.in_contact) vehicle->last_in_contact_at_s = engine_.now();
  vehicle->remaining_flight_time_s = state.remaining_flight_time_s;
  if (!vehicle->home_hover) {
    vehicle->home_hover =
        state.armed ? state.pose.position : Vector3(state.pose.position + Vector3::UnitZ() * policy_.return_altitude_m);
  }
  if (finished()) return;
  const bool spoiled = vehicle == &context_.manipulator && accountResinWindow(state);
  engine_.dispatch(Event(kVehicleStateEvent, state));
  if (spoiled && !finished()) engine_.dispatch(Event(kResinSpoiledEvent));
}

void MissionMachine::onDetection(const DetectionMessage& detection) {
  if (!engine_.running() || detection.vehicle_id != context_.manipulator.id || !allFinite(detection.position) ||
      !allFinite(detection.normal)) {
    ++context_.ignored_messages;
    return;
  }
  if (!finished()) engine_.dispatch(Event(kDetectionEvent, detection));
}

void MissionMachine::onVehicleLost(const std::string& vehicle_id) {
  VehicleContext* vehicle = vehicleById(vehicle_id);
  if (vehicle == nullptr || !engine_.running()) {
    ++context_.ignored_messages;
    return;
  }
  const DutyStage before = vehicle->duty;
  vehicle->duty = DutyStage::lost;
  if (before == DutyStage::in_mission && !finished()) {
    engine_.dispatch(Event(kVehicleLostEvent, vehicle_id));
  } else if (before == DutyStage::detaching || before == DutyStage::returning || before == DutyStage::landing) {
    context_.warnings.push_back("vehicle " + vehicle_id + " lost while " + dutyStageName(before));
    logging::logger(logging::Component::behaviors).warn(context_.warnings.back(), {spec_.id, vehicle_id});
  }
}

}  // namespace bondline::behaviors::detail
