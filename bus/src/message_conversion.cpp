#include "message_conversion.hpp"

#include <cmath>
#include <cstddef>

namespace bondline::bus::detail {
namespace {

using Problem = std::optional<std::string>;

template <std::size_t Capacity>
Problem copyString(const std::string& text, char (&destination)[Capacity], const char* field, bool required) {
  if (required && text.empty()) return std::string(field) + " is empty";
  if (text.size() >= Capacity) {
    return std::string(field) + " is " + std::to_string(text.size()) + " characters, at most " +
           std::to_string(Capacity - 1) + " fit";
  }
  if (text.find('\0') != std::string::npos) return std::string(field) + " contains a NUL character";
  std::memset(destination, 0, Capacity);
  std::memcpy(destination, text.data(), text.size());
  return std::nullopt;
}

template <std::size_t Capacity>
std::optional<std::string> readString(const char (&source)[Capacity]) {
  const std::size_t length = strnlen(source, Capacity);
  if (length == Capacity) return std::nullopt;  // unterminated: not from a conforming writer
  return std::string(source, length);
}

Problem requireFinite(double value, const char* field) {
  if (std::isfinite(value)) return std::nullopt;
  return std::string(field) + " is not finite";
}

Problem requireFinite(const Vector3& value, const char* field) {
  if (allFinite(value)) return std::nullopt;
  return std::string(field) + " is not finite";
}

bondline_bus_Vector3 toWire(const Vector3& value) { return {value.x(), value.y(), value.z()}; }
Vector3 fromWire(const bondline_bus_Vector3& value) { return {value.x, value.y, value.z}; }
bool isFinite(const bondline_bus_Vector3& value) {
  return std::isfinite(value.x) && std::isfinite(value.y) && std::isfinite(value.z);
}
bool isFinite(const bondline_bus_Quaternion& value) {
  return std::isfinite(value.w) && std::isfinite(value.x) && std::isfinite(value.y) && std::isfinite(value.z);
}

std::optional<bondline_bus_SkillKind> toWire(SkillKind kind) {
  switch (kind) {
    case SkillKind::none: return bondline_bus_SKILL_NONE;
    case SkillKind::take_off: return bondline_bus_SKILL_TAKE_OFF;
    case SkillKind::go_to: return bondline_bus_SKILL_GO_TO;
    case SkillKind::hover: return bondline_bus_SKILL_HOVER;
    case SkillKind::spray: return bondline_bus_SKILL_SPRAY;
    case SkillKind::survey: return bondline_bus_SKILL_SURVEY;
    case SkillKind::approach: return bondline_bus_SKILL_APPROACH;
    case SkillKind::contact: return bondline_bus_SKILL_CONTACT;
    case SkillKind::hold: return bondline_bus_SKILL_HOLD;
    case SkillKind::detach: return bondline_bus_SKILL_DETACH;
    case SkillKind::land: return bondline_bus_SKILL_LAND;
  }
  return std::nullopt;
}

std::optional<SkillKind> fromWire(bondline_bus_SkillKind kind) {
  switch (kind) {
    case bondline_bus_SKILL_NONE: return SkillKind::none;
    case bondline_bus_SKILL_TAKE_OFF: return SkillKind::take_off;
    case bondline_bus_SKILL_GO_TO: return SkillKind::go_to;
    case bondline_bus_SKILL_HOVER: return SkillKind::hover;
    case bondline_bus_SKILL_SPRAY: return SkillKind::spray;
    case bondline_bus_SKILL_SURVEY: return SkillKind::survey;
    case bondline_bus_SKILL_APPROACH: return SkillKind::approach;
    case bondline_bus_SKILL_CONTACT: return SkillKind::contact;
    case bondline_bus_SKILL_HOLD: return SkillKind::hold;
    case bondline_bus_SKILL_DETACH: return SkillKind::detach;
    case bondline_bus_SKILL_LAND: return SkillKind::land;
  }
  return std::nullopt;
}

std::optional<bondline_bus_SkillState> toWire(SkillState state) {
  switch (state) {
    case SkillState::accepted: return bondline_bus_STATE_ACCEPTED;
    case SkillState::running: return bondline_bus_STATE_RUNNING;
    case SkillState::succeeded: return bondline_bus_STATE_SUCCEEDED;
    case SkillState::failed: return bondline_bus_STATE_FAILED;
    case SkillState::cancelled: return bondline_bus_STATE_CANCELLED;
  }
  return std::nullopt;
}

std::optional<SkillState> fromWire(bondline_bus_SkillState state) {
  switch (state) {
    case bondline_bus_STATE_ACCEPTED: return SkillState::accepted;
    case bondline_bus_STATE_RUNNING: return SkillState::running;
    case bondline_bus_STATE_SUCCEEDED: return SkillState::succeeded;
    case bondline_bus_STATE_FAILED: return SkillState::failed;
    case bondline_bus_STATE_CANCELLED: return SkillState::cancelled;
  }
  return std::nullopt;
}

std::optional<bondline_bus_SkillFailure> toWire(SkillFailure failure) {
  switch (failure) {
    case SkillFailure::none: return bondline_bus_FAILURE_NONE;
    case SkillFailure::rejected: return bondline_bus_FAILURE_REJECTED;
    case SkillFailure::cancelled: return bondline_bus_FAILURE_CANCELLED;
    case SkillFailure::preempted: return bondline_bus_FAILURE_PREEMPTED;
    case SkillFailure::planning: return bondline_bus_FAILURE_PLANNING;
    case SkillFailure::not_settled: return bondline_bus_FAILURE_NOT_SETTLED;
    case SkillFailure::no_contact: return bondline_bus_FAILURE_NO_CONTACT;
    case SkillFailure::not_in_contact: return bondline_bus_FAILURE_NOT_IN_CONTACT;
    case SkillFailure::contact_lost: return bondline_bus_FAILURE_CONTACT_LOST;
    case SkillFailure::invalid_setpoint: return bondline_bus_FAILURE_INVALID_SETPOINT;
    case SkillFailure::off_resin: return bondline_bus_FAILURE_OFF_RESIN;
  }
  return std::nullopt;
}

std::optional<SkillFailure> fromWire(bondline_bus_SkillFailure failure) {
  switch (failure) {
    case bondline_bus_FAILURE_NONE: return SkillFailure::none;
    case bondline_bus_FAILURE_REJECTED: return SkillFailure::rejected;
    case bondline_bus_FAILURE_CANCELLED: return SkillFailure::cancelled;
    case bondline_bus_FAILURE_PREEMPTED: return SkillFailure::preempted;
    case bondline_bus_FAILURE_PLANNING: return SkillFailure::planning;
    case bondline_bus_FAILURE_NOT_SETTLED: return SkillFailure::not_settled;
    case bondline_bus_FAILURE_NO_CONTACT: return SkillFailure::no_contact;
    case bondline_bus_FAILURE_NOT_IN_CONTACT: return SkillFailure::not_in_contact;
    case bondline_bus_FAILURE_CONTACT_LOST: return SkillFailure::contact_lost;
    case bondline_bus_FAILURE_INVALID_SETPOINT: return SkillFailure::invalid_setpoint;
    case bondline_bus_FAILURE_OFF_RESIN: return SkillFailure::off_resin;
  }
  return std::nullopt;
}

// The first problem of several checks, in order.
Problem firstOf(std::initializer_list<Problem> problems) {
  for (const Problem& problem : problems) {
    if (problem) return problem;
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> toWire(const SkillGoal& message, bondline_bus_SkillGoal& wire) {
  wire = {};
  const auto kind = toWire(message.kind);
  if (!kind) return std::string("kind is not a known SkillKind");
  if (Problem problem = firstOf({copyString(message.vehicle_id, wire.vehicle_id, "vehicle_id", true),
                                 requireFinite(message.target, "target"), requireFinite(message.normal, "normal"),
                                 requireFinite(message.yaw, "yaw"), requireFinite(message.force_n, "force_n"),
                                 requireFinite(message.duration_s, "duration_s"),
                                 requireFinite(message.speed, "speed"),
                                 requireFinite(message.window_min_n, "window_min_n"),
                                 requireFinite(message.window_max_n, "window_max_n"),
                                 requireFinite(message.blob_radius_m, "blob_radius_m"),
                                 requireFinite(message.required_overlap, "required_overlap"),
                                 copyString(message.payload, wire.payload, "payload", false)})) {
    return problem;
  }
  wire.goal_id = message.goal_id;
  wire.kind = *kind;
  wire.cancel = message.cancel;
  wire.target = toWire(message.target);
  wire.normal = toWire(message.normal);
  wire.yaw = message.yaw;
  wire.force_n = message.force_n;
  wire.duration_s = message.duration_s;
  wire.speed = message.speed;
  wire.camera_on = message.camera_on;
  wire.spray_on = message.spray_on;
  wire.keep_payload = message.keep_payload;
  wire.window_min_n = message.window_min_n;
  wire.window_max_n = message.window_max_n;
  wire.blob_radius_m = message.blob_radius_m;
  wire.required_overlap = message.required_overlap;
  return std::nullopt;
}

std::optional<SkillGoal> fromWire(const bondline_bus_SkillGoal& wire) {
  const auto vehicle_id = readString(wire.vehicle_id);
  const auto payload = readString(wire.payload);
  const auto kind = fromWire(wire.kind);
  if (!vehicle_id || !payload || !kind || !isFinite(wire.target) || !isFinite(wire.normal) || !std::isfinite(wire.yaw) ||
      !std::isfinite(wire.force_n) || !std::isfinite(wire.duration_s) || !std::isfinite(wire.speed) ||
      !std::isfinite(wire.window_min_n) || !std::isfinite(wire.window_max_n) || !std::isfinite(wire.blob_radius_m) ||
      !std::isfinite(wire.required_overlap)) {
    return std::nullopt;
  }
  SkillGoal message;
  message.vehicle_id = *vehicle_id;
  message.goal_id = wire.goal_id;
  message.kind = *kind;
  message.cancel = wire.cancel;
  message.target = fromWire(wire.target);
  message.normal = fromWire(wire.normal);
  message.yaw = wire.yaw;
  message.force_n = wire.force_n;
  message.duration_s = wire.duration_s;
  message.speed = wire.speed;
  message.camera_on = wire.camera_on;
  message.spray_on = wire.spray_on;
  message.keep_payload = wire.keep_payload;
  message.payload = *payload;
  message.window_min_n = wire.window_min_n;
  message.window_max_n = wire.window_max_n;
  message.blob_radius_m = wire.blob_radius_m;
  message.required_overlap = wire.required_overlap;
  return message;
}

std::optional<std::string> toWire(const SkillStatus& message, bondline_bus_SkillStatus& wire) {
  wire = {};
  const auto kind = toWire(message.kind);
  const auto state = toWire(message.state);
  const auto failure = toWire(message.failure);
  if (!kind) return std::string("kind is not a known SkillKind");
  if (!state) return std::string("state is not a known SkillState");
  if (!failure) return std::string("failure is not a known SkillFailure");
  if (Problem problem = firstOf({copyString(message.vehicle_id, wire.vehicle_id, "vehicle_id", true),
                                 copyString(message.reason, wire.reason, "reason", false),
                                 requireFinite(message.progress, "progress"),
                                 requireFinite(message.remaining_s, "remaining_s"),
                                 requireFinite(message.agent_time_s, "agent_time_s"),
                                 requireFinite(message.outside_window_s, "outside_window_s"),
                                 requireFinite(message.face_overlap, "face_overlap")})) {
    return problem;
  }
  wire.goal_id = message.goal_id;
  wire.kind = *kind;
  wire.state = *state;
  wire.progress = message.progress;
  wire.remaining_s = message.remaining_s;
  wire.agent_time_s = message.agent_time_s;
  wire.failure = *failure;
  wire.outside_window_s = message.outside_window_s;
  wire.face_overlap = message.face_overlap;
  return std::nullopt;
}

std::optional<SkillStatus> fromWire(const bondline_bus_SkillStatus& wire) {
  const auto vehicle_id = readString(wire.vehicle_id);
  const auto reason = readString(wire.reason);
  const auto kind = fromWire(wire.kind);
  const auto state = fromWire(wire.state);
  const auto failure = fromWire(wire.failure);
  if (!vehicle_id || !reason || !kind || !state || !failure || !std::isfinite(wire.progress) ||
      !std::isfinite(wire.remaining_s) || !std::isfinite(wire.agent_time_s) || !std::isfinite(wire.outside_window_s) ||
      !std::isfinite(wire.face_overlap)) {
    return std::nullopt;
  }
  SkillStatus message;
  message.vehicle_id = *vehicle_id;
  message.goal_id = wire.goal_id;
  message.kind = *kind;
  message.state = *state;
  message.progress = wire.progress;
  message.remaining_s = wire.remaining_s;
  message.agent_time_s = wire.agent_time_s;
  message.failure = *failure;
  message.reason = *reason;
  message.outside_window_s = wire.outside_window_s;
  message.face_overlap = wire.face_overlap;
  return message;
}

std::optional<std::string> toWire(const VehicleStateMessage& message, bondline_bus_VehicleState& wire) {
  wire = {};
  const auto active_skill = toWire(message.active_skill);
  if (!active_skill) return std::string("active_skill is not a known SkillKind");
  if (!allFinite(message.pose.orientation)) return std::string("pose.orientation is not finite");
  if (Problem problem = firstOf({copyString(message.vehicle_id, wire.vehicle_id, "vehicle_id", true),
                                 requireFinite(message.time_s, "time_s"),
                                 requireFinite(message.pose.position, "pose.position"),
                                 requireFinite(message.twist.linear, "twist.linear"),
                                 requireFinite(message.twist.angular, "twist.angular"),
                                 requireFinite(message.state_of_charge, "state_of_charge"),
                                 requireFinite(message.remaining_flight_time_s, "remaining_flight_time_s"),
                                 requireFinite(message.joint_positions, "joint_positions"),
                                 requireFinite(message.filtered_force_world, "filtered_force_world")})) {
    return problem;
  }
  const Quaternion& orientation = message.pose.orientation;
  wire.time_s = message.time_s;
  wire.position = toWire(message.pose.position);
  wire.orientation = {orientation.w(), orientation.x(), orientation.y(), orientation.z()};
  wire.linear_velocity = toWire(message.twist.linear);
  wire.angular_velocity = toWire(message.twist.angular);
  wire.state_of_charge = message.state_of_charge;
  wire.remaining_flight_time_s = message.remaining_flight_time_s;
  wire.joint_positions = toWire(message.joint_positions);
  wire.filtered_force_world = toWire(message.filtered_force_world);
  wire.in_contact = message.in_contact;
  wire.armed = message.armed;
  wire.active_skill = *active_skill;
  wire.active_goal_id = message.active_goal_id;
  wire.unattended_after_kind = bondline_bus_SKILL_NONE;
  wire.unattended_end_s = -1.0;
  if (const auto& unattended = message.unattended) {
    const auto after_kind = toWire(unattended->after_kind);
    if (!after_kind) return std::string("unattended.after_kind is not a known SkillKind");
    if (unattended->after_goal_id == 0) return std::string("unattended.after_goal_id must be > 0");
    if (Problem problem = firstOf({requireFinite(unattended->goal_end_s, "unattended.goal_end_s"),
                                   requireFinite(unattended->start_s, "unattended.start_s"),
                                   requireFinite(unattended->end_s.value_or(0.0), "unattended.end_s")})) {
      return problem;
    }
    if (unattended->end_s && *unattended->end_s < 0.0) return std::string("unattended.end_s must be >= 0");
    wire.unattended_after_goal_id = unattended->after_goal_id;
    wire.unattended_after_kind = *after_kind;
    wire.unattended_goal_end_s = unattended->goal_end_s;
    wire.unattended_start_s = unattended->start_s;
    wire.unattended_end_s = unattended->end_s.value_or(-1.0);
    wire.unattended_released_payload = unattended->released_payload;
  }
  return std::nullopt;
}

std::optional<VehicleStateMessage> fromWire(const bondline_bus_VehicleState& wire) {
  const auto vehicle_id = readString(wire.vehicle_id);
  const auto active_skill = fromWire(wire.active_skill);
  if (!vehicle_id || !active_skill || !std::isfinite(wire.time_s) || !isFinite(wire.position) ||
      !isFinite(wire.orientation) || !isFinite(wire.linear_velocity) || !isFinite(wire.angular_velocity) ||
      !std::isfinite(wire.state_of_charge) || !std::isfinite(wire.remaining_flight_time_s) ||
      !isFinite(wire.joint_positions) || !isFinite(wire.filtered_force_world)) {
    return std::nullopt;
  }
  VehicleStateMessage message;
  message.vehicle_id = *vehicle_id;
  message.time_s = wire.time_s;
  message.pose.position = fromWire(wire.position);
  message.pose.orientation = Quaternion(wire.orientation.w, wire.orientation.x, wire.orientation.y, wire.orientation.z);
  message.twist.linear = fromWire(wire.linear_velocity);
  message.twist.angular = fromWire(wire.angular_velocity);
  message.state_of_charge = wire.state_of_charge;
  message.remaining_flight_time_s = wire.remaining_flight_time_s;
  message.joint_positions = fromWire(wire.joint_positions);
  message.filtered_force_world = fromWire(wire.filtered_force_world);
  message.in_contact = wire.in_contact;
  message.armed = wire.armed;
  message.active_skill = *active_skill;
  message.active_goal_id = wire.active_goal_id;
  if (wire.unattended_after_goal_id != 0) {
    const auto after_kind = fromWire(wire.unattended_after_kind);
    if (!after_kind || !std::isfinite(wire.unattended_goal_end_s) || !std::isfinite(wire.unattended_start_s) ||
        !std::isfinite(wire.unattended_end_s)) {
      return std::nullopt;
    }
    UnattendedDetach unattended;
    unattended.after_goal_id = wire.unattended_after_goal_id;
    unattended.after_kind = *after_kind;
    unattended.goal_end_s = wire.unattended_goal_end_s;
    unattended.start_s = wire.unattended_start_s;
    if (wire.unattended_end_s >= 0.0) unattended.end_s = wire.unattended_end_s;
    unattended.released_payload = wire.unattended_released_payload;
    message.unattended = unattended;
  }
  return message;
}

std::optional<std::string> toWire(const DetectionMessage& message, bondline_bus_Detection& wire) {
  wire = {};
  if (Problem problem = firstOf({copyString(message.vehicle_id, wire.vehicle_id, "vehicle_id", true),
                                 requireFinite(message.time_s, "time_s"),
                                 requireFinite(message.position, "position"),
                                 requireFinite(message.normal, "normal"),
                                 requireFinite(message.radius_m, "radius_m")})) {
    return problem;
  }
  wire.time_s = message.time_s;
  wire.position = toWire(message.position);
  wire.normal = toWire(message.normal);
  wire.radius_m = message.radius_m;
  wire.track_id = message.track_id;
  wire.locked = message.locked;
  return std::nullopt;
}

std::optional<DetectionMessage> fromWire(const bondline_bus_Detection& wire) {
  const auto vehicle_id = readString(wire.vehicle_id);
  if (!vehicle_id || !std::isfinite(wire.time_s) || !isFinite(wire.position) || !isFinite(wire.normal) ||
      !std::isfinite(wire.radius_m)) {
    return std::nullopt;
  }
  DetectionMessage message;
  message.vehicle_id = *vehicle_id;
  message.time_s = wire.time_s;
  message.position = fromWire(wire.position);
  message.normal = fromWire(wire.normal);
  message.radius_m = wire.radius_m;
  message.track_id = wire.track_id;
  message.locked = wire.locked;
  return message;
}

std::optional<std::string> toWire(const SensorTruthMessage& message, bondline_bus_SensorTruth& wire) {
  wire = {};
  const auto optionalFinite = [](const std::optional<double>& value, const char* field) -> Problem {
    return value ? requireFinite(*value, field) : std::nullopt;
  };
  if (Problem problem = firstOf({copyString(message.vehicle_id, wire.vehicle_id, "vehicle_id", true),
                                 copyString(message.sensor, wire.sensor, "sensor", false),
                                 copyString(message.bond_reason, wire.bond_reason, "bond_reason", false),
                                 requireFinite(message.time_s, "time_s"), requireFinite(message.position, "position"),
                                 requireFinite(message.axis, "axis"),
                                 optionalFinite(message.orientation_dot, "orientation_dot"),
                                 optionalFinite(message.placement_depth_m, "placement_depth_m"),
                                 optionalFinite(message.placement_error_m, "placement_error_m"),
                                 message.paint_centroid ? requireFinite(*message.paint_centroid, "paint_centroid")
                                                        : std::nullopt})) {
    return problem;
  }
  wire.release_index = message.release_index;
  wire.time_s = message.time_s;
  wire.bond_formed = message.bond_formed;
  wire.position = toWire(message.position);
  wire.axis = toWire(message.axis);
  wire.face = message.face;
  wire.has_orientation_dot = message.orientation_dot.has_value();
  wire.orientation_dot = message.orientation_dot.value_or(0.0);
  wire.has_placement_depth_m = message.placement_depth_m.has_value();
  wire.placement_depth_m = message.placement_depth_m.value_or(0.0);
  wire.has_placement_error_m = message.placement_error_m.has_value();
  wire.placement_error_m = message.placement_error_m.value_or(0.0);
  wire.has_paint_centroid = message.paint_centroid.has_value();
  wire.paint_centroid = toWire(message.paint_centroid.value_or(Vector3::Zero()));
  return std::nullopt;
}

std::optional<SensorTruthMessage> fromWire(const bondline_bus_SensorTruth& wire) {
  const auto vehicle_id = readString(wire.vehicle_id);
  const auto sensor = readString(wire.sensor);
  const auto bond_reason = readString(wire.bond_reason);
  if (!vehicle_id || vehicle_id->empty() || !sensor || !bond_reason || !std::isfinite(wire.time_s) ||
      !isFinite(wire.position) || !isFinite(wire.axis) ||
      (wire.has_orientation_dot && !std::isfinite(wire.orientation_dot)) ||
      (wire.has_placement_depth_m && !std::isfinite(wire.placement_depth_m)) ||
      (wire.has_placement_error_m && !std::isfinite(wire.placement_error_m)) ||
      (wire.has_paint_centroid && !isFinite(wire.paint_centroid))) {
    return std::nullopt;
  }
  SensorTruthMessage message;
  message.vehicle_id = *vehicle_id;
  message.release_index = wire.release_index;
  message.time_s = wire.time_s;
  message.sensor = *sensor;
  message.bond_formed = wire.bond_formed;
  message.bond_reason = *bond_reason;
  message.position = fromWire(wire.position);
  message.axis = fromWire(wire.axis);
  message.face = wire.face;
  if (wire.has_orientation_dot) message.orientation_dot = wire.orientation_dot;
  if (wire.has_placement_depth_m) message.placement_depth_m = wire.placement_depth_m;
  if (wire.has_placement_error_m) message.placement_error_m = wire.placement_error_m;
  if (wire.has_paint_centroid) message.paint_centroid = fromWire(wire.paint_centroid);
  return message;
}

}  // namespace bondline::bus::detail
