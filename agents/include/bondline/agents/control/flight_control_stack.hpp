#pragma once
// The whole on-board cascade of one vehicle, each loop run at its own rate on
// the vehicle's clock: position and velocity (100 Hz) -> thrust and attitude ->
// attitude (250 Hz) -> body rates (500 Hz) -> allocation -> rotor speeds, plus
// the arm's joint servos. Time comes in as an argument; the stack never reads a clock.
#include <cmath>
#include <optional>

#include "bondline/agents/control/arm_load_model.hpp"
#include "bondline/agents/control/attitude_controller.hpp"
#include "bondline/agents/control/control_allocator.hpp"
#include "bondline/agents/control/joint_servo_controller.hpp"
#include "bondline/agents/control/position_controller.hpp"
#include "bondline/agents/control/rate_controller.hpp"
#include "bondline/agents/control/thrust_attitude_mapping.hpp"
#include "bondline/core/vehicle_hardware.hpp"

namespace bondline::control {

// What the agent believes about its vehicle, assembled from sensor readings.
struct VehicleEstimate {
  Pose pose;
  double pose_time_s = 0.0;                    // when the odometry behind `pose` was measured
  Vector3 linear_velocity = Vector3::Zero();   // world
  Vector3 angular_velocity = Vector3::Zero();  // body
  Vector3 joint_positions = Vector3::Zero();
  Vector3 joint_velocities = Vector3::Zero();
  bool valid = false;
};

// Folds new sensor samples into the estimate: odometry gives pose and
// velocity, the faster gyro overrides the body rates, encoders the joints.
// A sample with a non-finite field (or an attitude quaternion that is not a
// unit one) is dropped and the estimate keeps what it had.
void absorbReadings(VehicleEstimate& estimate, const SensorReadings& readings);

struct FlightSetpoint {
  TranslationalSetpoint translation;
  double yaw = 0.0;
};

// Fixed-rate scheduling against a time argument.
class LoopSchedule {
 public:
  explicit LoopSchedule(double rate_hz) : period_(1.0 / rate_hz) {}
  // True when the loop is due; dt is then the time since its previous run.
  bool due(double time_s, double& dt);
  void reset() { last_run_.reset(); }

 private:
  double period_;
  std::optional<double> last_run_;
};

class FlightControlStack {
 public:
  FlightControlStack(const VehicleParameters& vehicle, const ControllerParameters& parameters, double gravity);

  // Non-finite setpoints are rejected (non_finite_input) and the previous one
  // is kept: the caller decides what a rejection means for its task.
  // Inline, as the two setters below: the agent calls them every tick, and
  // the call and the Status it returned through memory cost more than the checks.
  Status<ControlCode> setFlightSetpoint(const FlightSetpoint& setpoint) {
    if (!setpoint.translation.position.allFinite() || !setpoint.translation.velocity.allFinite() ||
        !setpoint.translation.acceleration.allFinite() || !std::isfinite(setpoint.yaw)) {
      return failure(ControlCode::non_finite_input);
    }
    setpoint_ = setpoint;
    return {};
  }
  // Velocities: the reference's joint rates when following a joint trajectory.
  Status<ControlCode> setJointSetpoint(const Vector3& joint_positions, const Vector3& joint_velocities = Vector3::Zero()) {
    if (!joint_positions.allFinite() || !joint_velocities.allFinite()) return failure(ControlCode::non_finite_input);
    joint_setpoint_ = joint_positions;
    joint_velocity_setpoint_ = joint_velocities;
    return {};
  }
  void freezeVelocityIntegralAlong(const Vector3& direction) { velocity_controller_.freezeIntegralAlong(direction); }
  void arm();
  void disarm();  // rotors stop; joint servos keep holding
  bool armed() const { return armed_; }

  const ActuatorCommand& update(double time_s, const VehicleEstimate& estimate);
  void resetIntegrators();
  // The joint servos' integrators forget what they held: the reaction of a
  // press, once the gripper has let go of the sensor (holding it on would
  // whip the bare arm off the sensor's back).
  void resetJointIntegrators() { joint_servo_.reset(); }

  const FlightSetpoint& flightSetpoint() const { return setpoint_; }
  const Vector3& jointSetpoint() const { return joint_setpoint_; }
  const ThrustAttitudeSetpoint& thrustAttitude() const { return thrust_attitude_; }
  const Vector3& rateSetpoint() const { return rate_setpoint_; }
  const Vector3& torqueSetpoint() const { return torque_setpoint_; }
  const ControlAllocator& allocator() const { return allocator_; }
  const JointServoController& jointServo() const { return joint_servo_; }
  double modelMass() const { return mass_; }
  const Vector3& modelInertia() const { return rate_controller_.inertia(); }
  // The vehicle's mass, inertia and arm load changed: a sensor was mounted
  // (on the ground) or released (in flight). The loops keep their state.
  void setVehicleModel(const VehicleParameters& vehicle);
  // The arm's gravity torques at this estimate (zero without an arm): the
  // joint servos' feed-forward when control.joint_servo.gravity_feed_forward.
  Vector3 armGravityTorques(const VehicleEstimate& estimate) const;
  // The joint servos' damping factor at these joints: each joint's inertia
  // with the sensor mounted over its inertia with the reference sensor the
  // gains are tuned for (the embedded 0.05 kg accelerometer), never below 1.
  Vector3 jointDampingScale(const Vector3& joint_positions) const;
  const ArmLoadModel* armLoad() const { return arm_load_ ? &*arm_load_ : nullptr; }

 private:
  double mass_;
  bool has_arm_;
  PositionController position_controller_;
  VelocityController velocity_controller_;
  ThrustAttitudeMapping thrust_attitude_mapping_;
  AttitudeController attitude_controller_;
  RateController rate_controller_;
  ControlAllocator allocator_;
  JointServoController joint_servo_;
  bool gravity_feed_forward_;
  std::optional<ArmLoadModel> arm_load_;            // the arm with the sensor on the rod
  std::optional<ArmLoadModel> reference_arm_load_;  // with the reference sensor the servo gains are tuned for
  // The sensor on the rod loads the arm as the reference does: the damping
  // scale is one, and its two inertia models (six sines and cosines and two
  // layouts per servo tick) need not run.
  bool carries_reference_load_ = true;
  LoopSchedule position_schedule_;
  LoopSchedule attitude_schedule_;
  LoopSchedule rate_schedule_;
  LoopSchedule joint_schedule_;

  FlightSetpoint setpoint_;
  Vector3 joint_setpoint_ = Vector3::Zero();
  Vector3 joint_velocity_setpoint_ = Vector3::Zero();
  ThrustAttitudeSetpoint thrust_attitude_;
  Vector3 rate_setpoint_ = Vector3::Zero();
  Vector3 torque_setpoint_ = Vector3::Zero();
  AllocationResult allocation_;  // the rate loop's, kept: its rotor vector is reused
  ActuatorCommand command_;
  bool armed_ = false;
};

}  // namespace bondline::control
