#pragma once
// One shared ODE world: the ground, the bridge, the wind and every vehicle.
// Stepped at a fixed period; simulation time is its clock.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bondline/core/clock.hpp"
#include "bondline/core/world_parameters.hpp"
#include "bondline/sim/paint_map.hpp"
#include "bondline/sim/scene_raycaster.hpp"
#include "bondline/sim/simulated_vehicle.hpp"

namespace bondline::sim {

// A free box used by tests and calibration to probe contacts: it feels
// gravity unless told otherwise and any force applied to it.
class ProbeBody {
 public:
  virtual ~ProbeBody() = default;
  virtual void applyForce(const Vector3& force_world) = 0;  // for the next step only
  virtual Vector3 position() const = 0;
  virtual Vector3 velocity() const = 0;
};

// A sensor the manipulator let go of: where it is now, and whether it is bonded.
struct ReleasedSensorTruth {
  std::string vehicle_id;
  Pose pose;            // payload box centre and orientation (x: the tool axis at release)
  SensorPayload sensor;  // what it is (its box along the tool axes: sensor.sizeInTool())
  bool bonded = false;
  BondRecord bond;      // the bond as decided at release
  // The glued face's centre (world): half the box's depth along the tool axis.
  Vector3 contactFaceCentre() const {
    return pose.position + 0.5 * sensor.thickness() * (pose.orientation * Vector3::UnitX());
  }
};

class World {
 public:
  World(const WorldParameters& parameters, std::uint64_t seed);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // Places the vehicle with its feet at `feet_position`, heading `yaw`. The
  // first sprayer sets the world's resin (paint colour, density, cell size);
  // a later sprayer with a different one throws std::invalid_argument.
  SimulatedVehicle& addVehicle(const VehicleParameters& vehicle, const Vector3& feet_position, double yaw);
  ProbeBody& addProbe(const Vector3& center, const Vector3& size, double mass, bool gravity);

  void step();
  const SimulationClock& clock() const { return clock_; }
  double timeSeconds() const { return clock_.nowSeconds(); }
  double stepSeconds() const;
  Vector3 windVelocity() const;
  const WorldParameters& parameters() const;
  // Resin sprayed so far, on the bridge's faces. A sprayer with spray_on adds
  // to it every step; cameras render it.
  const PaintMap& paint() const;
  const SceneRaycaster& scene() const;
  std::vector<ReleasedSensorTruth> releasedSensors() const;
  std::size_t vehicleCount() const;
  SimulatedVehicle& vehicle(std::size_t index);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  SimulationClock clock_;
};

}  // namespace bondline::sim
