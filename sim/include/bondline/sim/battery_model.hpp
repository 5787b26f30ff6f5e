#pragma once
// Energy drawn from the rotors' shaft power (drag torque times speed) through
// the propulsion efficiency, plus a constant avionics load. The remaining flight
// time divides what is left by the larger of the recent power and hover power,
// so a vehicle on the ground is not promised hours.
#include "bondline/core/vehicle_hardware.hpp"

namespace bondline::sim {

class BatteryModel {
 public:
  explicit BatteryModel(const VehicleParameters& vehicle, double gravity);

  // shaft_power_w: sum over rotors of drag torque * speed.
  void update(double shaft_power_w, double dt);
  BatterySample sample(double time_s) const;
  double capacityJoules() const { return capacity_j_; }
  double energyUsedJoules() const { return capacity_j_ - remaining_j_; }
  double hoverPowerWatts() const { return hover_power_w_; }

 private:
  double efficiency_;
  double avionics_power_w_;
  double hover_power_w_;
  double capacity_j_;
  double remaining_j_;
  double filtered_power_w_;
};

// Electrical power to hover with this vehicle's total mass.
double hoverElectricalPower(const VehicleParameters& vehicle, double gravity);

}  // namespace bondline::sim
