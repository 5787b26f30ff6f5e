// The mission context as JSON, for snapshots. Reading checks every field and
// names the broken ones; a context is only replaced when all of it is good.
#include <array>
#include <nlohmann/json.hpp>

#include "json_fields.hpp"
#include "mission_context.hpp"

namespace bondline::behaviors::detail {
namespace {

using nlohmann::json;

std::optional<SkillState> skillStateFromName(const std::string& name) {
  for (const SkillState state :
       {SkillState::accepted, SkillState::running, SkillState::succeeded, SkillState::failed, SkillState::cancelled}) {
    if (name == skillStateName(state)) return state;
  }
  return std::nullopt;
}

json toJson(const SkillGoal& goal) {
  return {{"vehicle_id", goal.vehicle_id},
          {"goal_id", goal.goal_id},
          {"kind", skillKindName(goal.kind)},
          {"cancel", goal.cancel},
          {"target", vectorToJson(goal.target)},
          {"normal", vectorToJson(goal.normal)},
          {"yaw", goal.yaw},
          {"force_n", goal.force_n},
          {"duration_s", goal.duration_s},
          {"speed", goal.speed},
          {"camera_on", goal.camera_on},
          {"spray_on", goal.spray_on},
          {"keep_payload", goal.keep_payload},
          {"payload", goal.payload},
          {"window_min_n", goal.window_min_n},
          {"window_max_n", goal.window_max_n},
          {"blob_radius_m", goal.blob_radius_m},
          {"required_overlap", goal.required_overlap}};
}

json toJson(const VehicleContext& vehicle) {
  const GoalRecord& record = vehicle.goal;
  return {{"id", vehicle.id},
          {"has_state", vehicle.has_state},
          {"state_received_at_s", vehicle.state_received_at_s},
          {"position", vectorToJson(vehicle.position)},
          {"armed", vehicle.armed},
          {"in_contact", vehicle.in_contact},
          {"last_in_contact_at_s", optionalToJson(vehicle.last_in_contact_at_s)},
          {"remaining_flight_time_s", vehicle.remaining_flight_time_s},
          {"home_hover", optionalToJson(vehicle.home_hover)},
          {"duty", dutyStageName(vehicle.duty)},
          {"goal",
           {{"goal", toJson(record.goal)},
            {"state", record.state ? json(skillStateName(*record.state)) : json()},
            {"remaining_s", record.remaining_s},
            {"sent_at_s", record.sent_at_s},
            {"last_status_at_s", record.last_status_at_s},
            {"failure", skillFailureName(record.failure)},
            {"reason", record.reason},
            {"outside_window_s", record.outside_window_s}}}};
}

void readGoal(const json& object, const std::string& prefix, SkillGoal& goal, std::vector<FieldIssue>& errors) {
  JsonFields fields(object, prefix, errors);
  std::string kind;
  fields.text("vehicle_id", goal.vehicle_id);
  fields.unsignedInteger("goal_id", goal.goal_id);
  fields.text("kind", kind);
  fields.boolean("cancel", goal.cancel);
  fields.vector3("target", goal.target);
  fields.vector3("normal", goal.normal);
  fields.number("yaw", goal.yaw);
  fields.number("force_n", goal.force_n);
  fields.number("duration_s", goal.duration_s);
  fields.number("speed", goal.speed);
  // Absent in snapshots written before the goal options existed.
  fields.boolean("camera_on", goal.camera_on, false);
  fields.boolean("spray_on", goal.spray_on, false);
  fields.boolean("keep_payload", goal.keep_payload, false);
  fields.text("payload", goal.payload, false);  // absent before the sensor catalog
  // Absent before the agent judged the bond: no window, no blob.
  fields.number("window_min_n", goal.window_min_n, false);
  fields.number("window_max_n", goal.window_max_n, false);
  fields.number("blob_radius_m", goal.blob_radius_m, false);
  fields.number("required_overlap", goal.required_overlap, false);
  fields.rejectUnknown();
  if (const auto parsed = skillKindFromName(kind)) {
    goal.kind = *parsed;
  } else if (!kind.empty()) {
    fields.error("kind", "unknown skill " + kind);
  }
}

void readVehicle(const json& object, const std::string& prefix, VehicleContext& vehicle,
                 std::vector<FieldIssue>& errors) {
  JsonFields fields(object, prefix, errors);
  std::string duty;
  fields.text("id", vehicle.id);
  fields.boolean("has_state", vehicle.has_state);
  fields.number("state_received_at_s", vehicle.state_received_at_s);
  fields.vector3("position", vehicle.position);
  fields.boolean("armed", vehicle.armed);
  fields.boolean("in_contact", vehicle.in_contact);
  fields.optionalNumber("last_in_contact_at_s", vehicle.last_in_contact_at_s);
  fields.number("remaining_flight_time_s", vehicle.remaining_flight_time_s);
  fields.optionalVector3("home_hover", vehicle.home_hover);
  fields.text("duty", duty);
  if (const auto parsed = dutyStageFromName(duty)) {
    vehicle.duty = *parsed;
  } else {
    fields.error("duty", "unknown duty stage " + duty);
  }
  if (const json* goal = fields.object("goal")) {
    JsonFields goal_fields(*goal, prefix + ".goal", errors);
    GoalRecord& record = vehicle.goal;
    if (const json* sent = goal_fields.object("goal")) readGoal(*sent, prefix + ".goal.goal", record.goal, errors);
    std::string state;
    goal_fields.text("state", state, false);
    if (!state.empty()) {
      record.state = skillStateFromName(state);
      if (!record.state) goal_fields.error("state", "unknown skill state " + state);
    }
    goal_fields.number("remaining_s", record.remaining_s);
    goal_fields.number("sent_at_s", record.sent_at_s);
    goal_fields.number("last_status_at_s", record.last_status_at_s);
    goal_fields.text("reason", record.reason);
    goal_fields.number("outside_window_s", record.outside_window_s, false);  // absent before the agent counted
    std::string failure;
    goal_fields.text("failure", failure, false);  // absent in older snapshots: none
    if (!failure.empty()) {
      if (const auto parsed = skillFailureFromName(failure)) {
        record.failure = *parsed;
      } else {
        goal_fields.error("failure", "unknown skill failure " + failure);
      }
    }
    goal_fields.rejectUnknown();
  }
  fields.rejectUnknown();
}

template <class Record>
void readTimeline(JsonFields& parent, const char* key, std::vector<Record>& out, std::vector<FieldIssue>& errors) {
  const json* array = parent.array(key);
  if (array == nullptr) return;
  for (std::size_t i = 0; i < array->size(); ++i) {
    JsonFields fields((*array)[i], parent.field(key) + "[" + std::to_string(i) + "]", errors);
    Record record;
    std::string name;
    const std::size_t before = errors.size();
    if constexpr (std::is_same_v<Record, PhaseRecord>) {
      fields.text("name", name);
      if (const auto phase = missionPhaseFromName(name)) {
        record.phase = *phase;
      } else if (errors.size() == before) {
        fields.error("name", "unknown phase '" + name + "'");
      }
    } else {
      fields.text("state", name);
      if (const auto state = MissionStatePath::fromText(name)) {
        record.state = *state;
      } else if (errors.size() == before) {
        fields.error("state", "unknown state '" + name + "'");
      }
    }
    fields.number("start_s", record.start_s);
    fields.optionalNumber("end_s", record.end_s);
    fields.rejectUnknown();
    out.push_back(std::move(record));
  }
}

}  // namespace

json toJson(const PhaseRecord& phase) {
  return {{"name", missionPhaseName(phase.phase)}, {"start_s", phase.start_s}, {"end_s", optionalToJson(phase.end_s)}};
}

json toJson(const PauseRecord& pause) {
  return {{"state", pause.state.text()}, {"start_s", pause.start_s}, {"end_s", optionalToJson(pause.end_s)}};
}

json toJson(const CureProgress& cure) {
  return {{"cure_s", cure.cure_s},
          {"remaining_s", cure.remaining_s},
          {"start_s", optionalToJson(cure.start_s)},
          {"end_s", optionalToJson(cure.end_s)},
          {"deadline_s", optionalToJson(cure.deadline_s)},
          {"contact_lost_count", cure.contact_lost_count},
          {"out_of_contact_s", cure.out_of_contact_s},
          {"outside_resin_window_s", cure.outside_resin_window_s},
          {"outside_resin_window_agent_s", cure.outside_resin_window_agent_s},
          {"min_face_overlap", optionalToJson(cure.min_face_overlap)}};
}

json toJson(const MissionResults& results) {
  return {{"spray_start_s", optionalToJson(results.spray_start_s)},
          {"spray_end_s", optionalToJson(results.spray_end_s)},
          {"worklife_deadline_s", optionalToJson(results.worklife_deadline_s)},
          {"blob_position", optionalToJson(results.blob_position)},
          {"blob_normal", optionalToJson(results.blob_normal)},
          {"blob_radius_m", optionalToJson(results.blob_radius_m)},
          {"contact_start_s", optionalToJson(results.contact_start_s)},
          {"release_face_overlap", optionalToJson(results.release_face_overlap)},
          {"retries", results.retries}};
}

json toJson(const MissionContext& context) {
  json phases = json::array();
  for (const PhaseRecord& phase : context.phases) phases.push_back(toJson(phase));
  json pauses = json::array();
  for (const PauseRecord& pause : context.pauses) pauses.push_back(toJson(pause));
  json samples = json::array();
  for (const LockSample& sample : context.lock_samples) {
    samples.push_back({{"position", vectorToJson(sample.position)},
                       {"normal", vectorToJson(sample.normal)},
                       {"radius_m", sample.radius_m}});
  }
  return {{"sprayer", toJson(context.sprayer)},
          {"manipulator", toJson(context.manipulator)},
          {"step_goal_id", context.step_goal_id},
          {"step_stage", context.step_stage},
          {"spray_remaining_s", optionalToJson(context.spray_remaining_s)},
          {"lock_samples", std::move(samples)},
          {"cure_status_at_s", context.cure_status_at_s},
          {"contact_lost_at_s", optionalToJson(context.contact_lost_at_s)},
          {"resin_window_mission_s", context.resin_window_mission_s},
          {"resin_window_ended_holds_s", context.resin_window_ended_holds_s},
          {"replaced_hold_goal_id", context.replaced_hold_goal_id},
          {"replaced_hold_outside_s", context.replaced_hold_outside_s},
          {"outcome", missionOutcomeName(context.outcome)},
          {"reason", context.reason},
          {"phases", std::move(phases)},
          {"pauses", std::move(pauses)},
          {"cure", toJson(context.cure)},
          {"results", toJson(context.results)},
          {"warnings", context.warnings},
          {"ignored_messages", context.ignored_messages}};
}

std::vector<FieldIssue> missionContextFromJson(const json& object, MissionContext& context) {
  std::vector<FieldIssue> errors;
  MissionContext parsed;
  JsonFields fields(object, "context", errors);
  if (const json* sprayer = fields.object("sprayer")) readVehicle(*sprayer, "context.sprayer", parsed.sprayer, errors);
  if (const json* manipulator = fields.object("manipulator")) {
    readVehicle(*manipulator, "context.manipulator", parsed.manipulator, errors);
  }
  fields.unsignedInteger("step_goal_id", parsed.step_goal_id);
  fields.integer("step_stage", parsed.step_stage);
  fields.optionalNumber("spray_remaining_s", parsed.spray_remaining_s);
  if (const json* samples = fields.array("lock_samples")) {
    for (std::size_t i = 0; i < samples->size(); ++i) {
      JsonFields sample_fields((*samples)[i], "context.lock_samples[" + std::to_string(i) + "]", errors);
      LockSample sample;
      sample_fields.vector3("position", sample.position);
      sample_fields.vector3("normal", sample.normal);
      sample_fields.number("radius_m", sample.radius_m, false);  // absent before the radius was kept
      sample_fields.rejectUnknown();
      parsed.lock_samples.push_back(sample);
    }
  }
  fields.number("cure_status_at_s", parsed.cure_status_at_s);
  fields.optionalNumber("contact_lost_at_s", parsed.contact_lost_at_s);
  // Absent before the holds counted the window: the mission counted it all.
  const bool split = object.is_object() && object.contains("resin_window_mission_s");
  fields.number("resin_window_mission_s", parsed.resin_window_mission_s, false);
  fields.number("resin_window_ended_holds_s", parsed.resin_window_ended_holds_s, false);
  fields.unsignedInteger("replaced_hold_goal_id", parsed.replaced_hold_goal_id, false);
  fields.number("replaced_hold_outside_s", parsed.replaced_hold_outside_s, false);
  std::string outcome;
  fields.text("outcome", outcome);
  if (const auto known = missionOutcomeFromName(outcome); known && *known != MissionOutcome::interrupted) {
    parsed.outcome = *known;
  } else {
    fields.error("outcome", "unknown outcome " + outcome);
  }
  fields.text("reason", parsed.reason);
  readTimeline(fields, "phases", parsed.phases, errors);
  readTimeline(fields, "pauses", parsed.pauses, errors);
  if (const json* cure = fields.object("cure")) {
    JsonFields cure_fields(*cure, "context.cure", errors);
    cure_fields.number("cure_s", parsed.cure.cure_s);
    cure_fields.number("remaining_s", parsed.cure.remaining_s);
    cure_fields.optionalNumber("start_s", parsed.cure.start_s);
    cure_fields.optionalNumber("end_s", parsed.cure.end_s);
    cure_fields.optionalNumber("deadline_s", parsed.cure.deadline_s);
    cure_fields.integer("contact_lost_count", parsed.cure.contact_lost_count);
    cure_fields.number("out_of_contact_s", parsed.cure.out_of_contact_s);
    // Snapshots journaled before the resin window was accounted lack it.
    cure_fields.number("outside_resin_window_s", parsed.cure.outside_resin_window_s, false);
    cure_fields.number("outside_resin_window_agent_s", parsed.cure.outside_resin_window_agent_s, false);
    cure_fields.optionalNumber("min_face_overlap", parsed.cure.min_face_overlap);
    cure_fields.rejectUnknown();
    if (!split) parsed.resin_window_mission_s = parsed.cure.outside_resin_window_s;
  }
  if (const json* results = fields.object("results")) {
    JsonFields result_fields(*results, "context.results", errors);
    result_fields.optionalNumber("spray_start_s", parsed.results.spray_start_s);
    result_fields.optionalNumber("spray_end_s", parsed.results.spray_end_s);
    result_fields.optionalNumber("worklife_deadline_s", parsed.results.worklife_deadline_s);
    result_fields.optionalVector3("blob_position", parsed.results.blob_position);
    result_fields.optionalVector3("blob_normal", parsed.results.blob_normal);
    result_fields.optionalNumber("contact_start_s", parsed.results.contact_start_s);
    result_fields.optionalNumber("blob_radius_m", parsed.results.blob_radius_m);
    result_fields.optionalNumber("release_face_overlap", parsed.results.release_face_overlap);
    // Absent in snapshots journaled before retries existed.
    if (const json* retries = result_fields.array("retries", false)) {
      for (const json& retry : *retries) {
        if (!retry.is_string()) {
          result_fields.error("retries", "must be strings");
          break;
        }
        parsed.results.retries.push_back(retry.get<std::string>());
      }
    }
    result_fields.rejectUnknown();
  }
  if (const json* warnings = fields.array("warnings")) {
    for (const json& warning : *warnings) {
      if (!warning.is_string()) {
        fields.error("warnings", "must be strings");
        break;
      }
      parsed.warnings.push_back(warning.get<std::string>());
    }
  }
  fields.integer("ignored_messages", parsed.ignored_messages);
  fields.rejectUnknown();
  if (errors.empty()) context = std::move(parsed);
  return errors;
}

}  // namespace bondline::behaviors::detail
