#include "bondline/sim/vehicle_copy.hpp"

#include "bondline/sim/world.hpp"

namespace bondline::sim {
namespace {

class SimulatedVehicleCopy final : public VehicleSimulation {
 public:
  SimulatedVehicleCopy(const WorldParameters& world, std::uint64_t seed, const VehicleParameters& vehicle,
                       const Vector3& feet_position, double yaw)
      : world_(world, seed), vehicle_(world_.addVehicle(vehicle, feet_position, yaw)) {}

  VehicleHardware& hardware() override { return vehicle_; }
  void step() override { world_.step(); }
  double timeSeconds() const override { return world_.timeSeconds(); }
  double stepSeconds() const override { return world_.stepSeconds(); }
  Pose trueBodyPose() const override { return vehicle_.truth().pose; }
  Vector3 trueJointPositions() const override { return vehicle_.truth().joint_positions; }

 private:
  World world_;
  SimulatedVehicle& vehicle_;
};

}  // namespace

std::unique_ptr<VehicleSimulation> SimulatedVehicleCopyFactory::create(const VehicleParameters& vehicle,
                                                                       const Vector3& feet_position,
                                                                       double yaw) const {
  WorldParameters world;
  world.step_s = step_s_;
  world.gravity = gravity_;
  world.bridge.clear();
  return std::make_unique<SimulatedVehicleCopy>(world, seed_, vehicle, feet_position, yaw);
}

}  // namespace bondline::sim
