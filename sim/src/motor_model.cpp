#include "bondline/sim/motor_model.hpp"

#include <algorithm>
#include <cmath>

namespace bondline::sim {

MotorModel::MotorModel(double time_constant_up, double time_constant_down, double max_speed)
    : time_constant_up_(time_constant_up), time_constant_down_(time_constant_down), max_speed_(max_speed) {}

double MotorModel::update(double commanded_speed, double dt) {
  if (dt != cached_dt_) {
    cached_dt_ = dt;
    alpha_up_ = 1.0 - std::exp(-dt / time_constant_up_);
    alpha_down_ = 1.0 - std::exp(-dt / time_constant_down_);
  }
  const double target = std::isfinite(commanded_speed) ? std::clamp(commanded_speed, 0.0, max_speed_) : 0.0;
  const double alpha = target > speed_ ? alpha_up_ : alpha_down_;
  speed_ += (target - speed_) * alpha;
  return speed_;
}

}  // namespace bondline::sim
