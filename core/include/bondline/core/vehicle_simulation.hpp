#pragma once
// A simulated copy of one vehicle in a world of its own, for rehearsing a plan
// before the real vehicle flies it (paper section 5.3: the model in the loop).
// The planner sees the copy through this interface and the hardware
// interface; sim/ implements it, so agents never include ODE.
#include <memory>

#include "bondline/core/vehicle_hardware.hpp"

namespace bondline {

class VehicleSimulation {
 public:
  virtual ~VehicleSimulation() = default;
  virtual VehicleHardware& hardware() = 0;
  // One physics step of the private world.
  virtual void step() = 0;
  virtual double timeSeconds() const = 0;
  virtual double stepSeconds() const = 0;
  // What really happened in the rehearsal, free of sensor noise: the planner
  // measures its end-effector error against these.
  virtual Pose trueBodyPose() const = 0;
  virtual Vector3 trueJointPositions() const = 0;
};

class VehicleSimulationFactory {
 public:
  virtual ~VehicleSimulationFactory() = default;
  // A fresh copy standing on flat, open ground with its feet at
  // `feet_position`, heading `yaw`, disarmed. Each call starts from scratch.
  virtual std::unique_ptr<VehicleSimulation> create(const VehicleParameters& vehicle, const Vector3& feet_position,
                                                    double yaw) const = 0;
};

}  // namespace bondline
