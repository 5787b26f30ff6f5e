#pragma once
// A vehicle in the shared ODE world, seen through the hardware interface by its
// agent, and through `truth()` by reports and tests. ODE stays inside sim/src.
#include <memory>

#include "bondline/core/sensor_catalog.hpp"
#include "bondline/core/vehicle_hardware.hpp"
#include "bondline/sim/bond_monitor.hpp"

namespace bondline::sim {

struct VehicleTruth {
  Pose pose;
  Vector3 linear_velocity = Vector3::Zero();   // m/s, world
  Vector3 angular_velocity = Vector3::Zero();  // rad/s, body
  Vector3 joint_positions = Vector3::Zero();   // rad (manipulator)
  Vector3 joint_velocities = Vector3::Zero();  // rad/s (manipulator)
  ForceTorqueSample force_torque;              // noise-free (manipulator)
  // N: the largest |force on the tool| (its weight included) at any physics
  // step since clearPeakToolForce(): impacts last milliseconds, shorter than
  // any reader's period.
  double peak_tool_force_n = 0.0;
  Pose contact_face;                           // payload contact face centre, tool orientation (manipulator)
  BatterySample battery;
  double energy_used_j = 0.0;
  int collisions = 0;           // contact episodes with structure, another vehicle, or the ground off the feet
  int tool_contacts = 0;        // contact episodes of the tool or payload with structure
  bool tool_in_contact = false;
  int tool_contact_element = -1;  // bridge element the tool touches now, -1 if none
  bool feet_on_ground = false;
  std::vector<double> rotor_speeds;  // rad/s
  // The sensor's bond (manipulator): watched while carried, decided at release.
  BondRecord bond;
  bool payload_released = false;
  SensorPayload sensor;              // on the rod, or the last one released (manipulator)
  Pose camera_in_world;              // optical frame (a vehicle with a camera)
  double resin_mass_kg = 0.0;        // left in the canister (sprayer)
  bool spraying = false;             // resin left the nozzle in the last step (sprayer)
};

class World;

class SimulatedVehicle final : public VehicleHardware {
 public:
  struct Impl;
  explicit SimulatedVehicle(std::unique_ptr<Impl> impl);
  ~SimulatedVehicle() override;

  const VehicleParameters& parameters() const override;
  SensorReadings read() override;
  void write(const ActuatorCommand& command) override;

  const VehicleTruth& truth() const;
  void clearPeakToolForce();
  // The ground crew's part: a new sensor (hardener-coated) on the rod after
  // the last one was released, with its mass back on the tool and a fresh
  // bond record. False (and nothing changes) when a sensor is still carried
  // or the vehicle has no arm. The caller decides when a crew could do it
  // (SimulatedFleet: landed and disarmed). The new one is of the same kind
  // as the last.
  bool loadSensor();
  // The ground crew puts `payload` on the rod: after a release, or in place
  // of the sensor carried. Mass, inertia, geometry, the F/T's carried part and
  // the bond's footprint follow it. False (nothing changes) without an arm.
  bool mountSensor(const SensorPayload& payload);
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace bondline::sim
