#pragma once
// The sensor-mount mission's state table and behaviour (see
// sensor_mount_mission.hpp for what it does). Split over three files: the table
// (mission_machine_table.cpp), the steps and their goals
// (mission_machine_steps.cpp), and the bookkeeping of incoming messages and the
// vehicles' return flights (mission_machine_messages.cpp).
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bondline/behaviors/mission_policy.hpp"
#include "bondline/behaviors/skill_dispatcher.hpp"
#include "bondline/behaviors/state_machine.hpp"
#include "mission_context.hpp"

namespace bondline::behaviors::detail {

// Event names.
inline constexpr const char* kSkillStatusEvent = "skill_status";
inline constexpr const char* kVehicleStateEvent = "vehicle_state";
inline constexpr const char* kDetectionEvent = "detection";
inline constexpr const char* kVehicleLostEvent = "vehicle_lost";
inline constexpr const char* kPauseEvent = "pause";
inline constexpr const char* kResumeEvent = "resume";
inline constexpr const char* kAbortEvent = "abort";
inline constexpr const char* kPreflightCheckEvent = "preflight_check";
inline constexpr const char* kBlobLockedEvent = "blob_locked";
inline constexpr const char* kResinSpoiledEvent = "resin_spoiled";
// Timer names (each fires an event of the same name).
inline constexpr const char* kPreflightTimeout = "preflight_timeout";
inline constexpr const char* kStepDeadline = "step_deadline";
inline constexpr const char* kSearchTimeout = "search_timeout";
inline constexpr const char* kLockTimeout = "lock_timeout";
inline constexpr const char* kWorklifeExpired = "worklife_expired";
inline constexpr const char* kCureDeadline = "cure_deadline";
inline constexpr const char* kContactDebounce = "contact_debounce";
inline constexpr const char* kRecoverDeadline = "recover_deadline";

struct AbortRequest {
  std::string reason;
};

struct PreflightVerdict {
  enum class Kind { pending, pass, fail } kind = Kind::pending;
  std::string reason;
};

class MissionMachine {
 public:
  MissionMachine(MissionSpec spec, MissionPolicy policy, SkillDispatcher& dispatcher);
  MissionMachine(const MissionMachine&) = delete;
  MissionMachine& operator=(const MissionMachine&) = delete;

  StateMachine& engine() { return engine_; }
  const StateMachine& engine() const { return engine_; }
  const MissionSpec& spec() const { return spec_; }
  const MissionPolicy& policy() const { return policy_; }
  const MissionContext& context() const { return context_; }

  // Bookkeeping first, then the event to the table (mission_machine_messages.cpp).
  void onSkillStatus(const SkillStatus& status);
  void onVehicleState(const VehicleStateMessage& state);
  void onDetection(const DetectionMessage& detection);
  void onVehicleLost(const std::string& vehicle_id);

  bool paused() const { return engine_.isActive(paused_); }
  bool finished() const { return context_.outcome != MissionOutcome::in_progress; }
  bool started() const { return engine_.running(); }
  // The path of one of the engine's leaves ("mission/active/cure/hold" is
  // cure_hold); not_started for anything else.
  MissionStatePath pathOf(StateId state) const;
  std::optional<MissionStatePath> pausedIn() const;

 private:
  enum class Role { sprayer, manipulator };

  // Table (mission_machine_table.cpp).
  void buildTable();
  void addStepFailures();
  void addCureTransitions();
  void setReason(std::string reason) { context_.reason = std::move(reason); }
  void failWith(StateId source, const char* event, Guard guard, std::function<std::string(const Event&)> reason);

  // Steps (mission_machine_steps.cpp).
  Role roleOf(StateId step) const;
  VehicleContext& vehicleFor(Role role);
  bool holdsOnPause(StateId step) const;
  void enterPhase(MissionPhase phase, const Event& cause);
  void exitPhase(const Event& cause);
  void closeOpenRecords();
  void enterStep(StateId step, const Event& cause);
  void resumeHeldStep(StateId step);
  void issueStepGoal(StateId step);
  void startStepDeadline(StateId step, const SkillGoal& goal);
  void pauseStep();
  void advanceTransitStage(StateId step);
  bool stepStatusIs(const Event& event, SkillState state) const;
  MissionStatePath lastStepPath() const;
  std::string stepFailureReason(const Event& event) const;
  std::string stepFailureReason(const Event& event, const MissionStatePath& step) const;
  PreflightVerdict preflightVerdict() const;
  bool usableDetection(const Event& event) const;
  void addLockSample(const DetectionMessage& detection);
  void markContactStart();
  // MissionPolicy::resin: adds the time since the previous manipulator state
  // when the pressing force read is outside the window (from the first touch
  // to the detach), except while a hold runs: the hold counts at the agent's
  // rate and reports it (takeHoldFigures). True once the interruptions
  // exceed the resin's allowance.
  bool accountResinWindow(const VehicleStateMessage& state);
  // A hold's or detach's status: its bond figures into the cure and results;
  // true once the interruptions exceed the resin's allowance.
  bool takeBondFigures(const SkillStatus& status);
  // Before the manipulator's goal record is replaced: a hold still live
  // joins the ended holds with its figure so far, and is remembered.
  void foldReplacedHold();
  // The replaced hold's final status: the rest of its count (true: it was that).
  bool lateWordOfReplacedHold(const SkillStatus& status);
  void sumResinWindow();
  // The hold and detach goals carry the resin's window and the locked blob.
  SkillGoal withBondCheck(SkillGoal goal) const;
  std::string resinSpoiledReason() const;
  void markCureComplete();
  // The manipulator's state tells that its agent, with no orchestrator, ended
  // this mission's completed hold by detaching on its own (UnattendedDetach).
  bool detachedUnattendedAfterHold(const Event& event) const;
  void takeUnattendedAccount(const Event& event);
  void restartCureDeadline();
  void startRecoverDeadline();
  void beginRecovery();
  // A failed approach or contact that may be tried again from the detect standoff.
  bool retryable(const Event& event) const;
  void beginRetry(const Event& event);
  void endRecovery();
  void updateContactDebounce();
  bool tooManyRecoveries() const { return context_.cure.contact_lost_count + 1 > policy_.max_recoveries; }
  bool holdFailedForContactLoss(const Event& event) const;
  void enterTerminal(MissionOutcome outcome);

  // Goals and return flights (mission_machine_messages.cpp).
  SkillGoal goalFor(const VehicleContext& vehicle, SkillKind kind) const;
  std::uint64_t send(VehicleContext& vehicle, SkillGoal goal);
  void sendCancel(VehicleContext& vehicle);
  void startReturn(VehicleContext& vehicle, bool detach_first);
  void advanceReturn(VehicleContext& vehicle, const SkillStatus& status);
  VehicleContext* vehicleById(const std::string& id);

  // Geometry.
  Vector3 sprayStandoff() const;
  Vector3 clearPoint() const;
  Vector3 detectStandoff() const;
  double facingYaw() const;
  Vector3 blobPosition() const { return context_.results.blob_position.value_or(spec_.target); }
  Vector3 blobNormal() const { return context_.results.blob_normal.value_or(normal_); }

  MissionSpec spec_;
  MissionPolicy policy_;
  SkillDispatcher& dispatcher_;
  Vector3 normal_;  // the spec's normal, normalised
  MissionContext context_;
  StateMachine engine_{"mission"};
  StateId active_ = kNoState, preflight_ = kNoState;
  StateId spray_ = kNoState, spray_transit_ = kNoState, spraying_ = kNoState, spray_clear_ = kNoState;
  StateId detect_ = kNoState, detect_transit_ = kNoState, search_ = kNoState, lock_ = kNoState;
  StateId approach_ = kNoState, contact_ = kNoState;
  StateId cure_ = kNoState, hold_ = kNoState, recover_ = kNoState, detach_ = kNoState;
  StateId paused_ = kNoState, completed_ = kNoState, aborted_ = kNoState, failed_ = kNoState;
  // The naming of the engine's leaves as mission states (mission_state.hpp has their text).
  std::vector<std::pair<StateId, MissionState>> leaf_states_;
};

}  // namespace bondline::behaviors::detail
