#pragma once
// One vehicle's SkillAgent on a MockVehicleHardware, no world: the skills'
// tests drive it tick by tick on their own clock (1 kHz, as the simulation).
// By default the mock's state follows the flight setpoint exactly after each
// tick (position, velocity, yaw; the arm its joint setpoint), which is the
// "vehicle that flies what it is told" the skills assume; a test that needs
// the vehicle elsewhere turns `follow` off and sets the state itself.
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bondline/agents/contact/approach_geometry.hpp"
#include "bondline/agents/skills/skill_agent.hpp"
#include "bondline/scenario/scenario_parameters.hpp"
#include "support/mock_vehicle_hardware.hpp"

namespace bondline::testing {

// The reference vehicles (fly.yaml: the manipulator with its arm and camera,
// the sprayer with its nozzle), loaded once.
inline const VehicleSetup& referenceSetup(VehicleType type) {
  static const ScenarioParameters scenario =
      loadScenarioFile(std::string(BONDLINE_SOURCE_DIR) + "/configs/scenarios/fly.yaml");
  for (const VehicleSetup& setup : scenario.vehicles) {
    if (setup.vehicle.type == type) return setup;
  }
  throw std::runtime_error("fly.yaml lacks a vehicle of the type asked for");
}

inline KinematicState hoveringAt(const Vector3& position, double yaw = 0.0, const Vector3& joints = Vector3::Zero()) {
  KinematicState state;
  state.pose.position = position;
  state.pose.orientation = Quaternion(Eigen::AngleAxisd(yaw, Vector3::UnitZ()));
  state.joint_positions = joints;
  return state;
}

inline double yawOf(const Quaternion& orientation) { return eulerFromQuaternion(orientation).yaw; }

inline SkillGoal goalOf(SkillKind kind) {
  SkillGoal goal;
  goal.kind = kind;
  return goal;
}

struct RigOptions {
  VehicleType type = VehicleType::manipulator;
  SkillParameters skills;                      // the defaults unless a test changes them
  ComputeWorker* planner = nullptr;  // null: the agent's inline worker
  std::optional<KinematicState> start;         // hovering at 3 m (arm at home) unless given
  MirrorOptions mirror;
  bool battery = true;  // a battery sample with the first read
};

class SkillRig {
 public:
  static constexpr double kDt = 0.001;  // s, the physics rate the agent runs at

  explicit SkillRig(RigOptions options = {})
      : setup(referenceSetup(options.type)),
        skills(options.skills),
        hardware(setup.vehicle),
        agent(hardware, setup.controller, 9.81, skills, setup.perceptionParameters(),
              skills::AgentServices{nullptr, options.planner}) {
    KinematicState start = options.start ? *options.start
                                         : hoveringAt(Vector3(0.0, 0.0, 3.0), 0.0,
                                                      setup.vehicle.arm ? setup.vehicle.arm->home_pose : Vector3::Zero());
    hardware.startMirror(start, options.mirror);
    if (options.battery) {
      BatterySample battery;
      battery.state_of_charge = 0.8;
      battery.remaining_flight_time_s = 1200.0;
      battery.remaining_energy_j = 1e5;
      hardware.next().battery = battery;
    }
  }

  double time() const { return static_cast<double>(ticks_) * kDt; }

  // One tick: the test's hook (scripted samples), the agent, then the state follows.
  void step() {
    const double now = time();
    hardware.setTime(now);
    if (before_update) before_update(now);
    agent.update(now);
    collect();
    if (follow) followSetpoint();
    ++ticks_;
  }
  void run(double seconds) {
    const auto end = ticks_ + static_cast<long>(std::llround(seconds / kDt));
    while (ticks_ < end) step();
  }
  // Steps until `done` holds (checked after each tick) or `limit_s` passes; false on the limit.
  bool runUntil(const std::function<bool()>& done, double limit_s) {
    const auto end = ticks_ + static_cast<long>(std::llround(limit_s / kDt));
    while (ticks_ < end) {
      step();
      if (done()) return true;
    }
    return false;
  }

  std::uint64_t submit(SkillGoal goal) {
    goal.vehicle_id = setup.vehicle.id;
    goal.goal_id = next_goal_++;
    agent.submit(goal, time());
    collect();
    return goal.goal_id;
  }

  // The agent's statuses so far (after each tick and each submit), unless a GoalSequence takes them.
  void collect() {
    if (!collect_statuses) return;
    for (SkillStatus& status : agent.takeStatusUpdates()) statuses.push_back(std::move(status));
  }

  std::vector<SkillStatus> statusesOf(std::uint64_t goal_id) const {
    std::vector<SkillStatus> of;
    for (const SkillStatus& status : statuses) {
      if (status.goal_id == goal_id) of.push_back(status);
    }
    return of;
  }
  std::optional<SkillStatus> finalStatus(std::uint64_t goal_id) const {
    for (const SkillStatus& status : statuses) {
      if (status.goal_id == goal_id && status.state != SkillState::accepted && status.state != SkillState::running) {
        return status;
      }
    }
    return std::nullopt;
  }
  // Submits and steps until the goal's final status or `limit_s`; nullopt on the limit.
  std::optional<SkillStatus> runGoal(const SkillGoal& goal, double limit_s) {
    const std::uint64_t id = submit(goal);
    std::optional<SkillStatus> final;
    runUntil([&] { return (final = finalStatus(id)).has_value(); }, limit_s);
    return final;
  }

  // The vehicle flies exactly what the stack was given: position, velocity and
  // yaw of the flight setpoint, the joints their setpoint. Disarmed it stands.
  void followSetpoint() {
    KinematicState state = hardware.state();
    const skills::SkillTick& tick = agent.lastTick();
    if (tick.command.joints) {
      state.joint_positions = *tick.command.joints;
      state.joint_velocities = tick.joint_rates;
    }
    if (tick.command.armed) {
      const control::FlightSetpoint& setpoint = agent.controlStack().flightSetpoint();
      state.pose.position = setpoint.translation.position;
      state.linear_velocity = setpoint.translation.velocity;
      state.pose.orientation = Quaternion(Eigen::AngleAxisd(setpoint.yaw, Vector3::UnitZ())) * tilt;
    } else {
      state.linear_velocity = Vector3::Zero();
    }
    if (ground_z && state.pose.position.z() <= *ground_z) {
      state.pose.position.z() = *ground_z;
      state.linear_velocity.z() = std::max(0.0, state.linear_velocity.z());
    }
    hardware.setState(state);
  }

  // Moves the mirrored state (follow off).
  void place(const Vector3& position, const Vector3& velocity = Vector3::Zero()) {
    KinematicState state = hardware.state();
    state.pose.position = position;
    state.linear_velocity = velocity;
    hardware.setState(state);
  }

  const VehicleSetup& setup;
  SkillParameters skills;
  MockVehicleHardware hardware;
  skills::SkillAgent agent;
  bool follow = true;
  bool collect_statuses = true;     // off when a GoalSequence takes the statuses
  std::optional<double> ground_z;   // the body cannot go below this (landing)
  Quaternion tilt = Quaternion::Identity();  // the attitude the vehicle holds besides the setpoint's yaw
  std::function<void(double)> before_update;  // called before each agent update, at its time
  std::vector<SkillStatus> statuses;

 private:
  long ticks_ = 0;
  std::uint64_t next_goal_ = 1;
};

// A flat surface for the skills on it: the plane through `point` with outward
// normal `normal` pushes back `stiffness` times the contact face's depth in it
// (F = k * penetration, along the inward normal; no friction), read by the
// wrist sensor every 2 ms (500 Hz) in the tool frame together with the tool's
// weight and a sensor bias (the F/T zero must remove both).
struct SpringWall {
  Vector3 point{6.0, 0.0, 3.0};
  Vector3 normal{-1.0, 0.0, 0.0};  // outward, unit
  double stiffness = 1000.0;       // N/m
  Vector3 bias_tool = Vector3::Zero();  // N, the sensor's own offset
  bool present = true;             // false: the surface has gone

  // Feeds the rig's wrist sensor from the wall (replaces its before_update hook).
  void attach(SkillRig& rig) {
    rig.before_update = [this, &rig](double time_s) { sense(rig, time_s); };
  }
  // One tick of the sensor: a sample on every second millisecond.
  void sense(SkillRig& rig, double time_s) {
    if (std::lround(time_s / SkillRig::kDt) % 2 != 0) return;
    const KinematicState& state = rig.hardware.state();
    const Quaternion tool = state.pose.orientation * kinematics(rig).endEffectorInBody(state.joint_positions).orientation;
    const ArmParameters& arm = *rig.setup.vehicle.arm;
    const Vector3 weight(0.0, 0.0, (arm.tool_mass + arm.sensor.mass_kg) * 9.81);  // held up by the arm
    ForceTorqueSample sample;
    sample.time_s = time_s;
    sample.force_world = force(rig) * -normal + weight;
    sample.force_tool = tool.conjugate() * sample.force_world + bias_tool;
    rig.hardware.next().force_torque = sample;
  }
  Vector3 face(const SkillRig& rig) const {
    const KinematicState& state = rig.hardware.state();
    return kinematics(rig).endEffectorInWorld(state.pose, state.joint_positions).position;
  }
  double penetration(const SkillRig& rig) const { return (point - face(rig)).dot(normal); }
  double force(const SkillRig& rig) const { return present ? stiffness * std::max(0.0, penetration(rig)) : 0.0; }

  // Where the approach leaves the vehicle: the contact face `standoff_m` off the
  // wall in front of `point`, the arm at q*, facing the wall.
  KinematicState standoffState(const VehicleSetup& setup, double standoff_m) const {
    const ArmKinematics kinematics(*setup.vehicle.arm);
    const contact::ApproachGeometry geometry = contact::approachGeometry(kinematics, normal, 0.0);
    const Vector3 body = point + standoff_m * normal -
                         Quaternion(Eigen::AngleAxisd(geometry.yaw, Vector3::UnitZ())) * geometry.end_effector_in_body;
    return hoveringAt(body, geometry.yaw, geometry.joints);
  }
  SkillGoal contactGoal(double force_n) const {
    SkillGoal goal = goalOf(SkillKind::contact);
    goal.target = point;
    goal.normal = normal;
    goal.force_n = force_n;
    return goal;
  }

 private:
  const ArmKinematics& kinematics(const SkillRig& rig) const {
    if (!kinematics_) kinematics_ = std::make_shared<const ArmKinematics>(*rig.setup.vehicle.arm);
    return *kinematics_;
  }
  mutable std::shared_ptr<const ArmKinematics> kinematics_;
};

}  // namespace bondline::testing
