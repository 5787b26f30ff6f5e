#pragma once
// The simulated copy the model-in-the-loop planner rehearses on: the same
// vehicle model in a private ODE world with flat ground, no structure and no
// wind (the plan's own dynamics are what the rehearsal is for; a gust would
// make the correction chase a disturbance the real flight will not repeat).
#include <cstdint>

#include "bondline/core/vehicle_simulation.hpp"

namespace bondline::sim {

class SimulatedVehicleCopyFactory final : public VehicleSimulationFactory {
 public:
  SimulatedVehicleCopyFactory(double step_s, double gravity, std::uint64_t seed)
      : step_s_(step_s), gravity_(gravity), seed_(seed) {}
  std::unique_ptr<VehicleSimulation> create(const VehicleParameters& vehicle, const Vector3& feet_position,
                                            double yaw) const override;

 private:
  double step_s_;
  double gravity_;
  std::uint64_t seed_;
};

}  // namespace bondline::sim
