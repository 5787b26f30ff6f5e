#pragma once
// The sprayer's nozzle: while the spray command is on and the canister holds
// resin, each physics step emits seeded droplets uniformly over the solid angle
// of a cone around the nozzle axis. Each droplet carries flow / droplet_rate of
// resin, leaves at the exit speed plus the nozzle's own velocity (so spraying
// while moving smears the blob) and flies a ballistic arc: at 12 m/s over 1 m
// gravity drops it 3.4 cm, too much to call the flight straight. The arc is
// traced as chords short enough that none strays more than 0.25 mm from it,
// each chord cast against the scene. Air drag on the droplets, the spray's
// recoil (about 0.05 N) and splash are left out. Resin landing on a bridge
// face goes into the paint map at once, stamped with its arrival time (the
// flight lasts under 0.2 s, so the map runs that much ahead of the stamps);
// resin reaching the ground or nothing within the range is lost.
#include <cstdint>
#include <string_view>

#include "bondline/core/random.hpp"
#include "bondline/core/vehicle_parameters.hpp"
#include "bondline/sim/paint_map.hpp"
#include "bondline/sim/scene_raycaster.hpp"

namespace bondline::sim {

struct SprayStepResult {
  int droplets = 0;
  double emitted_kg = 0.0;
  double deposited_kg = 0.0;
};

class SprayNozzle {
 public:
  SprayNozzle(const SprayerPayloadParameters& parameters, double gravity, std::uint64_t seed,
              std::string_view stream_name);

  // The step from time_s - dt to time_s. `body_pose` and the velocities are
  // the vehicle's at time_s (linear in the world, angular in the body frame);
  // droplets emitted earlier in the step start where the nozzle was then.
  SprayStepResult update(bool spray_on, const Pose& body_pose, const Vector3& linear_velocity,
                         const Vector3& angular_velocity_body, double time_s, double dt,
                         const SceneRaycaster& scene, PaintMap& paint);

  // Nozzle frame in the world: x along the spray axis.
  Pose nozzleInWorld(const Pose& body_pose) const { return body_pose.compose(nozzle_in_body_); }
  double resinMass() const { return resin_mass_; }
  bool spraying() const { return spraying_; }
  double emittedMass() const { return emitted_mass_; }
  double lostMass() const { return lost_mass_; }
  const SprayerPayloadParameters& parameters() const { return parameters_; }

 private:
  // Where one droplet lands: true with the hit and the flight time.
  bool fly(const Vector3& start, const Vector3& velocity, const SceneRaycaster& scene, RayHit& hit,
           double& flight_time) const;

  SprayerPayloadParameters parameters_;
  Vector3 gravity_;
  Pose nozzle_in_body_;
  RandomStream random_;
  double droplet_mass_;
  double cos_half_angle_;
  double droplet_budget_ = 0.0;  // fractional droplets carried between steps
  double resin_mass_;
  double emitted_mass_ = 0.0;
  double lost_mass_ = 0.0;
  bool spraying_ = false;
};

}  // namespace bondline::sim
