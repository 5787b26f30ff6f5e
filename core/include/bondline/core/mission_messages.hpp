#pragma once
// The vocabulary between the orchestrator and the on-board agents: skill goals,
// skill status, vehicle state and detections. Plain C++ values; bus/ maps them
// to DDS types generated from IDL, behaviors/ and agents/ use them directly.
#include <cstdint>
#include <optional>
#include <string>

#include "bondline/core/frames.hpp"

namespace bondline {

enum class SkillKind : std::uint8_t {
  none = 0,
  take_off,
  go_to,
  hover,
  spray,     // target, normal, duration_s
  survey,    // target (search hint), normal: fly a pass and lock on a blob
  approach,  // target, normal: plan, correct (model in the loop), fly to standoff
  contact,   // target, normal, force_n: seek contact and settle at the force
  hold,      // force_n, duration_s: the cure; progress reports the remaining time
  detach,    // release the sensor, retreat along the normal
  land,
};

const char* skillKindName(SkillKind kind);
std::optional<SkillKind> skillKindFromName(const std::string& name);

// A command to one vehicle. A new goal pre-empts the running one; a goal with
// `cancel` set stops the running goal (the vehicle then hovers where it is).
struct SkillGoal {
  std::string vehicle_id;
  std::uint64_t goal_id = 0;  // unique per orchestrator, increasing
  SkillKind kind = SkillKind::none;
  bool cancel = false;
  Vector3 target = Vector3::Zero();    // m, world
  Vector3 normal = -Vector3::UnitX();  // outward surface normal, unit
  double yaw = 0.0;                    // rad (go_to)
  double force_n = 0.0;                // N (contact, hold)
  double duration_s = 0.0;             // s (spray, hold, hover)
  double speed = 0.0;                  // m/s, 0 = the vehicle's default
  // What the vehicle's equipment does during the goal. A scripted flight uses
  // these; the orchestrator's sensor-mount mission leaves them at their defaults.
  bool camera_on = false;     // go_to, hover: stream the RGB-D camera (the blob perception runs on it)
  bool spray_on = false;      // hover (sprayer): the nozzle is open for the whole hover
  bool keep_payload = false;  // detach: back off still holding the sensor (a pressing test), not let go
  // take_off, go_to (manipulator): the sensor on the rod, a sensor catalog
  // name. On the ground the agent takes it as the one the ground crew mounted
  // (its model of the vehicle follows); in the air it must be the one carried,
  // or the goal is rejected. Empty: whatever is on the rod.
  std::string payload;
  // hold: the resin's force window along the normal (N). The hold accounts,
  // at its tick rate, the time its filtered force lies outside it (or the
  // contact face off the blob, below) and reports it (SkillStatus). A
  // window_max_n of 0: no window given, nothing accounted.
  double window_min_n = 0.0;
  double window_max_n = 0.0;
  // hold, detach: the blob the mission locked is `target` (its centre) and
  // `normal`; this is its radius. With it the agent judges, from its own
  // estimate, how much of the sensor's glued face lies over the blob: the
  // hold counts the time below `required_overlap` as outside the window, and
  // a releasing detach keeps the sensor (SkillFailure::off_resin) rather than
  // let go of it there. 0: no blob given, no placement verdict.
  double blob_radius_m = 0.0;
  double required_overlap = 0.0;  // fraction of the glued face, (0, 1]
};

enum class SkillState : std::uint8_t { accepted = 0, running, succeeded, failed, cancelled };

const char* skillStateName(SkillState state);

// Why a goal did not succeed: what the orchestrator acts on. The status's
// `reason` adds the figures for people and logs; no code reads it.
enum class SkillFailure : std::uint8_t {
  none = 0,
  rejected,        // the goal was invalid for this vehicle; nothing changed
  cancelled,       // a cancel goal stopped it
  preempted,       // a newer goal replaced it
  planning,        // no feasible trajectory (path, time parametrisation, sampling, model correction)
  not_settled,     // the vehicle did not settle at the target within the timeout
  no_contact,      // the approach met no surface within its reach
  not_in_contact,  // a hold asked for while the tool is not on the surface
  contact_lost,    // the surface was lost during a hold
  invalid_setpoint,  // the control stack rejected the skill's setpoint (not finite); the vehicle kept the previous one
  off_resin,         // detach: the glued face was not over the blob, so the sensor was kept, not released
};

const char* skillFailureName(SkillFailure failure);
std::optional<SkillFailure> skillFailureFromName(const std::string& name);

struct SkillStatus {
  std::string vehicle_id;
  std::uint64_t goal_id = 0;
  SkillKind kind = SkillKind::none;
  SkillState state = SkillState::accepted;
  double progress = 0.0;     // 0..1
  double remaining_s = 0.0;  // s of the timed part still to go (hold: the cure)
  double agent_time_s = 0.0; // agent clock when this status was produced
  SkillFailure failure = SkillFailure::none;  // set when failed or cancelled
  std::string reason;        // the failure in words, with its figures
  // hold: s this goal's filtered force was outside the goal's window, or its
  // face off the blob (SkillGoal::window_max_n, blob_radius_m), counted at
  // the agent's tick rate.
  double outside_window_s = 0.0;
  // hold, detach: the fraction of the glued face over the blob as the agent
  // estimates it now (detach: when it decided to release or keep); -1: not judged.
  double face_overlap = -1.0;
};

// The agent's own account of what it did with no orchestrator to tell it:
// its goal `after_goal_id` (a contact or a hold) had ended with the tool on
// the surface, no orchestrator was there `skills.contact.unattended_margin_s`
// later, and the agent detached on its own (the failsafe). It is carried in
// every state until a goal other than a detach arrives, so an orchestrator
// that comes back reads what happened from the vehicle.
struct UnattendedDetach {
  std::uint64_t after_goal_id = 0;
  SkillKind after_kind = SkillKind::none;  // hold (the cure held in full) or contact
  double goal_end_s = 0.0;                 // agent clock: when that goal ended
  double start_s = 0.0;                    // agent clock: when the agent began to detach
  std::optional<double> end_s;             // agent clock: backed off (retract_m), hovering; none while backing off
  bool released_payload = false;           // the sensor was left on the surface (after a completed hold only)
};

struct VehicleStateMessage {
  std::string vehicle_id;
  double time_s = 0.0;  // agent clock
  Pose pose;
  Twist twist;
  double state_of_charge = 1.0;
  double remaining_flight_time_s = 0.0;
  Vector3 joint_positions = Vector3::Zero();  // rad (manipulator; zero otherwise)
  Vector3 filtered_force_world = Vector3::Zero();  // N
  bool in_contact = false;
  bool armed = false;
  SkillKind active_skill = SkillKind::none;
  std::uint64_t active_goal_id = 0;
  std::optional<UnattendedDetach> unattended;  // none unless the failsafe acted (see UnattendedDetach)
};

// The manipulator's current estimate of a paint blob, in the world frame.
struct DetectionMessage {
  std::string vehicle_id;
  double time_s = 0.0;
  Vector3 position = Vector3::Zero();  // m, world
  Vector3 normal = -Vector3::UnitX();  // unit, pointing away from the surface
  double radius_m = 0.0;
  int track_id = -1;
  bool locked = false;  // the filter has converged enough to act on
};

}  // namespace bondline
