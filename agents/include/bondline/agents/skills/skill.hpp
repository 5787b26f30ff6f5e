#pragma once
// A skill is one thing an agent can be asked to do (mission_messages.hpp):
// take off, go to, hover, spray, survey, approach, contact, hold, detach, land.
// It runs on the agent's clock: `update` gets the time and the estimate and
// returns the setpoint for this tick. A skill that has succeeded keeps
// returning its final command (hover where it ended, keep pressing) until the
// executor replaces it, so the vehicle is never without a setpoint.
#include <optional>
#include <string>

#include "bondline/agents/control/flight_control_stack.hpp"
#include "bondline/agents/flight/flight_command.hpp"
#include "bondline/core/mission_messages.hpp"

namespace bondline::skills {

struct SkillInputs {
  double time_s = 0.0;
  const control::VehicleEstimate& estimate;
  // The setpoint the vehicle is flying now (the last tick's, while armed):
  // a skill that starts in the air holds or leaves from it, not from the
  // estimate, so handing over from one skill to the next is no step in the
  // reference. Null on the ground. A pointer to the executor's copy, valid
  // for the call: no 80-byte copy per tick.
  const control::FlightSetpoint* flown = nullptr;
};

// What the agent writes this tick besides the flight setpoint.
struct SkillTick {
  flight::FlightCommand command;
  bool spray_on = false;        // the sprayer's nozzle
  bool camera_enabled = false;  // the RGB-D camera renders only when asked
  bool release_payload = false; // the end-effector lets go of the sensor
  Vector3 joint_rates = Vector3::Zero();  // rad/s reference rates when following a joint trajectory
};

enum class SkillPhase { running, succeeded, failed };

class Skill {
 public:
  virtual ~Skill() = default;
  virtual SkillTick update(const SkillInputs& inputs) = 0;
  // The skill needs the wrist sensor's filtered force: the contact skills,
  // and the approach, which ends at the standoff where the contact takes the
  // sensor's zero (its filters must be warm by then). The filter chain and
  // the stiffness estimator run only during such skills.
  virtual bool usesForceSensor() const { return false; }

  SkillPhase phase() const { return phase_; }
  double progress() const { return progress_; }
  double remainingSeconds() const { return remaining_s_; }
  SkillFailure failure() const { return failure_; }
  const std::string& reason() const { return reason_; }
  // The bond as the skill judges it (hold, detach; SkillStatus::outside_window_s
  // and face_overlap): the others leave them at 0 and -1.
  double outsideWindowSeconds() const { return outside_window_s_; }
  double faceOverlap() const { return face_overlap_; }

 protected:
  void succeed() {
    if (phase_ == SkillPhase::running) {
      phase_ = SkillPhase::succeeded;
      progress_ = 1.0;
      remaining_s_ = 0.0;
    }
  }
  void fail(SkillFailure failure, std::string reason) {
    if (phase_ == SkillPhase::running) {
      phase_ = SkillPhase::failed;
      failure_ = failure;
      reason_ = std::move(reason);
    }
  }
  void report(double progress, double remaining_s = 0.0) {
    progress_ = progress;
    remaining_s_ = remaining_s;
  }
  void reportBond(double outside_window_s, double face_overlap) {
    outside_window_s_ = outside_window_s;
    face_overlap_ = face_overlap;
  }

 private:
  SkillPhase phase_ = SkillPhase::running;
  double progress_ = 0.0;
  double remaining_s_ = 0.0;
  double outside_window_s_ = 0.0;
  double face_overlap_ = -1.0;
  SkillFailure failure_ = SkillFailure::none;
  std::string reason_;
};

}  // namespace bondline::skills
