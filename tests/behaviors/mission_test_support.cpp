#include "mission_test_support.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "support/pier_wall_mission_spec.hpp"

namespace bondline::behaviors::testing {

std::string describe(const SkillGoal& goal) {
  return goal.vehicle_id + (goal.cancel ? " cancel " : " ") + skillKindName(goal.kind);
}

std::vector<std::string> describe(const std::vector<SkillGoal>& goals, std::size_t from) {
  std::vector<std::string> text;
  for (std::size_t i = from; i < goals.size(); ++i) text.push_back(describe(goals[i]));
  return text;
}

MissionSpec testSpec() { return bondline::testing::pierWallMissionSpec(); }

MissionPolicy testPolicy() { return MissionPolicy{}; }

ScriptedFleet::ScriptedFleet(const MissionSpec& spec)
    : durations{{SkillKind::take_off, 5.0}, {SkillKind::go_to, 8.0},  {SkillKind::approach, 10.0},
                {SkillKind::contact, 4.0},  {SkillKind::detach, 3.0}, {SkillKind::land, 5.0}},
      // The paint is found 4 cm off the commanded point, as a real spray lands.
      blob_position(spec.target + Vector3(0.0, 0.04, -0.02)),
      blob_normal(spec.normal) {
  sprayer.id = spec.sprayer_id;
  sprayer.position = Vector3(0.0, -2.0, 0.0);
  manipulator.id = spec.manipulator_id;
  manipulator.position = Vector3(0.0, 2.0, 0.0);
}

FakeVehicle* ScriptedFleet::vehicleById(const std::string& id) {
  if (id == sprayer.id) return &sprayer;
  if (id == manipulator.id) return &manipulator;
  return nullptr;
}

bool ScriptedFleet::inGap(double now) const {
  return std::any_of(contact_gaps.begin(), contact_gaps.end(),
                     [now](const auto& gap) { return now >= gap.first && now < gap.second; });
}

void ScriptedFleet::report(SensorMountMission& mission, const FakeVehicle& vehicle, SkillState state, double now,
                           double remaining_s, SkillFailure failure, const std::string& reason) {
  SkillStatus status;
  status.vehicle_id = vehicle.id;
  status.goal_id = vehicle.goal->goal_id;
  status.kind = vehicle.goal->kind;
  status.state = state;
  status.remaining_s = remaining_s;
  status.agent_time_s = now;
  status.failure = failure;
  status.reason = reason;
  if (vehicle.goal->kind == SkillKind::hold) status.outside_window_s = vehicle.outside_window_s;
  if (vehicle.goal->kind == SkillKind::detach && vehicle.goal->blob_radius_m > 0.0) {
    status.face_overlap = detach_face_overlap.value_or(0.79);
  }
  mission.onSkillStatus(status);
}

void ScriptedFleet::receive(SensorMountMission& mission, const SkillGoal& goal, double now) {
  FakeVehicle* vehicle = vehicleById(goal.vehicle_id);
  if (vehicle == nullptr) return;
  if (goal.cancel) {
    if (vehicle->goal && vehicle->goal->goal_id == goal.goal_id) {
      report(mission, *vehicle, SkillState::cancelled, now, 0.0, SkillFailure::cancelled, "cancelled on request");
      vehicle->goal.reset();
    }
    return;
  }
  vehicle->goal = goal;
  vehicle->started_at_s = now;
  vehicle->contact_loss_reported = false;
  vehicle->outside_window_s = 0.0;
  if (goal.kind == SkillKind::take_off) vehicle->armed = true;
  if (goal.kind == SkillKind::detach) vehicle->in_contact = false;
  report(mission, *vehicle, SkillState::accepted, now);
}

void ScriptedFleet::execute(SensorMountMission& mission, FakeVehicle& vehicle, double now) {
  if (!vehicle.goal) return;
  const SkillGoal goal = *vehicle.goal;
  const double elapsed = now - vehicle.started_at_s;
  const bool timed = goal.kind == SkillKind::spray || goal.kind == SkillKind::hold;
  const double duration =
      timed ? goal.duration_s : (goal.kind == SkillKind::survey ? survey_pass_s : durations.at(goal.kind));
  bool finished = elapsed >= duration - 1e-9;
  if (goal.kind == SkillKind::contact) {
    vehicle.in_contact = !inGap(now) && elapsed >= duration - 1.0;
    finished = finished && !inGap(now);
  } else if (goal.kind == SkillKind::hold) {
    vehicle.in_contact = !inGap(now);
    // The agent's account of the resin's window: each step stands for the
    // one before it (the harness steps every 0.1 s).
    if (goal.window_max_n > 0.0 && elapsed > 0.0) {
      const double reads = !vehicle.in_contact ? 0.0
                           : agent_pressing_n ? agent_pressing_n(now)
                           : pressing_n       ? pressing_n(now)
                                              : goal.force_n;
      if (reads < goal.window_min_n || reads > goal.window_max_n) vehicle.outside_window_s += MissionHarness::kStep;
    }
    if (!vehicle.in_contact && hold_fails_on_contact_loss && !vehicle.contact_loss_reported) {
      const auto gap = std::find_if(contact_gaps.begin(), contact_gaps.end(),
                                    [now](const auto& g) { return now >= g.first && now < g.second; });
      if (now >= gap->first + contact_loss_report_delay_s - 1e-9) {
        vehicle.contact_loss_reported = true;
        report(mission, vehicle, SkillState::failed, now, 0.0, SkillFailure::contact_lost,
               "contact lost: normal force below 0.5 N");
        vehicle.goal.reset();
        return;
      }
    }
  } else if (goal.kind == SkillKind::survey) {
    if (detections && elapsed >= detection_delay_s - 1e-9 && now - last_detection_at_ >= 0.5 - 1e-9) {
      last_detection_at_ = now;
      DetectionMessage detection;
      detection.vehicle_id = vehicle.id;
      detection.time_s = now;
      // A few millimetres of scatter, deterministic.
      detection.position = blob_position + Vector3(0.0, (detection_count_++ % 2 == 0 ? 0.004 : -0.004), 0.0);
      detection.normal = blob_normal;
      detection.radius_m = 0.05;
      detection.track_id = 1;
      detection.locked = true;
      mission.onDetection(detection);
    }
  }
  if (stuck.contains(goal.kind)) finished = false;
  if (!finished) {
    report(mission, vehicle, SkillState::running, now, timed ? std::max(0.0, duration - elapsed) : 0.0);
    return;
  }
  switch (goal.kind) {
    case SkillKind::take_off:
    case SkillKind::go_to:
      vehicle.position = goal.target;
      break;
    case SkillKind::approach:
      vehicle.position = goal.target + goal.normal * 0.3;
      break;
    case SkillKind::land:
      vehicle.position.z() = 0.0;
      vehicle.armed = false;
      break;
    default:
      break;
  }
  const auto transient = transient_failures.find(goal.kind);
  const auto failure = failures.find(goal.kind);
  if (transient != transient_failures.end() && transient->second.times > 0) {
    --transient->second.times;
    report(mission, vehicle, SkillState::failed, now, 0.0, transient->second.failure, transient->second.reason);
  } else if (goal.kind == SkillKind::detach && !goal.keep_payload && goal.blob_radius_m > 0.0 &&
             detach_face_overlap.value_or(0.79) < goal.required_overlap) {
    report(mission, vehicle, SkillState::failed, now, 0.0, SkillFailure::off_resin,
           "the glued face is off the blob: not released, the sensor kept");
  } else if (failure != failures.end()) {
    report(mission, vehicle, SkillState::failed, now, 0.0, SkillFailure::not_settled, failure->second);
  } else {
    report(mission, vehicle, SkillState::succeeded, now);
  }
  vehicle.goal.reset();
}

void ScriptedFleet::step(SensorMountMission& mission, RecordingDispatcher& dispatcher, double now) {
  const std::size_t end = dispatcher.goals.size();
  for (; consumed_ < end; ++consumed_) receive(mission, dispatcher.goals[consumed_], now);
  if (send_states) {
    for (const FakeVehicle* vehicle : {&sprayer, &manipulator}) {
      VehicleStateMessage state;
      state.vehicle_id = vehicle->id;
      state.time_s = now;
      state.pose.position = vehicle->position;
      state.remaining_flight_time_s = vehicle->remaining_flight_time_s;
      state.state_of_charge = 0.9;
      state.in_contact = vehicle->in_contact;
      if (vehicle == &manipulator && vehicle->in_contact) {
        const double pressing = pressing_n ? pressing_n(now) : (vehicle->goal ? vehicle->goal->force_n : 0.0);
        state.filtered_force_world = pressing * blob_normal.normalized();
      }
      state.armed = vehicle->armed;
      state.active_skill = vehicle->goal ? vehicle->goal->kind : SkillKind::none;
      state.active_goal_id = vehicle->goal ? vehicle->goal->goal_id : 0;
      mission.onVehicleState(state);
    }
  }
  execute(mission, sprayer, now);
  execute(mission, manipulator, now);
}

MissionHarness::MissionHarness(MissionSpec spec, MissionPolicy policy, bool start) : fleet(spec) {
  auto created = SensorMountMission::create(std::move(spec), policy, dispatcher);
  if (!created.ok()) throw std::runtime_error(created.message());
  mission = std::move(created.value());
  listen();
  if (start) {
    const Status<BehaviorCode> started = mission->start(0.0);
    if (!started.ok()) throw std::runtime_error(started.message());
  }
}

MissionHarness::MissionHarness(Restoring, const MissionHarness& other)
    : dispatcher(other.dispatcher), fleet(other.fleet), visited(other.visited), now(other.now), tick(other.tick) {
  // Through text, as the journal keeps it.
  const nlohmann::json snapshot = nlohmann::json::parse(other.mission->snapshot().dump());
  auto restored = SensorMountMission::restore(snapshot, dispatcher);
  if (!restored.ok()) throw std::runtime_error(restored.message());
  mission = std::move(restored.value());
  listen();
}

std::unique_ptr<MissionHarness> MissionHarness::restoredFrom(const MissionHarness& other) {
  return std::unique_ptr<MissionHarness>(new MissionHarness(Restoring{}, other));
}

void MissionHarness::listen() {
  mission->setTransitionListener([this](const MissionTransition& transition) { visited.push_back(transition.to); });
}

void MissionHarness::step() {
  ++tick;
  now = static_cast<double>(tick) * kStep;
  const Status<BehaviorCode> advanced = mission->advance(now);
  if (!advanced.ok()) throw std::runtime_error(advanced.message());
  fleet.step(*mission, dispatcher, now);
}

bool MissionHarness::runUntil(const std::function<bool()>& done, double max_s) {
  const double end = now + max_s;
  while (now < end) {
    step();
    if (done()) return true;
  }
  return false;
}

bool MissionHarness::runUntilState(MissionStatePath path, double max_s) {
  return runUntil([&] { return mission->statePath() == path; }, max_s);
}

bool MissionHarness::runToEnd(double max_s) {
  return runUntil([&] { return mission->finished(); }, max_s);
}

bool MissionHarness::runUntilVehiclesHome(double max_s) {
  const auto home = [&](VehicleType role) {
    const DutyStage stage = duty(role);
    return stage == DutyStage::landed || stage == DutyStage::idle;
  };
  return runUntil([&] { return home(VehicleType::sprayer) && home(VehicleType::manipulator); }, max_s);
}

DutyStage MissionHarness::duty(VehicleType role) const {
  for (const VehicleDuty& vehicle : mission->report().vehicles) {
    if (vehicle.role == role) return vehicle.stage;
  }
  return DutyStage::lost;  // no such vehicle: never home
}

}  // namespace bondline::behaviors::testing
