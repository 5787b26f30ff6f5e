#include "bondline/agents/skills/skill_agent.hpp"

namespace bondline::skills {

namespace {

planning::PlanningWorker& plannerOf(AgentServices services,
                                    std::unique_ptr<planning::InlinePlanningWorker>& inline_planner,
                                    double latency_s) {
  if (services.planner) return *services.planner;
  inline_planner = std::make_unique<planning::InlinePlanningWorker>(latency_s);
  return *inline_planner;
}

}  // namespace

SkillAgent::SkillAgent(VehicleHardware& hardware, const ControllerParameters& controller, double gravity,
                       const SkillParameters& parameters, const PerceptionParameters& perception,
                       AgentServices services)
    : hardware_(hardware),
      stack_(hardware.parameters(), controller, gravity),
      executor_(hardware.parameters(), controller, gravity, parameters, services.copies,
                plannerOf(services, inline_planner_, parameters.approach.planning_latency_s)) {
  if (hardware.parameters().camera) {
    perception_ = std::make_unique<perception::BlobPerception>(perception, *hardware.parameters().camera,
                                                               hardware.parameters().id);
  }
}

void SkillAgent::submit(const SkillGoal& goal, double time_s) {
  // A new search starts from nothing: no stale track, no old estimate.
  if (perception_ && goal.kind == SkillKind::survey && !goal.cancel) perception_->reset();
  executor_.submit(goal, time_s, estimate_);
}

std::vector<DetectionMessage> SkillAgent::takeDetections() {
  std::vector<DetectionMessage> detections;
  detections.swap(detections_);
  return detections;
}

void SkillAgent::update(double time_s) {
  const SensorReadings readings = hardware_.read();
  control::absorbReadings(estimate_, readings);
  if (readings.battery) {
    battery_ = *readings.battery;
    battery_received_ = true;
  }
  if (readings.force_torque) executor_.absorbForce(*readings.force_torque, estimate_);
  perception_reports_.clear();
  if (perception_ && (readings.odometry || readings.color_image || readings.depth_image)) {
    perception_reports_ = perception_->absorb(readings, estimate_);
    if (auto detection = perception_->takeDetection(time_s)) detections_.push_back(std::move(*detection));
  }

  last_tick_ = executor_.update(time_s, estimate_);
  const flight::FlightCommand& command = last_tick_.command;
  if (command.joints) stack_.setJointSetpoint(*command.joints, last_tick_.joint_rates);
  stack_.freezeVelocityIntegralAlong(command.contact_normal);
  if (command.armed && !stack_.armed()) {
    stack_.resetIntegrators();
    stack_.arm();
    // A new flight: the gripper holds whatever sensor is on the rod now (the
    // ground crew may have loaded one since the last release).
    payload_released_ = false;
  } else if (!command.armed && stack_.armed()) {
    stack_.disarm();
  }
  stack_.setFlightSetpoint(command.setpoint);
  ActuatorCommand actuators = stack_.update(time_s, estimate_);
  actuators.spray_on = last_tick_.spray_on;
  actuators.camera_enabled = last_tick_.camera_enabled;
  // Once let go, the gripper stays open for the rest of the flight.
  payload_released_ = payload_released_ || last_tick_.release_payload;
  actuators.release_payload = payload_released_;
  hardware_.write(actuators);
}

VehicleStateMessage SkillAgent::state(double time_s) const {
  VehicleStateMessage message;
  message.vehicle_id = id();
  message.time_s = time_s;
  message.pose = estimate_.pose;
  message.twist = Twist{estimate_.linear_velocity, estimate_.angular_velocity};
  message.state_of_charge = battery_.state_of_charge;
  message.remaining_flight_time_s = battery_.remaining_flight_time_s;
  message.joint_positions = estimate_.joint_positions;
  message.filtered_force_world = executor_.filteredForce();
  message.in_contact = executor_.inContact();
  message.armed = stack_.armed();
  message.active_skill = executor_.activeKind();
  message.active_goal_id = executor_.activeGoalId();
  return message;
}

}  // namespace bondline::skills
