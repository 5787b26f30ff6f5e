#include "bondline/behaviors/sensor_mount_mission.hpp"

#include <nlohmann/json.hpp>

#include "json_fields.hpp"
#include "mission_machine.hpp"

namespace bondline::behaviors {
namespace {

constexpr const char* kMissionSnapshotFormat = "bondline.sensor_mount_mission/1";

// A restored machine that is only read: restoring sends nothing, and nothing
// here steps it.
class ReadOnlyDispatcher final : public SkillDispatcher {
 public:
  std::uint64_t nextGoalId() override { return 0; }
  void send(const SkillGoal&) override {}
};

}  // namespace

SensorMountMission::SensorMountMission(std::unique_ptr<detail::MissionMachine> machine)
    : machine_(std::move(machine)) {}

SensorMountMission::~SensorMountMission() = default;

Result<std::unique_ptr<SensorMountMission>, BehaviorCode> SensorMountMission::create(MissionSpec spec,
                                                                                     MissionPolicy policy,
                                                                                     SkillDispatcher& dispatcher) {
  std::vector<FieldIssue> errors = validateMissionSpec(spec);
  for (FieldIssue& error : validateMissionPolicy(policy)) {
    error.field = "policy." + error.field;
    errors.push_back(std::move(error));
  }
  if (!errors.empty()) return failure(BehaviorCode::invalid_input, joinFieldIssues(errors), errors);
  auto machine = std::make_unique<detail::MissionMachine>(std::move(spec), policy, dispatcher);
  return std::unique_ptr<SensorMountMission>(new SensorMountMission(std::move(machine)));
}

Result<std::unique_ptr<SensorMountMission>, BehaviorCode> SensorMountMission::restore(const nlohmann::json& snapshot,
                                                                                      SkillDispatcher& dispatcher) {
  if (!snapshot.is_object() || !snapshot.contains("format") || snapshot["format"] != kMissionSnapshotFormat) {
    return failure(BehaviorCode::invalid_input,
                   std::string("mission snapshot: format must be \"") + kMissionSnapshotFormat + "\"");
  }
  MissionSpec spec;
  std::vector<FieldIssue> errors;
  if (snapshot.contains("spec")) {
    for (FieldIssue& error : missionSpecFromJson(snapshot["spec"], spec)) {
      error.field = "spec." + error.field;
      errors.push_back(std::move(error));
    }
  } else {
    errors.push_back({"spec", "is required"});
  }
  MissionPolicy policy;
  if (snapshot.contains("policy")) {
    for (FieldIssue& error : missionPolicyFromJson(snapshot["policy"], policy)) errors.push_back(std::move(error));
  } else {
    errors.push_back({"policy", "is required"});
  }
  // The resin is the world's, not a policy key: without it a restored
  // mission (a service restart mid-cure) would judge no window at all.
  // Absent in snapshots written before it was kept: no resin, as then.
  if (snapshot.contains("resin")) {
    for (FieldIssue& error : resinWindowFromJson(snapshot["resin"], policy.resin)) errors.push_back(std::move(error));
  }
  if (!errors.empty()) return failure(BehaviorCode::invalid_input, "mission snapshot: " + joinFieldIssues(errors), errors);
  auto machine = std::make_unique<detail::MissionMachine>(std::move(spec), policy, dispatcher);
  const Status<BehaviorCode> restored = machine->engine().restore(snapshot.value("machine", nlohmann::json()));
  if (!restored.ok()) return failure(restored.code(), "mission snapshot: " + restored.message());
  return std::unique_ptr<SensorMountMission>(new SensorMountMission(std::move(machine)));
}

Result<MissionReport, BehaviorCode> SensorMountMission::reportFromSnapshot(const nlohmann::json& snapshot) {
  ReadOnlyDispatcher dispatcher;
  auto restored = restore(snapshot, dispatcher);
  if (!restored) return std::move(restored).status();
  return restored.value()->report();
}

Status<BehaviorCode> SensorMountMission::start(double now_s) { return machine_->engine().start(now_s); }

Status<BehaviorCode> SensorMountMission::advance(double now_s) { return machine_->engine().advance(now_s); }

void SensorMountMission::onSkillStatus(const SkillStatus& status) { machine_->onSkillStatus(status); }

void SensorMountMission::onVehicleState(const VehicleStateMessage& state) { machine_->onVehicleState(state); }

void SensorMountMission::onDetection(const DetectionMessage& detection) { machine_->onDetection(detection); }

void SensorMountMission::onVehicleLost(const std::string& vehicle_id) { machine_->onVehicleLost(vehicle_id); }

Status<BehaviorCode> SensorMountMission::command(const MissionCommand& command) {
  if (!machine_->started()) return failure(BehaviorCode::wrong_state, "mission has not started");
  if (finished()) {
    return failure(BehaviorCode::wrong_state, std::string("mission already ") + missionOutcomeName(outcome()));
  }
  switch (command.kind) {
    case MissionCommandKind::pause:
      if (paused()) return failure(BehaviorCode::wrong_state, "mission is already paused");
      machine_->engine().dispatch(Event(detail::kPauseEvent));
      break;
    case MissionCommandKind::resume:
      if (!paused()) return failure(BehaviorCode::wrong_state, "mission is not paused");
      machine_->engine().dispatch(Event(detail::kResumeEvent));
      break;
    case MissionCommandKind::abort: {
      std::string reason = command.reason.empty() ? "aborted by the operator" : command.reason;
      machine_->engine().dispatch(Event(detail::kAbortEvent, detail::AbortRequest{std::move(reason)}));
      break;
    }
  }
  return {};
}

const MissionSpec& SensorMountMission::spec() const { return machine_->spec(); }
const MissionPolicy& SensorMountMission::policy() const { return machine_->policy(); }

MissionStatePath SensorMountMission::statePath() const {
  const StateMachine& engine = machine_->engine();
  return engine.running() ? machine_->pathOf(engine.activeLeaf()) : MissionStatePath();
}

std::string SensorMountMission::enginePath() const { return machine_->engine().activePath(); }
bool SensorMountMission::paused() const { return machine_->paused(); }
bool SensorMountMission::finished() const { return machine_->finished(); }
MissionOutcome SensorMountMission::outcome() const { return machine_->context().outcome; }
std::string SensorMountMission::reason() const { return machine_->context().reason; }
double SensorMountMission::now() const { return machine_->engine().now(); }

MissionReport SensorMountMission::report() const {
  const detail::MissionContext& context = machine_->context();
  MissionReport report;
  report.id = spec().id;
  report.now_s = now();
  report.state_path = statePath();
  report.paused_in = machine_->pausedIn();
  report.outcome = context.outcome;
  report.reason = context.reason;
  report.phases = context.phases;
  report.pauses = context.pauses;
  report.cure = context.cure;
  report.results = context.results;
  report.vehicles = {{context.sprayer.id, VehicleType::sprayer, context.sprayer.duty},
                     {context.manipulator.id, VehicleType::manipulator, context.manipulator.duty}};
  report.warnings = context.warnings;
  report.ignored_messages = context.ignored_messages;
  return report;
}

bool SensorMountMission::holdsVehicle(const std::string& vehicle_id) const {
  const detail::MissionContext& context = machine_->context();
  for (const detail::VehicleContext* vehicle : {&context.sprayer, &context.manipulator}) {
    if (vehicle->id != vehicle_id) continue;
    switch (vehicle->duty) {
      case DutyStage::in_mission:
      case DutyStage::detaching:
      case DutyStage::returning:
      case DutyStage::landing: return true;
      default: return false;
    }
  }
  return false;
}

nlohmann::json SensorMountMission::snapshot() const {
  return {{"format", kMissionSnapshotFormat},
          {"spec", missionSpecToJson(spec())},
          {"policy", toJson(policy())},
          {"resin", toJson(policy().resin)},
          {"machine", machine_->engine().snapshot()}};
}

void SensorMountMission::setTransitionListener(std::function<void(const MissionTransition&)> listener) {
  if (!listener) {
    machine_->engine().setTransitionObserver({});
    return;
  }
  detail::MissionMachine* machine = machine_.get();
  machine_->engine().setTransitionObserver([machine, listener = std::move(listener)](const TransitionRecord& record) {
    const auto pathOf = [machine](const std::string& engine_path) {
      const auto state = machine->engine().findState(engine_path);
      return state ? machine->pathOf(*state) : MissionStatePath();
    };
    listener(MissionTransition{record.time_s, pathOf(record.from), pathOf(record.to)});
  });
}

}  // namespace bondline::behaviors
