#include "bondline/sim/battery_model.hpp"

#include <algorithm>
#include <cmath>

namespace bondline::sim {

double hoverElectricalPower(const VehicleParameters& vehicle, double gravity) {
  const AirframeParameters& airframe = vehicle.airframe;
  const double rotor_count = static_cast<double>(airframe.rotors.size());
  const double thrust_per_rotor = vehicle.totalMass() * gravity / rotor_count;
  const double speed = std::sqrt(thrust_per_rotor / airframe.thrust_constant);
  const double shaft_power = rotor_count * airframe.moment_constant * thrust_per_rotor * speed;
  return shaft_power / vehicle.battery.propulsion_efficiency + vehicle.battery.avionics_power_w;
}

BatteryModel::BatteryModel(const VehicleParameters& vehicle, double gravity)
    : efficiency_(vehicle.battery.propulsion_efficiency),
      avionics_power_w_(vehicle.battery.avionics_power_w),
      hover_power_w_(hoverElectricalPower(vehicle, gravity)) {
  capacity_j_ = vehicle.battery.capacity_wh > 0.0 ? vehicle.battery.capacity_wh * 3600.0
                                                  : hover_power_w_ * vehicle.battery.hover_endurance_s;
  remaining_j_ = capacity_j_;
  filtered_power_w_ = avionics_power_w_;
}

void BatteryModel::update(double shaft_power_w, double dt) {
  const double electrical = shaft_power_w / efficiency_ + avionics_power_w_;
  remaining_j_ = std::max(0.0, remaining_j_ - electrical * dt);
  constexpr double kPowerFilterTimeConstant = 5.0;  // s: smooths gusts out of the estimate
  filtered_power_w_ += (electrical - filtered_power_w_) * std::min(1.0, dt / kPowerFilterTimeConstant);
}

BatterySample BatteryModel::sample(double time_s) const {
  BatterySample sample;
  sample.time_s = time_s;
  sample.remaining_energy_j = remaining_j_;
  sample.state_of_charge = remaining_j_ / capacity_j_;
  sample.power_w = filtered_power_w_;
  sample.remaining_flight_time_s = remaining_j_ / std::max(filtered_power_w_, hover_power_w_);
  return sample;
}

}  // namespace bondline::sim
