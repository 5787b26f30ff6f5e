#pragma once
// Constant parameters of one vehicle: what the airframe, arm, payload, battery
// and sensors are. The simulation builds its bodies from these; the on-board
// agent builds its controllers from the same numbers (its model of the vehicle).
// Defaults are the reference figures of the authors' public simulation.
#include <optional>
#include <string>
#include <vector>

#include "bondline/core/camera_parameters.hpp"
#include "bondline/core/frames.hpp"
#include "bondline/core/sensor_catalog.hpp"

namespace bondline {

struct RotorParameters {
  Vector3 position = Vector3::Zero();  // m, body frame
  int spin_direction = 1;              // +1: counter-clockwise seen from above
};

struct AirframeParameters {
  double mass = 2.083;                                       // kg, without arm or payloads
  Vector3 inertia_diagonal{0.0826944, 0.0826944, 0.0104};   // kg m^2
  std::vector<RotorParameters> rotors;                       // generated from layout unless listed
  double thrust_constant = 8.54858e-6;                       // N/(rad/s)^2
  double moment_constant = 0.016;                            // m: drag torque = this * thrust
  double motor_time_constant_up = 0.0125;                    // s
  double motor_time_constant_down = 0.025;                   // s
  double max_rotor_speed = 1475.0;                           // rad/s
  double min_rotor_speed = 0.0;                              // rad/s while armed
  double rotor_drag_coefficient = 8.06428e-5;                // N s/m per rad/s: induced drag
  double rotor_radius = 0.1524;                              // m
  Vector3 linear_drag{0.25, 0.25, 0.35};                     // N s/m, body frame
  Vector3 body_size{0.30, 0.30, 0.12};                       // m, collision box
  double landing_gear_height = 0.16;                         // m, body origin above the feet
};

struct ArmParameters {
  Vector3 mount_position{0.0, 0.0, 0.2};   // m, body frame, top of the body
  // The arm's base bracket reaches forward from the mount to joint 1: with the
  // reference tool, the contact face then clears the front rotor by ~16 cm
  // (mounted straight up, it would clear it by 2 cm).
  double base_offset = 0.1365;             // m, along body x from the mount to joint 1
  double link1_length = 0.0755;            // m
  double link2_length = 0.0725;            // m
  double link3_length = 0.045;             // m, joint 3 to the tool flange
  double tool_length = 0.30;               // m, rod from the F/T sensor to the payload
  double link1_mass = 0.06;                // kg
  double link2_mass = 0.06;                // kg
  double link3_mass = 0.05;                // kg
  double tool_mass = 0.04;                 // kg
  // The inspection sensor on the rod's tip (a sensor catalog entry: mass,
  // housing, centre of mass, glued face). This is the one the vehicle starts
  // with; a mission's take-off names the one the ground crew mounted.
  SensorPayload sensor;
  Vector3 joint_lower_limits{-1.57, -1.57, -2.3};  // rad
  Vector3 joint_upper_limits{1.57, 1.57, 2.3};     // rad
  Vector3 home_pose{-0.443, 0.907, -0.463};        // rad
  Vector3 joint_max_torque{3.0, 3.0, 2.0};         // N m
  Vector3 joint_viscous_friction{0.01, 0.01, 0.005};  // N m s/rad
  // Reflected inertia of each servo's rotor through its gearbox (rotor inertia
  // times gear ratio squared): on small geared servos it dwarfs the links' own.
  Vector3 joint_armature{3e-3, 3e-3, 2e-3};  // kg m^2

  // Distance from joint 3 to the payload's contact face along the tool axis.
  double endEffectorReach() const { return link3_length + tool_length + sensor.thickness(); }
};

struct SprayerPayloadParameters {
  double canister_mass = 0.35;       // kg, empty
  double resin_mass = 0.25;          // kg, full canister
  Vector3 nozzle_position{0.25, 0.0, 0.05};  // m, body frame
  Vector3 nozzle_direction{1.0, 0.0, 0.0};   // body frame, unit after loading: forward
  double cone_half_angle = 0.05;     // rad: droplets leave within this angle of the nozzle axis
  double flow_rate = 0.004;          // kg/s of resin while spraying
  double droplet_rate = 20000.0;     // droplets simulated per second (each carries flow / rate)
  double droplet_speed = 12.0;       // m/s at the nozzle exit, relative to the nozzle
  double max_range = 2.0;            // m of flight path after which a droplet is lost
  Vector3 paint_color_srgb{255.0, 103.0, 0.0};  // sRGB 0..255: safety orange
  double resin_density = 1150.0;     // kg/m^3: deposited mass to film thickness
  // Film thickness at which the paint hides 63 % of the surface below
  // (coverage = 1 - exp(-thickness / this)).
  double hiding_thickness = 5e-5;    // m
  double paint_cell_size = 0.002;    // m, side of a paint map cell
};

struct BatteryParameters {
  double capacity_wh = 0.0;         // W h; 0 selects the capacity that gives `hover_endurance_s`
  double hover_endurance_s = 1800.0;  // s, used only when capacity_wh is 0
  double propulsion_efficiency = 0.7;  // electrical to shaft power
  double avionics_power_w = 15.0;      // W
};

struct SensorParameters {
  double imu_rate_hz = 500.0;
  double gyro_noise = 0.003;            // rad/s, standard deviation per sample
  double accelerometer_noise = 0.05;    // m/s^2
  double odometry_rate_hz = 250.0;
  double odometry_position_noise = 0.001;  // m
  double odometry_velocity_noise = 0.005;  // m/s
  double odometry_attitude_noise = 0.001;  // rad
  double encoder_rate_hz = 500.0;
  double encoder_noise = 0.0005;           // rad
  double force_torque_rate_hz = 500.0;
  double force_noise = 0.02;               // N
  double torque_noise = 0.002;             // N m
};

enum class VehicleType { manipulator, sprayer };

struct VehicleParameters {
  std::string id;
  VehicleType type = VehicleType::manipulator;
  AirframeParameters airframe;
  std::optional<ArmParameters> arm;                  // manipulator only
  std::optional<SprayerPayloadParameters> sprayer;   // sprayer only
  std::optional<CameraParameters> camera;            // manipulator by default; a sprayer with a camera: section
  BatteryParameters battery;
  SensorParameters sensors;

  // Everything the propulsion must lift.
  double totalMass() const;
  // Principal inertia about the body origin with the arm at its home pose (its
  // parts as point masses): on the reference vehicle the arm triples the yaw
  // inertia, and a controller that ignores it overshoots.
  Vector3 modelInertia() const;
};

std::string toString(VehicleType type);

// Rotor positions for the classic layouts: "plus" puts rotor 0 on +x, "x" puts
// it at +45 degrees; spin directions alternate starting counter-clockwise.
std::vector<RotorParameters> makeRotorLayout(const std::string& layout, int rotor_count, double arm_length);

}  // namespace bondline
