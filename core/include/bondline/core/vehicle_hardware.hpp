#pragma once
// The boundary between an on-board agent and its vehicle, after ros2_control's
// hardware interface: `read` returns what the sensors produced since the last
// call, `write` sends actuator commands. The simulated vehicle is one
// implementation; a real vehicle's driver would be another.
#include <optional>
#include <vector>

#include "bondline/core/frames.hpp"
#include "bondline/core/rgbd_image.hpp"
#include "bondline/core/vehicle_parameters.hpp"

namespace bondline {

struct ImuSample {
  double time_s = 0.0;
  Vector3 angular_velocity = Vector3::Zero();  // rad/s, body frame
  Vector3 specific_force = Vector3::Zero();    // m/s^2, body frame (reads +g up at rest)
};

// A pose estimate as a flight controller would get it from its estimator.
struct OdometrySample {
  double time_s = 0.0;
  Pose pose;                                   // body in world
  Vector3 linear_velocity = Vector3::Zero();   // m/s, world frame
  Vector3 angular_velocity = Vector3::Zero();  // rad/s, body frame
};

struct JointStateSample {
  double time_s = 0.0;
  Vector3 position = Vector3::Zero();  // rad
  Vector3 velocity = Vector3::Zero();  // rad/s
};

// The wrench the arm applies to the tool through the sensor, at the sensor
// origin (the rod's root). Pressing the tool against a wall reads positive
// along the tool's x axis. Tool frame: x along the rod towards the payload, z in
// the arm's plane (body up when the tool is level).
struct ForceTorqueSample {
  double time_s = 0.0;
  Vector3 force_tool = Vector3::Zero();    // N
  Vector3 torque_tool = Vector3::Zero();   // N m
  Vector3 force_world = Vector3::Zero();   // N
  Vector3 torque_world = Vector3::Zero();  // N m
};

struct BatterySample {
  double time_s = 0.0;
  double remaining_energy_j = 0.0;
  double state_of_charge = 1.0;         // 0..1
  double power_w = 0.0;                 // electrical, filtered
  double remaining_flight_time_s = 0.0;
};

// The canister's state as the sprayer's payload controller reports it.
struct SprayerSample {
  double time_s = 0.0;
  double resin_mass_kg = 0.0;  // left in the canister
  bool spraying = false;       // resin is leaving the nozzle now
};

// Each field is set when that sensor produced a new sample since the last read.
struct SensorReadings {
  std::optional<ImuSample> imu;
  std::optional<OdometrySample> odometry;
  std::optional<JointStateSample> joints;
  std::optional<ForceTorqueSample> force_torque;
  std::optional<BatterySample> battery;
  std::optional<SprayerSample> sprayer;
  // Colour and depth come as separate frames with their own stamps (the depth
  // exposure is offset from the colour one), aligned pixel for pixel.
  std::optional<ColorImage> color_image;
  std::optional<DepthImage> depth_image;
};

struct ActuatorCommand {
  bool armed = false;
  std::vector<double> rotor_speeds;       // rad/s, one per rotor
  Vector3 joint_torques = Vector3::Zero();  // N m, arm joints 1..3
  bool spray_on = false;        // open the nozzle (sprayer)
  bool camera_enabled = false;  // stream RGB-D frames (rendering costs time: on only while needed)
  bool release_payload = false; // let go of the sensor at the tool's tip (on the rising edge; held open while true)
};

class VehicleHardware {
 public:
  virtual ~VehicleHardware() = default;
  virtual const VehicleParameters& parameters() const = 0;
  virtual SensorReadings read() = 0;
  virtual void write(const ActuatorCommand& command) = 0;
};

}  // namespace bondline
