// The state table of the sensor-mount mission: which event moves which state
// where. The behaviour behind each action is in mission_machine_steps.cpp.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "mission_machine.hpp"

namespace bondline::behaviors::detail {
namespace {

std::string seconds(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g s", value);
  return text;
}

}  // namespace

MissionMachine::MissionMachine(MissionSpec spec, MissionPolicy policy, SkillDispatcher& dispatcher)
    : spec_(std::move(spec)), policy_(policy), dispatcher_(dispatcher), normal_(spec_.normal.normalized()) {
  context_.sprayer.id = spec_.sprayer_id;
  context_.manipulator.id = spec_.manipulator_id;
  context_.cure.cure_s = spec_.cure_s;
  context_.cure.remaining_s = spec_.cure_s;
  buildTable();
  engine_.setContextCodec(ContextCodec{[this] { return toJson(context_); },
                                       [this](const nlohmann::json& json) -> Status<BehaviorCode> {
                                         MissionContext loaded;
                                         const std::vector<FieldIssue> errors = missionContextFromJson(json, loaded);
                                         if (!errors.empty()) {
                                           return failure(BehaviorCode::invalid_input, joinFieldIssues(errors));
                                         }
                                         if (loaded.sprayer.id != spec_.sprayer_id ||
                                             loaded.manipulator.id != spec_.manipulator_id) {
                                           return failure(BehaviorCode::invalid_input,
                                                          "vehicle ids differ from the spec's");
                                         }
                                         context_ = std::move(loaded);
                                         return {};
                                       }});
}

void MissionMachine::failWith(StateId source, const char* event, Guard guard,
                              std::function<std::string(const Event&)> reason) {
  engine_.addTransition(source, event, TransitionTarget::to(failed_), std::move(guard),
                        [this, reason = std::move(reason)](const Event& e) { setReason(reason(e)); });
}

void MissionMachine::buildTable() {
  StateMachine& m = engine_;
  active_ = m.addState("active", m.root());
  preflight_ = m.addState("preflight", active_);
  spray_ = m.addState("spray", active_);
  spray_transit_ = m.addState("transit", spray_);
  spraying_ = m.addState("spraying", spray_);
  spray_clear_ = m.addState("clear", spray_);
  detect_ = m.addState("detect", active_);
  detect_transit_ = m.addState("transit", detect_);
  search_ = m.addState("search", detect_);
  lock_ = m.addState("lock", detect_);
  approach_ = m.addState("approach", active_);
  contact_ = m.addState("contact", active_);
  cure_ = m.addState("cure", active_);
  hold_ = m.addState("hold", cure_);
  recover_ = m.addState("recover", cure_);
  detach_ = m.addState("detach", active_);
  paused_ = m.addState("paused", m.root());
  completed_ = m.addState("completed", m.root());
  aborted_ = m.addState("aborted", m.root());
  failed_ = m.addState("failed", m.root());
  m.setHistory(active_, HistoryKind::deep);
  leaf_states_ = {{preflight_, MissionState::preflight},
                  {spray_transit_, MissionState::spray_transit},
                  {spraying_, MissionState::spray_spraying},
                  {spray_clear_, MissionState::spray_clear},
                  {detect_transit_, MissionState::detect_transit},
                  {search_, MissionState::detect_search},
                  {lock_, MissionState::detect_lock},
                  {approach_, MissionState::approach},
                  {contact_, MissionState::contact},
                  {hold_, MissionState::cure_hold},
                  {recover_, MissionState::cure_recover},
                  {detach_, MissionState::detach},
                  {paused_, MissionState::paused},
                  {completed_, MissionState::completed},
                  {aborted_, MissionState::aborted},
                  {failed_, MissionState::failed}};

  // Phases keep the timeline; steps send their goals.
  for (const StateId phase : {preflight_, spray_, detect_, approach_, contact_, cure_, detach_}) {
    m.onExit(phase, [this](const Event& cause) { exitPhase(cause); });
  }
  for (const auto& [state, phase] : {std::pair{spray_, MissionPhase::spray}, {detect_, MissionPhase::detect}}) {
    // Init-captures: clang 14 (the fuzzers' compiler) cannot capture structured bindings.
    m.onEntry(state, [this, phase = phase](const Event& cause) { enterPhase(phase, cause); });
  }
  for (const auto& [state, phase] : {std::pair{approach_, MissionPhase::approach}, {contact_, MissionPhase::contact},
                                    {detach_, MissionPhase::detach}}) {
    m.onEntry(state, [this, state = state, phase = phase](const Event& cause) {
      enterPhase(phase, cause);
      enterStep(state, cause);
    });
  }
  for (const StateId step :
       {spray_transit_, spraying_, spray_clear_, detect_transit_, search_, lock_, hold_, recover_}) {
    m.onEntry(step, [this, step](const Event& cause) { enterStep(step, cause); });
  }
  m.onEntry(preflight_, [this](const Event& cause) {
    enterPhase(MissionPhase::preflight, cause);
    engine_.startTimer(kPreflightTimeout, engine_.now() + policy_.preflight_timeout_s, preflight_);
    engine_.dispatch(Event(kPreflightCheckEvent));
  });
  m.onEntry(cure_, [this](const Event& cause) {
    enterPhase(MissionPhase::cure, cause);
    if (cause.name == kResumeEvent || context_.cure.start_s) return;
    context_.cure.start_s = engine_.now();
    context_.cure.remaining_s = spec_.cure_s;
    restartCureDeadline();
  });
  m.onEntry(completed_, [this](const Event&) { enterTerminal(MissionOutcome::completed); });
  m.onEntry(aborted_, [this](const Event&) { enterTerminal(MissionOutcome::aborted); });
  m.onEntry(failed_, [this](const Event&) { enterTerminal(MissionOutcome::failed); });

  // From everywhere while the mission works or is paused.
  m.addTransition(active_, kPauseEvent, TransitionTarget::to(paused_), {}, [this](const Event&) { pauseStep(); });
  m.addTransition(paused_, kResumeEvent, TransitionTarget::historyOf(active_), {}, [this](const Event&) {
    if (!context_.pauses.empty()) context_.pauses.back().end_s = engine_.now();
  });
  for (const StateId working : {active_, paused_}) {
    m.addTransition(working, kAbortEvent, TransitionTarget::to(aborted_), {},
                    [this](const Event& e) { setReason(e.payloadAs<AbortRequest>()->reason); });
    failWith(working, kVehicleLostEvent, {},
             [](const Event& e) { return "vehicle " + *e.payloadAs<std::string>() + " lost"; });
    failWith(working, kWorklifeExpired, {}, [this](const Event&) {
      return "worklife expired: no contact within " + seconds(spec_.worklife_s) +
             " of the spray starting at t = " + seconds(context_.results.spray_start_s.value_or(0.0));
    });
    failWith(working, kCureDeadline, {}, [this](const Event&) {
      return "cure: the hold did not complete by its deadline t = " + seconds(context_.cure.deadline_s.value_or(0.0)) +
             " (cure_s + cure_margin_s + time out of contact)";
    });
  }
  // A hold that finishes while paused is a finished cure: its deadline stops.
  m.addInternalTransition(
      paused_, kSkillStatusEvent,
      [this](const Event& e) {
        return engine_.historyRecord(active_) == hold_ && stepStatusIs(e, SkillState::succeeded);
      },
      [this](const Event&) { markCureComplete(); });
  // Contact that begins while paused has begun: the worklife is met.
  m.addInternalTransition(
      paused_, kVehicleStateEvent,
      [this](const Event& e) {
        const auto* state = e.payloadAs<VehicleStateMessage>();
        return engine_.historyRecord(active_) == contact_ && state->vehicle_id == spec_.manipulator_id &&
               state->in_contact;
      },
      [this](const Event&) { markContactStart(); });
  addStepFailures();

  // Preflight.
  for (const char* event : {kPreflightCheckEvent, kVehicleStateEvent}) {
    m.addTransition(preflight_, event, TransitionTarget::to(spray_),
                    [this](const Event&) { return preflightVerdict().kind == PreflightVerdict::Kind::pass; });
    failWith(
        preflight_, event, [this](const Event&) { return preflightVerdict().kind == PreflightVerdict::Kind::fail; },
        [this](const Event&) { return preflightVerdict().reason; });
  }
  failWith(preflight_, kPreflightTimeout, {}, [this](const Event&) {
    std::string missing;
    for (const VehicleContext* vehicle : {&context_.sprayer, &context_.manipulator}) {
      const bool fresh =
          vehicle->has_state && engine_.now() - vehicle->state_received_at_s <= policy_.state_freshness_s;
      if (!fresh) missing += (missing.empty() ? "" : ", ") + vehicle->id;
    }
    return "preflight: no fresh state from " + missing + " within " + seconds(policy_.preflight_timeout_s);
  });

  const auto succeeded = [this](const Event& e) { return stepStatusIs(e, SkillState::succeeded); };
  const auto take_off_done = [this, succeeded](const Event& e) { return succeeded(e) && context_.step_stage == 0; };
  // Spray.
  m.addInternalTransition(spray_transit_, kSkillStatusEvent, take_off_done,
                          [this](const Event&) { advanceTransitStage(spray_transit_); });
  m.addTransition(spray_transit_, kSkillStatusEvent, TransitionTarget::to(spraying_), succeeded);
  m.addTransition(spraying_, kSkillStatusEvent, TransitionTarget::to(spray_clear_), succeeded,
                  [this](const Event&) { context_.results.spray_end_s = engine_.now(); });
  m.addTransition(spray_clear_, kSkillStatusEvent, TransitionTarget::to(detect_), succeeded,
                  [this](const Event&) { startReturn(context_.sprayer, false); });

  // Detect.
  m.addInternalTransition(detect_transit_, kSkillStatusEvent, take_off_done,
                          [this](const Event&) { advanceTransitStage(detect_transit_); });
  m.addTransition(detect_transit_, kSkillStatusEvent, TransitionTarget::to(search_), succeeded);
  const auto usable = [this](const Event& e) { return usableDetection(e); };
  m.addTransition(search_, kDetectionEvent, TransitionTarget::to(lock_), usable);
  for (const StateId step : {search_, lock_}) {
    // A pass that ended without a lock: fly another.
    m.addInternalTransition(step, kSkillStatusEvent, succeeded, [this, step](const Event&) { issueStepGoal(step); });
  }
  failWith(search_, kSearchTimeout, {}, [this](const Event&) {
    return "detect: no usable paint blob locked within " + seconds(policy_.search_timeout_s) + " of searching";
  });
  m.addInternalTransition(lock_, kDetectionEvent, usable,
                          [this](const Event& e) { addLockSample(*e.payloadAs<DetectionMessage>()); });
  m.addTransition(lock_, kBlobLockedEvent, TransitionTarget::to(approach_));
  failWith(lock_, kLockTimeout, {}, [this](const Event&) {
    return "detect: the blob lock was not confirmed within " + seconds(policy_.lock_timeout_s) + " (" +
           std::to_string(policy_.lock_detections) + " agreeing detections needed)";
  });

  // Approach, contact, detach.
  m.addTransition(approach_, kSkillStatusEvent, TransitionTarget::to(contact_), succeeded);
  m.addInternalTransition(
      contact_, kVehicleStateEvent,
      [this](const Event& e) {
        const auto* state = e.payloadAs<VehicleStateMessage>();
        return state->vehicle_id == spec_.manipulator_id && state->in_contact && !context_.results.contact_start_s;
      },
      [this](const Event&) { markContactStart(); });
  m.addTransition(contact_, kSkillStatusEvent, TransitionTarget::to(cure_), succeeded,
                  [this](const Event&) { markContactStart(); });
  // Back off, find the blob again, try again (bounded; the worklife still runs).
  for (const StateId step : {approach_, contact_}) {
    m.addTransition(step, kSkillStatusEvent, TransitionTarget::to(detect_),
                    [this](const Event& e) { return retryable(e); }, [this](const Event& e) { beginRetry(e); });
  }
  addCureTransitions();
  m.addTransition(detach_, kSkillStatusEvent, TransitionTarget::to(completed_), succeeded);
}

void MissionMachine::addStepFailures() {
  failWith(
      active_, kSkillStatusEvent,
      [this](const Event& e) { return stepStatusIs(e, SkillState::failed) || stepStatusIs(e, SkillState::cancelled); },
      [this](const Event& e) { return stepFailureReason(e); });
  failWith(active_, kStepDeadline, {}, [this](const Event& e) {
    const SkillGoal& goal = vehicleFor(roleOf(engine_.historyRecord(active_).value_or(preflight_))).goal.goal;
    return lastStepPath().text() + ": " + skillKindName(goal.kind) + " on " + goal.vehicle_id +
           " did not finish by its deadline t = " + seconds(e.payloadAs<TimerExpired>()->deadline_s);
  });
}

void MissionMachine::addCureTransitions() {
  StateMachine& m = engine_;
  const auto succeeded = [this](const Event& e) { return stepStatusIs(e, SkillState::succeeded); };
  // Before the contact debounce: the tool left the surface because the cure
  // was done and nobody came to say so (the hold's own status may be gone
  // with the orchestrator that was away). The detach step's goal takes the
  // agent's detach over.
  m.addTransition(
      hold_, kVehicleStateEvent, TransitionTarget::to(detach_),
      [this](const Event& e) { return detachedUnattendedAfterHold(e); },
      [this](const Event& e) { takeUnattendedAccount(e); });
  const auto too_many = [this](const Event&) {
    return "cure: contact lost " + std::to_string(context_.cure.contact_lost_count + 1) + " times, more than the " +
           std::to_string(policy_.max_recoveries) + " recoveries allowed";
  };
  m.addTransition(hold_, kSkillStatusEvent, TransitionTarget::to(detach_), succeeded,
                  [this](const Event&) { markCureComplete(); });
  const auto contact_lost = [this](const Event& e) { return holdFailedForContactLoss(e); };
  failWith(
      hold_, kSkillStatusEvent, [this, contact_lost](const Event& e) { return contact_lost(e) && tooManyRecoveries(); },
      too_many);
  m.addTransition(hold_, kSkillStatusEvent, TransitionTarget::to(recover_), contact_lost,
                  [this](const Event&) { beginRecovery(); });
  m.addInternalTransition(
      hold_, kVehicleStateEvent,
      [this](const Event& e) { return e.payloadAs<VehicleStateMessage>()->vehicle_id == spec_.manipulator_id; },
      [this](const Event&) { updateContactDebounce(); });
  failWith(
      hold_, kContactDebounce, [this](const Event&) { return tooManyRecoveries(); }, too_many);
  m.addTransition(hold_, kContactDebounce, TransitionTarget::to(recover_), {},
                  [this](const Event&) { beginRecovery(); });
  m.addTransition(recover_, kSkillStatusEvent, TransitionTarget::to(hold_), succeeded,
                  [this](const Event&) { endRecovery(); });
  for (const StateId step : {contact_, cure_}) {
    failWith(step, kResinSpoiledEvent, {}, [this](const Event&) { return resinSpoiledReason(); });
  }
  failWith(recover_, kRecoverDeadline, {}, [this](const Event&) {
    return "cure: out of contact for more than " + seconds(policy_.max_out_of_contact_s) + " in total";
  });
}

MissionStatePath MissionMachine::pathOf(StateId state) const {
  for (const auto& [leaf, named] : leaf_states_) {
    if (leaf == state) return named;
  }
  return MissionState::not_started;
}

std::optional<MissionStatePath> MissionMachine::pausedIn() const {
  if (!paused()) return std::nullopt;
  const auto record = engine_.historyRecord(active_);
  if (!record) return std::nullopt;
  return pathOf(*record);
}

}  // namespace bondline::behaviors::detail
