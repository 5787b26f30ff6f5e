#include "bondline/agents/skills/skill_agent.hpp"

#include <optional>
#include <string>
#include <tuple>

#include "bondline/core/logging.hpp"

namespace bondline::skills {

namespace {

ComputeWorker& plannerOf(AgentServices services,
                                    std::unique_ptr<InlineComputeWorker>& inline_planner,
                                    double latency_s) {
  if (services.planner) return *services.planner;
  inline_planner = std::make_unique<InlineComputeWorker>(latency_s);
  return *inline_planner;
}

// Why the skill fails when the stack refused its setpoint(s); built only then
// (a string per tick otherwise, for the rare refusal).
std::string rejectionReason(std::optional<control::ControlCode> joint, std::optional<control::ControlCode> flight) {
  std::string rejected;
  if (joint) rejected = std::string("joint setpoint (") + control::toString(*joint) + ")";
  if (flight) {
    rejected += (rejected.empty() ? "" : " and ") + std::string("flight setpoint (") + control::toString(*flight) + ")";
  }
  return "the control stack rejected the skill's " + rejected + "; the vehicle kept the previous one";
}

}  // namespace

SkillAgent::SkillAgent(VehicleHardware& hardware, const ControllerParameters& controller, double gravity,
                       const SkillParameters& parameters, const PerceptionParameters& perception,
                       AgentServices services)
    : hardware_(hardware),
      model_(hardware.parameters()),
      mounted_sensor_(model_.arm ? model_.arm->sensor : SensorPayload{}),
      sensors_(services.sensors),
      stack_(model_, controller, gravity),
      executor_(model_, controller, gravity, parameters, services.copies,
                plannerOf(services, inline_planner_, parameters.approach.planning_latency_s)) {
  if (hardware.parameters().camera) {
    ComputeWorker* worker = services.perception;
    if (!worker) {
      inline_perception_worker_ = std::make_unique<InlineComputeWorker>(perception.processing_latency_s);
      worker = inline_perception_worker_.get();
    }
    perception_ = std::make_unique<perception::OffTickPerception>(perception, *hardware.parameters().camera,
                                                                  hardware.parameters().id, *worker);
  }
}

void SkillAgent::submit(const SkillGoal& goal, double time_s) {
  if (const logging::Logger log(logging::Component::agents); log.enabled(logging::Level::debug)) {
    log.debug("goal " + std::to_string(goal.goal_id) + " " + skillKindName(goal.kind) + (goal.cancel ? " (cancel)" : "") +
                  " at agent time " + logging::fixed(time_s) + " s",
              {{}, hardware_.parameters().id});
  }
  if (!goal.cancel && !goal.payload.empty()) {
    if (const auto problem = takePayload(goal.payload)) {
      executor_.refuse(goal, time_s, "payload: " + *problem);
      return;
    }
  }
  // A new search starts from nothing: no stale track, no old estimate.
  if (perception_ && goal.kind == SkillKind::survey && !goal.cancel) perception_->reset(time_s);
  executor_.submit(goal, time_s, estimate_);
}

std::optional<std::string> SkillAgent::takePayload(const std::string& name) {
  if (!model_.arm) return "the vehicle has no arm to carry a sensor";
  const SensorPayload& own = hardware_.parameters().arm->sensor;
  const SensorPayload* entry = sensors_ ? sensors_->find(name) : (name == own.name ? &own : nullptr);
  if (!entry) {
    return "unknown sensor '" + name + "' (known: " + (sensors_ ? sensors_->names() : own.name) + ")";
  }
  if (stack_.armed()) {
    // Only the ground crew mounts sensors.
    if (sensor_on_rod_ && mounted_sensor_.name == name) return std::nullopt;
    return sensor_on_rod_ ? "the vehicle is flying with '" + mounted_sensor_.name + "', not '" + name +
                                "': a sensor is mounted on the ground"
                          : "the vehicle has released its sensor: '" + name + "' is mounted on the ground";
  }
  const bool geometry_changed = entry->thickness() != mounted_sensor_.thickness();
  mounted_sensor_ = *entry;
  sensor_on_rod_ = true;
  applySensorModel(geometry_changed);
  return std::nullopt;
}

void SkillAgent::applySensorModel(bool geometry_changed) {
  if (!model_.arm) return;
  model_.arm->sensor = mounted_sensor_;
  // Released: the rod is bare, the geometry stays (the detach backs off from
  // where the face was).
  if (!sensor_on_rod_) model_.arm->sensor.mass_kg = 0.0;
  stack_.setVehicleModel(model_);
  executor_.setVehicleModel(geometry_changed);
}

std::vector<DetectionMessage> SkillAgent::takeDetections() {
  return perception_ ? perception_->takeDetections() : std::vector<DetectionMessage>{};
}

const std::vector<perception::PerceptionFrameReport>& SkillAgent::perceptionReports() const {
  static const std::vector<perception::PerceptionFrameReport> none;
  return perception_ ? perception_->reports() : none;
}

void SkillAgent::update(double time_s) {
  SensorReadings readings = hardware_.read();
  control::absorbReadings(estimate_, readings);
  if (readings.battery) {
    battery_ = *readings.battery;
    battery_received_ = true;
  }
  if (readings.force_torque) executor_.absorbForce(*readings.force_torque, estimate_);
  if (perception_) {
    // Most ticks carry nothing for the perception and have nothing in flight: two tests, no calls.
    if (readings.odometry || readings.color_image || readings.depth_image) {
      perception_->absorb(std::move(readings), estimate_, time_s);  // the frames are not read below
    }
    if (!perception_->idle()) perception_->deliver(time_s);
  }

  // A reference to the executor's tick: no copy of it here.
  const SkillTick& tick = executor_.update(time_s, estimate_);
  const flight::FlightCommand& command = tick.command;
  const bool armed_this_tick = command.armed && !stack_.armed();
  // A setpoint the stack refuses is never flown: it keeps the previous one,
  // the refusal is counted, and the skill that gave it fails (below).
  std::optional<control::ControlCode> joint_refusal;
  if (command.joints) {
    if (const auto joints = stack_.setJointSetpoint(*command.joints, tick.joint_rates); !joints) {
      ++rejected_setpoints_.joint;
      joint_refusal = joints.code();
    }
  }
  stack_.freezeVelocityIntegralAlong(command.contact_normal);
  if (armed_this_tick) {
    stack_.resetIntegrators();
    stack_.arm();
    // A new flight: the gripper holds whatever sensor is on the rod now (the
    // ground crew may have loaded one since the last release).
    payload_released_ = false;
    if (!sensor_on_rod_) {
      sensor_on_rod_ = true;
      applySensorModel(false);
    }
  } else if (!command.armed && stack_.armed()) {
    stack_.disarm();
  }
  std::optional<control::ControlCode> flight_refusal;
  if (const auto flight = stack_.setFlightSetpoint(command.setpoint); !flight) {
    ++rejected_setpoints_.flight;
    flight_refusal = flight.code();
    if (armed_this_tick) holdWhereItIs();
  }
  if (joint_refusal || flight_refusal) {
    const std::string reason = rejectionReason(joint_refusal, flight_refusal);
    logging::logger(logging::Component::agents).warn(reason, {{}, hardware_.parameters().id});
    executor_.setpointRejected(time_s, reason, stack_.flightSetpoint(), estimate_);
  }
  // Assigned into the member, whose rotor vector keeps its storage: no allocation per tick.
  actuators_ = stack_.update(time_s, estimate_);
  actuators_.spray_on = tick.spray_on;
  actuators_.camera_enabled = tick.camera_enabled;
  // Once let go, the gripper stays open for the rest of the flight, and the
  // vehicle is lighter by the sensor.
  if (tick.release_payload && !payload_released_ && sensor_on_rod_ && model_.arm) {
    sensor_on_rod_ = false;
    applySensorModel(false);
    // The press's reaction the joint integrators held is gone with the
    // sensor: kept on, it would whip the bare arm (a 130-240 N strike of the
    // rod on the surface after a cure that left a sideways load on the arm).
    stack_.resetJointIntegrators();
  }
  payload_released_ = payload_released_ || tick.release_payload;
  actuators_.release_payload = payload_released_;
  hardware_.write(actuators_);
}

void SkillAgent::holdWhereItIs() {
  // The setpoint the stack kept on the tick a flight starts is the last
  // flight's (or none): hold where the vehicle is instead.
  control::FlightSetpoint hold;
  hold.translation.position = estimate_.pose.position;
  hold.yaw = eulerFromQuaternion(estimate_.pose.orientation).yaw;
  // std::ignore: the estimate takes finite samples only, so the stack cannot refuse it.
  std::ignore = stack_.setFlightSetpoint(hold);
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
  message.unattended = executor_.unattended();
  return message;
}

}  // namespace bondline::skills
