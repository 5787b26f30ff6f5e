#pragma once
// The on-board agent of one vehicle when an orchestrator drives it: reads its
// hardware, keeps an estimate, runs the skill executor and the control stack,
// writes the actuators. It knows its vehicle only through the hardware
// interface; goals come in and statuses and state go out as the plain
// messages of core/mission_messages.hpp (bus/ carries them).
#include <memory>

#include "bondline/agents/control/flight_control_stack.hpp"
#include "bondline/agents/perception/blob_perception.hpp"
#include "bondline/agents/skills/skill_executor.hpp"
#include "bondline/core/vehicle_hardware.hpp"

namespace bondline::skills {

class SkillAgent {
 public:
  SkillAgent(VehicleHardware& hardware, const ControllerParameters& controller, double gravity,
             const SkillParameters& parameters, const VehicleSimulationFactory* copies,
             const PerceptionParameters& perception = PerceptionParameters{});

  void submit(const SkillGoal& goal, double time_s);
  // One control tick at the physics rate.
  void update(double time_s);

  std::vector<SkillStatus> takeStatusUpdates() { return executor_.takeStatusUpdates(); }
  // The blob perception's estimates since the last call (vehicles with a camera).
  std::vector<DetectionMessage> takeDetections();
  const perception::BlobPerception* perception() const { return perception_.get(); }
  VehicleStateMessage state(double time_s) const;
  // The estimate and the battery have both been heard from: a state before
  // that would report an empty battery at the origin.
  bool ready() const { return estimate_.valid && battery_received_; }

  const control::VehicleEstimate& estimate() const { return estimate_; }
  const SkillTick& lastTick() const { return last_tick_; }
  const SkillExecutor& executor() const { return executor_; }
  const std::string& id() const { return hardware_.parameters().id; }

 private:
  VehicleHardware& hardware_;
  control::FlightControlStack stack_;
  SkillExecutor executor_;
  control::VehicleEstimate estimate_;
  BatterySample battery_;
  SkillTick last_tick_;
  std::unique_ptr<perception::BlobPerception> perception_;  // with a camera only
  std::vector<DetectionMessage> detections_;
  bool payload_released_ = false;
  bool battery_received_ = false;
};

}  // namespace bondline::skills
