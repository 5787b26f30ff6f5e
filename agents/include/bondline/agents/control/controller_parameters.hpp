#pragma once
// Gains and limits of the on-board control stack. Gains are normalised by the
// vehicle's mass and inertia (accelerations per unit error), so the same numbers
// suit vehicles of different weight; the stack multiplies by its model of the
// vehicle. Tuned for the bandwidths of the reference cascade.
#include "bondline/agents/contact/contact_parameters.hpp"
#include "bondline/core/frames.hpp"

namespace bondline {

struct PositionControlParameters {
  Vector3 position_gain{1.8, 1.8, 3.0};           // 1/s: velocity per position error
  double max_horizontal_speed = 3.0;              // m/s
  double max_ascent_speed = 2.0;                  // m/s
  double max_descent_speed = 1.5;                 // m/s
  Vector3 velocity_gain{4.5, 4.5, 6.0};           // 1/s: acceleration per velocity error
  Vector3 velocity_integral_gain{1.0, 1.0, 3.0};  // 1/s^2
  Vector3 velocity_derivative_gain{0.05, 0.05, 0.0};  // dimensionless
  double max_horizontal_acceleration = 6.0;       // m/s^2
  double max_vertical_acceleration = 5.0;         // m/s^2
  double integral_limit = 3.0;                    // m/s^2 of integral contribution per axis
  double max_tilt = 0.6;                          // rad
  double min_thrust_fraction = 0.1;               // of the vehicle's maximum thrust
  double max_thrust_fraction = 0.9;
};

struct AttitudeControlParameters {
  Vector3 attitude_gain{7.0, 7.0, 3.0};   // 1/s: body rate per attitude error
  Vector3 max_rate{3.5, 3.5, 1.5};        // rad/s
  Vector3 rate_gain{22.0, 22.0, 10.0};    // 1/s: angular acceleration per rate error
  Vector3 rate_integral_gain{8.0, 8.0, 4.0};  // 1/s^2
  Vector3 rate_derivative_gain{0.25, 0.25, 0.0};  // dimensionless
  double rate_integral_limit = 5.0;       // rad/s^2 of integral contribution per axis
};

struct JointServoParameters {
  Vector3 proportional_gain{15.0, 10.0, 5.0};  // N m/rad
  Vector3 integral_gain{40.0, 30.0, 20.0};     // N m/(rad s)
  Vector3 derivative_gain{0.6, 0.4, 0.2};      // N m s/rad
  double integral_limit = 3.0;                 // N m per joint: up to the servo's torque
  // Add the arm load model's gravity torques (links, rod, the sensor on the
  // rod at the vehicle's attitude) to the servos. Off: the integrators carry
  // the load. Measured worse with heavy sensors in contact (BENCHMARKS.md,
  // "Sensor catalog"): kept for the study, not the default.
  bool gravity_feed_forward = false;
};

struct ControlRates {
  double rate_loop_hz = 500.0;
  double attitude_loop_hz = 250.0;
  double position_loop_hz = 100.0;
  double joint_servo_hz = 500.0;
};

struct ControllerParameters {
  PositionControlParameters position;
  AttitudeControlParameters attitude;
  JointServoParameters joint_servo;
  ControlRates rates;
  ContactParameters contact;
};

class ParameterReader;

namespace loaders {
// The `control` section of a vehicle (every problem goes to the reader's errors).
ControllerParameters readController(ParameterReader reader);
}  // namespace loaders

}  // namespace bondline
