#pragma once
// A rotor's speed follows its command through a first-order lag whose time
// constant differs when speeding up and slowing down (a propeller brakes by air
// drag alone on most ESCs), and saturates at the motor's limits.
namespace bondline::sim {

class MotorModel {
 public:
  MotorModel(double time_constant_up, double time_constant_down, double max_speed);

  // Exact discretisation of the lag over dt, so any step size is stable.
  double update(double commanded_speed, double dt);
  double speed() const { return speed_; }
  void reset(double speed = 0.0) { speed_ = speed; }

 private:
  double time_constant_up_;
  double time_constant_down_;
  double max_speed_;
  double speed_ = 0.0;
  double cached_dt_ = -1.0;
  double alpha_up_ = 0.0;
  double alpha_down_ = 0.0;
};

}  // namespace bondline::sim
