#pragma once
// The sensor-mount mission: a sprayer lays resin on a bridge surface, the aerial
// manipulator finds the blob, presses the sensor (hardener side) onto it for the
// cure time and lets go. This class decides what each vehicle does when; the
// vehicles' agents execute the skills on their own clocks.
//
// State tree (engine paths are "mission/active/<phase>/<step>"; statePath()
// drops the "mission/active/" part):
//
//   mission
//   ├─ active                 deep history: Paused resumes the exact step
//   │  ├─ preflight
//   │  ├─ spray      { transit, spraying, clear }
//   │  ├─ detect     { transit, search, lock }
//   │  ├─ approach
//   │  ├─ contact
//   │  ├─ cure       { hold, recover }
//   │  └─ detach
//   ├─ paused
//   ├─ completed
//   ├─ aborted(reason)
//   └─ failed(reason)
//
// What each step commands (S = sprayer, M = manipulator; n = site normal,
// standoff point = target + n * distance; "home hover" = take-off spot +
// return_altitude_m up, or the first known position if the vehicle was
// already flying at preflight):
//   preflight       nothing. Waits for a state at most state_freshness_s old from
//                   both vehicles, then checks each one's remaining flight time
//                   against its estimated share of the mission (policy
//                   estimates, distances at cruise speed, the cure) times
//                   (1 + battery_margin), and the time from spraying to contact
//                   against the worklife the same way. Timeout: failed.
//   spray/transit   S: take_off (only if its last state is not armed), then
//                   go_to(target + n * spray_standoff_m), facing the surface.
//   spray/spraying  S: spray(target, n, spray_duration_s). The worklife counts
//                   from the first time this goal is sent (the oldest resin
//                   cannot be older), and must be met by the contact start.
//   spray/clear     S: go_to(spray standoff + n * clear_distance_m, no lower than min_altitude_m). When it
//                   arrives the sprayer is released: go_to(home hover), then
//                   land; that runs on while the manipulator works.
//   detect/transit  M: take_off (if not armed), then go_to(target + n * detect_standoff_m).
//   detect/search   M: survey(target, n), re-sent when a pass ends without a
//                   lock; search_timeout_s without a usable lock: failed.
//   detect/lock     no new goal; collects locked detections near the site; when
//                   lock_detections of them agree within lock_tolerance_m their
//                   mean position and normal are the blob. lock_timeout_s: failed.
//   approach        M: approach(blob, blob normal, speed = hint or 0).
//   contact         M: contact(blob, blob normal, force_n). Contact begins at the
//                   first manipulator state with in_contact (or the skill's
//                   success): that stops the worklife deadline.
//                   An approach that fails (planning, not settled) or a contact
//                   that finds no surface (no_contact: nothing within its
//                   overshoot, or the press at its depth limit short of the
//                   force) goes back to detect (transit to the detect standoff,
//                   search, lock) and tries again, up to contact_retries times (0 by default);
//                   each retry's reason is kept in results.retries.
//   cure/hold       M: hold(force_n, duration = cure time still to go). The agent
//                   times the hold; the machine supervises with a deadline
//                   (cure start + cure_s + cure_margin_s + time out of contact).
//                   Contact lost = the hold fails with SkillFailure::contact_lost,
//                   or in_contact stays false for
//                   contact_debounce_s: -> recover (more than max_recoveries
//                   losses: failed).
//   cure/recover    M: contact(blob, blob normal, force_n); on success back to
//                   hold with the remaining time: the hold's last reported
//                   remaining_s, plus the time the agent kept counting after
//                   the last state that still reported contact (the agent's
//                   and the mission's seconds are taken as equal). Out of
//                   contact for more than max_out_of_contact_s in total (from
//                   the first state without contact, or the hold's failure,
//                   to the contact skill's success): failed.
//   detach          M: detach(blob, blob normal). Success: completed, and the
//                   manipulator is released: go_to(home hover), then land.
//
// Every skill but survey and hold has a deadline (policy *_timeout_s); a skill
// that fails or is cancelled by its agent fails the mission with the agent's
// reason. A lost vehicle (health) fails it with "vehicle <id> lost", unless it
// had already been released (its part done; then it is only a warning).
//
// Pause: in the motion steps (everything but contact, cure/hold and
// cure/recover) the working vehicle gets a cancel (it hovers where it is), and
// resume sends the step's goal again under a new id (a spray with the time it
// had left; a transit whose vehicle now reports armed goes on with go_to). In contact and cure nothing is sent: the force is kept because
// cutting it would spoil the bond; only advancing is held. Statuses that come in
// meanwhile are kept, and resume acts on them (a finished hold then goes on to
// detach; a lost contact to recover). The worklife and cure deadlines keep
// running while paused (the resin does not wait); step deadlines restart on
// resume. Abort, vehicle loss and those deadlines work while paused.
//
// Abort (and failure) makes the vehicles safe, skipping lost ones: a
// manipulator touching the surface (contact begun, cure, detach) gets detach (a
// running detach is kept); any vehicle that has flown then gets go_to(home
// hover) and land. A new goal pre-empts the running one, so a sprayer stops
// spraying at once.
//
// Messages: statuses count only with the goal id last sent to that vehicle
// (older ids are stale and ignored); states, detections and statuses from other
// vehicles, non-finite values and anything before start() are ignored (and
// counted). Feed messages after advance(now) to the mission time they arrived
// at. Nothing here reads a clock.
#include <functional>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "bondline/behaviors/behavior_result.hpp"
#include "bondline/behaviors/mission_command.hpp"
#include "bondline/behaviors/mission_report.hpp"
#include "bondline/behaviors/mission_state.hpp"
#include "bondline/behaviors/mission_policy.hpp"
#include "bondline/behaviors/skill_dispatcher.hpp"
#include "bondline/behaviors/state_machine.hpp"
#include "bondline/core/mission_messages.hpp"

namespace bondline::behaviors {

namespace detail {
class MissionMachine;
}

// One change of the mission's state, as a journal or an event stream records it.
struct MissionTransition {
  double time_s = 0.0;
  MissionStatePath from;
  MissionStatePath to;
};

class SensorMountMission {
 public:
  // Refuses an invalid spec or policy, naming every bad field.
  static Result<std::unique_ptr<SensorMountMission>, BehaviorCode> create(MissionSpec spec, MissionPolicy policy,
                                                                          SkillDispatcher& dispatcher);
  // A mission exactly as it was when snapshot() was taken; it continues from
  // there (do not call start). The dispatcher's ids must continue above the ids
  // in the snapshot.
  static Result<std::unique_ptr<SensorMountMission>, BehaviorCode> restore(const nlohmann::json& snapshot,
                                                                           SkillDispatcher& dispatcher);
  // The report of the mission a snapshot holds, without running it (e.g. which
  // vehicles a journaled mission still works with).
  static Result<MissionReport, BehaviorCode> reportFromSnapshot(const nlohmann::json& snapshot);
  ~SensorMountMission();
  SensorMountMission(const SensorMountMission&) = delete;
  SensorMountMission& operator=(const SensorMountMission&) = delete;

  Status<BehaviorCode> start(double now_s);
  // Fires due deadlines; call it with the mission time before feeding messages.
  Status<BehaviorCode> advance(double now_s);
  void onSkillStatus(const SkillStatus& status);
  void onVehicleState(const VehicleStateMessage& state);
  void onDetection(const DetectionMessage& detection);
  void onVehicleLost(const std::string& vehicle_id);

  // An operator's command; refused (with the reason) when illegal, e.g.
  // resume while running or abort after the end. An abort without a reason
  // says "aborted by the operator".
  Status<BehaviorCode> command(const MissionCommand& command);

  const MissionSpec& spec() const;
  const MissionPolicy& policy() const;
  MissionStatePath statePath() const;  // cure/hold, paused, completed, ...; not_started before start()
  std::string enginePath() const;      // the engine's own path, "mission/active/cure/hold"
  bool paused() const;
  bool finished() const;
  MissionOutcome outcome() const;
  std::string reason() const;
  double now() const;
  MissionReport report() const;
  // True while the mission still commands this vehicle: working for it, or
  // detaching, returning and landing after its part (which needs its statuses
  // fed even after finished()). False once it has landed, never flew, had a
  // return skill fail, or was lost; and for vehicles not in this mission.
  bool holdsVehicle(const std::string& vehicle_id) const;
  nlohmann::json snapshot() const;
  // Every state change, e.g. for a journal.
  void setTransitionListener(std::function<void(const MissionTransition&)> listener);

 private:
  explicit SensorMountMission(std::unique_ptr<detail::MissionMachine> machine);
  std::unique_ptr<detail::MissionMachine> machine_;
};

}  // namespace bondline::behaviors
