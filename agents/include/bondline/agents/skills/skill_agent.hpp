#pragma once
// The on-board agent of one vehicle, the one runtime of every run: reads its
// hardware, keeps an estimate, runs the skill executor and the control stack,
// writes the actuators. It knows its vehicle only through the hardware
// interface; goals come in and statuses and state go out as the plain
// messages of core/mission_messages.hpp, from an orchestrator over the bus
// (bus/) or from a scripted sequence in the same process (GoalSequence).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "bondline/agents/control/flight_control_stack.hpp"
#include "bondline/agents/perception/off_tick_perception.hpp"
#include "bondline/agents/skills/skill_executor.hpp"
#include "bondline/core/sensor_catalog.hpp"
#include "bondline/core/vehicle_hardware.hpp"

namespace bondline::skills {

// Setpoints the control stack refused (not finite) since the agent started.
// The vehicle kept flying the previous setpoint each time, and the goal
// whose skill gave it failed with SkillFailure::invalid_setpoint.
struct RejectedSetpoints {
  std::uint64_t flight = 0;
  std::uint64_t joint = 0;
  std::uint64_t total() const { return flight + joint; }
};

// What the agent is given besides its parameters; both may be null.
struct AgentServices {
  const VehicleSimulationFactory* copies = nullptr;  // model-in-the-loop rehearsals (none: plans flown uncorrected)
  // Plans off the control tick. Null: the agent runs each plan inline at the
  // first tick, usable after skills.approach.planning_latency_s (unit tests, tools).
  ComputeWorker* planner = nullptr;
  // Runs the camera's perception off the control tick. Null: each job runs
  // inline, usable after perception.processing_latency_s.
  ComputeWorker* perception = nullptr;
  // The sensors a goal's `payload` may name. Null: only the one the vehicle's
  // parameters start with.
  const SensorCatalog* sensors = nullptr;
};

class SkillAgent {
 public:
  // The parameters and services must outlive the agent.
  SkillAgent(VehicleHardware& hardware, const ControllerParameters& controller, double gravity,
             const SkillParameters& parameters, const PerceptionParameters& perception, AgentServices services);

  void submit(const SkillGoal& goal, double time_s);
  // Whether an orchestrator is there (SkillExecutor::setSupervised: the
  // bound on the agent's patience). Scripted agents are always supervised.
  void setSupervised(bool orchestrator_present) { executor_.setSupervised(orchestrator_present); }
  // One control tick at the physics rate.
  void update(double time_s);

  std::vector<SkillStatus> takeStatusUpdates() { return executor_.takeStatusUpdates(); }
  // The blob perception's estimates since the last call (vehicles with a camera).
  std::vector<DetectionMessage> takeDetections();
  // The perception off the tick (vehicles with a camera; null otherwise): what
  // it delivered at the latest update, its estimate and counters.
  const perception::OffTickPerception* perception() const { return perception_.get(); }
  // What the perception delivered at the latest update (oldest first; usually none or one).
  const std::vector<perception::PerceptionFrameReport>& perceptionReports() const;
  VehicleStateMessage state(double time_s) const;
  // The estimate and the battery have both been heard from: a state before
  // that would report an empty battery at the origin.
  bool ready() const { return estimate_.valid && battery_received_; }

  const control::VehicleEstimate& estimate() const { return estimate_; }
  const SkillTick& lastTick() const { return executor_.lastTick(); }
  const SkillExecutor& executor() const { return executor_; }
  const control::FlightControlStack& controlStack() const { return stack_; }
  const RejectedSetpoints& rejectedSetpoints() const { return rejected_setpoints_; }
  const std::string& id() const { return hardware_.parameters().id; }
  // The agent's model of its vehicle: the parameters with the sensor now on
  // the rod (mass 0 once released), what the control stack, the contact
  // skills and the planner's rehearsals use.
  const VehicleParameters& model() const { return model_; }
  // The sensor the ground crew mounted last (the vehicle's own until a goal names another).
  const SensorPayload* mountedSensor() const { return model_.arm ? &mounted_sensor_ : nullptr; }
  bool sensorOnRod() const { return sensor_on_rod_; }

 private:
  VehicleHardware& hardware_;
  // Before the stack and the executor: both are built from it and keep referring to it.
  VehicleParameters model_;
  SensorPayload mounted_sensor_;
  bool sensor_on_rod_ = true;
  const SensorCatalog* sensors_;
  control::FlightControlStack stack_;
  std::unique_ptr<InlineComputeWorker> inline_planner_;  // when no worker was given
  SkillExecutor executor_;
  control::VehicleEstimate estimate_;
  BatterySample battery_;
  ActuatorCommand actuators_;
  std::unique_ptr<InlineComputeWorker> inline_perception_worker_;  // when no worker was given
  std::unique_ptr<perception::OffTickPerception> perception_;  // with a camera only
  bool payload_released_ = false;
  bool battery_received_ = false;
  RejectedSetpoints rejected_setpoints_;

  void holdWhereItIs();
  // A goal's `payload`: taken on the ground, checked in the air. The reason
  // when the goal must be refused.
  std::optional<std::string> takePayload(const std::string& name);
  // The model follows the rod: the mounted sensor, or nothing after a release.
  void applySensorModel(bool geometry_changed);
};

}  // namespace bondline::skills
