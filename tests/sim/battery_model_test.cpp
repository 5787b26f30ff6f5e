#include "bondline/sim/battery_model.hpp"

#include <gtest/gtest.h>

namespace bondline::sim {
namespace {

VehicleParameters quadrotor() {
  VehicleParameters vehicle;
  vehicle.airframe.rotors = makeRotorLayout("plus", 4, 0.314);
  return vehicle;
}

TEST(BatteryModelTest, GivenDefaultCapacityWhenHoveringThenItLastsTheConfiguredEndurance) {
  const VehicleParameters vehicle = quadrotor();
  BatteryModel battery(vehicle, 9.80665);
  const double hover_shaft_power =
      (battery.hoverPowerWatts() - vehicle.battery.avionics_power_w) * vehicle.battery.propulsion_efficiency;
  double time = 0.0;
  while (battery.sample(time).remaining_energy_j > 0.0 && time < 4000.0) {
    battery.update(hover_shaft_power, 0.1);
    time += 0.1;
  }
  EXPECT_NEAR(time, vehicle.battery.hover_endurance_s, 0.5);
}

TEST(BatteryModelTest, GivenExplicitCapacityThenEnergyIsCountedInJoules) {
  VehicleParameters vehicle = quadrotor();
  vehicle.battery.capacity_wh = 100.0;
  BatteryModel battery(vehicle, 9.80665);
  EXPECT_DOUBLE_EQ(battery.capacityJoules(), 360000.0);
  battery.update(700.0, 10.0);  // shaft power 700 W at 0.7 efficiency: 1000 W + avionics
  EXPECT_NEAR(battery.energyUsedJoules(), (1000.0 + vehicle.battery.avionics_power_w) * 10.0, 1e-6);
  const BatterySample sample = battery.sample(10.0);
  EXPECT_LT(sample.state_of_charge, 1.0);
  // On the ground the estimate still assumes at least hover power.
  EXPECT_LE(sample.remaining_flight_time_s, sample.remaining_energy_j / battery.hoverPowerWatts() + 1e-9);
}

}  // namespace
}  // namespace bondline::sim
