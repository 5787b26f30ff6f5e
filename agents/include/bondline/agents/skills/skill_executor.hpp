#pragma once
// Runs one vehicle's skills on the agent's clock. A goal is validated first: a
// bad one is answered with a failed status and changes nothing. A valid goal
// pre-empts the running one (reported cancelled). A cancel, or a skill that
// fails, hands over to a safe behaviour: hover where the vehicle is, or, when
// the tool is on a surface, lower the force and back off first. So the vehicle
// always has a setpoint. A cancel to a vehicle that is not flying (landed, idle,
// before its first odometry) leaves it disarmed. Timed skills (hover, hold) count on this clock, so a
// slow orchestrator cannot shorten or stretch a cure.
//
// Bounded patience: a contact or hold that succeeded leaves the tool pressed
// on the surface until the next goal. With no orchestrator there (setSupervised)
// `contact.unattended_margin_s` after that goal ended, the executor detaches
// on its own -- releasing the sensor after a completed hold (the bond is
// made), keeping it after a contact -- and hovers backed off. It never acts
// while a goal runs (the cure is never cut short), nor while an orchestrator is
// there (a mission paused in the cure keeps pressing). unattended() is its
// account; a detach goal that arrives afterwards takes the running detach over
// (it succeeds once the agent's own one has backed off) instead of starting a
// second one from the surface.
#include <memory>
#include <optional>
#include <vector>

#include "bondline/agents/compute_worker.hpp"
#include "bondline/agents/skills/contact_skills.hpp"
#include "bondline/agents/skills/skill.hpp"
#include "bondline/agents/control/controller_parameters.hpp"
#include "bondline/core/mission_messages.hpp"
#include "bondline/agents/skills/skill_parameters.hpp"
#include "bondline/core/vehicle_simulation.hpp"

namespace bondline::skills {

class SkillExecutor {
 public:
  // `copies` may be null (no model-in-the-loop correction). The references
  // and the factory must outlive the executor.
  SkillExecutor(const VehicleParameters& vehicle, const ControllerParameters& controller, double gravity,
                const SkillParameters& parameters, const VehicleSimulationFactory* copies,
                ComputeWorker& planner);

  void submit(const SkillGoal& goal, double time_s, const control::VehicleEstimate& estimate);
  // Answers the goal failed (rejected, `reason`) and changes nothing else: a
  // goal the agent refused before the executor saw it.
  void refuse(const SkillGoal& goal, double time_s, std::string reason);
  // The vehicle parameters it was built with changed (the agent's model: a
  // sensor mounted or released). With `geometry_changed` (a sensor of another
  // depth, on the ground) the arm kinematics and the contact session start
  // afresh; otherwise the session keeps its state and takes the new mass.
  void setVehicleModel(bool geometry_changed);
  // This tick's, kept until the next update (lastTick()).
  const SkillTick& update(double time_s, const control::VehicleEstimate& estimate);
  void absorbForce(const ForceTorqueSample& sample, const control::VehicleEstimate& estimate);
  // Whether an orchestrator is there to send the next goal (the agent's bus
  // link sees its goal writer alive). True until told otherwise.
  void setSupervised(bool orchestrator_present) { supervised_ = orchestrator_present; }
  // The failsafe's account (see the class comment); none unless it acted.
  const std::optional<UnattendedDetach>& unattended() const { return unattended_; }
  // The control stack rejected this tick's setpoint and flies `flown`, the
  // one it kept: a skill that commands what cannot be flown has failed. The
  // active goal fails (invalid_setpoint, `reason`) and the safe behaviour
  // takes over; the next tick's skill starts from `flown`, not from the
  // rejected setpoint.
  void setpointRejected(double time_s, const std::string& reason, const control::FlightSetpoint& flown,
                        const control::VehicleEstimate& estimate);

  // Status changes since the last call, oldest first: accepted, running
  // (at most `running_report_period_s` apart), then one final state.
  std::vector<SkillStatus> takeStatusUpdates();

  // What the latest update returned (default before the first).
  const SkillTick& lastTick() const { return tick_; }
  SkillKind activeKind() const { return active_ ? active_->kind : SkillKind::none; }
  std::uint64_t activeGoalId() const { return active_ ? active_->goal_id : 0; }
  // The running skill's own account of its timed part (a hold: the cure still to go).
  double activeRemainingSeconds() const { return skill_ ? skill_->remainingSeconds() : 0.0; }
  bool inContact() const { return session_ && session_->established; }
  // The wrist sensor's force in the world frame, less its offset (N): filtered
  // while the skill uses the sensor (Skill::usesForceSensor); otherwise the
  // filter chain is idle (it would run 500 times a second through the whole
  // flight for a figure only the telemetry shows) and this is the latest raw
  // reading.
  Vector3 filteredForce() const;
  // The filter chain runs (the skill uses the sensor).
  bool forceFiltering() const { return force_filtering_; }
  const ContactSession* contactSession() const { return session_ ? &*session_ : nullptr; }

  static constexpr double running_report_period_s = 0.5;

 private:
  struct ActiveGoal {
    std::uint64_t goal_id = 0;
    SkillKind kind = SkillKind::none;
    bool final_reported = false;
    double last_report_s = -1e9;
    bool camera_on = false;  // the goal's equipment, while its skill runs
    bool spray_on = false;
    std::optional<SkillState> final_state;
    double ended_s = 0.0;  // when the final state was reported
  };
  // The patience ran out: start the agent's own detach (see the class comment).
  void detachIfUnattended(double time_s);
  std::optional<std::string> validate(const SkillGoal& goal) const;
  std::unique_ptr<Skill> makeSkill(const SkillGoal& goal, const control::VehicleEstimate& estimate);
  std::unique_ptr<Skill> safeBehaviour(const control::VehicleEstimate& estimate);
  void startPending(const control::VehicleEstimate& estimate);
  void emit(const ActiveGoal& goal, SkillState state, double time_s, SkillFailure failure = SkillFailure::none,
            std::string reason = {});
  Vector3 holdJoints(const control::VehicleEstimate& estimate) const;

  const VehicleParameters& vehicle_;
  const ControllerParameters& controller_;
  double gravity_;
  SkillParameters parameters_;
  const VehicleSimulationFactory* copies_;
  ComputeWorker& planner_;
  std::shared_ptr<const ArmKinematics> kinematics_;  // with an arm: shared by the contact session and the plans
  std::optional<ContactSession> session_;
  bool force_filtering_ = false;
  // The latest reading while the chain is idle, as it came: rotated into the
  // world only when asked for (filteredForce).
  struct IdleForceReading {
    Vector3 force_tool = Vector3::Zero();
    Quaternion body_orientation = Quaternion::Identity();
    Vector3 joints = Vector3::Zero();
  };
  std::optional<IdleForceReading> idle_force_;
  std::unique_ptr<Skill> skill_;
  std::optional<ActiveGoal> active_;
  std::optional<SkillGoal> pending_;  // accepted, waiting for a valid estimate
  // The last tick's, the one place it is kept (the agent reads it here): its
  // command is what the vehicle flies, unless the stack refused the setpoint.
  SkillTick tick_;
  // The setpoint the stack kept when it refused tick_'s (setpointRejected):
  // what the vehicle flies until the next update.
  std::optional<control::FlightSetpoint> kept_setpoint_;
  std::vector<SkillStatus> statuses_;
  bool supervised_ = true;
  std::optional<UnattendedDetach> unattended_;
  bool unattended_skill_ = false;  // skill_ is the agent's own detach
};

}  // namespace bondline::skills
