#pragma once
// What the simulation's truth says about a sensor-mount mission: the force
// held during the cure, and once the mission has ended where the sensor went
// and whether it bonded. `bondline run` (its report) and `bondline serve`
// (the mission's "result") measure through these, so both give the same
// numbers for the same flight (definitions in docs/ARCHITECTURE.md, "The
// mission report").
#include <cstddef>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>

#include "bondline/behaviors/mission_state.hpp"
#include "bondline/scenario/scenario_parameters.hpp"
#include "bondline/runner/scenario_run.hpp"

namespace bondline::contact {
struct SurfaceStiffnessEstimate;
}

namespace bondline::runner {

class SimulatedFleet;

// The force the manipulator's sensor presses on the surface with (tool weight
// removed, along the inward normal), sampled while the mission is in cure/hold
// (once per exchange period).
class CureForceStatistics {
 public:
  // Adds the force of the fleet's vehicle `manipulator_index` on the surface
  // with outward `surface_normal`, held for `dt_s`.
  void sample(SimulatedFleet& fleet, std::size_t manipulator_index, const Vector3& surface_normal, double dt_s);
  void add(double force_n, double dt_s);
  // Mean, standard deviation, extremes, the time sampled and the signed error
  // against `reference_force_n`, into `cure` (contact_lost_count is the
  // mission's own and left as it is).
  void writeTo(CureReport& cure, double reference_force_n) const;
  std::size_t samples() const { return samples_; }

 private:
  double sum_ = 0.0;
  double squares_ = 0.0;
  double minimum_ = 1e300;
  double maximum_ = -1e300;
  std::size_t samples_ = 0;
  double seconds_ = 0.0;
};

// The largest force on a manipulator's tool while its mission works at the
// surface (approach, contact, cure, detach), read from the simulation's
// per-step peak at every exchange, per phase and overall. The detach counts:
// the bonded sensor has a collision shape, so a rod that strikes it (or the
// wall beside it) on the way out is seen.
class ImpactWatch {
 public:
  // Reads (and clears) the peak of the fleet's vehicle `manipulator_index`
  // and counts it for the phase the mission was in at the previous sample;
  // `phase`: where it is now (none: not at the surface, nothing read after this).
  void sample(SimulatedFleet& fleet, std::size_t manipulator_index, std::optional<behaviors::MissionPhase> phase);
  double maximum() const { return maximum_; }
  // N per surface phase (0 for a phase the mission never reached).
  const ImpactByPhase& byPhase() const { return by_phase_; }

 private:
  double maximum_ = 0.0;
  ImpactByPhase by_phase_;
  std::optional<behaviors::MissionPhase> previous_;
};

// The surface phase of a mission in this state path (approach, contact,
// cure, detach), none elsewhere (ImpactWatch).
std::optional<behaviors::MissionPhase> surfacePhase(const behaviors::MissionStatePath& path);

// What of the world belongs to one mission when several run one after the
// other in the same world (`bondline serve`): the sensors its manipulator had
// released before it started, and the resin deposited before it started.
struct MissionTruthWindow {
  std::size_t sensors_released_before = 0;
  // Only resin first deposited in [paint_since_s, paint_until_s] counts (the
  // mission's own spray); none: no bound on that side.
  std::optional<double> paint_since_s;
  std::optional<double> paint_until_s;
};

// The window of a mission that starts now (until: open; closeMissionTruthWindow
// bounds it when the mission ends).
MissionTruthWindow missionTruthWindowFromNow(SimulatedFleet& fleet, const std::string& manipulator_id);
void closeMissionTruthWindow(SimulatedFleet& fleet, MissionTruthWindow& window);

// Fills the truth fields of `entry` (bond, bond_reason, paint_centroid_m,
// sensor_position_m, face, placement_error_m, placement_depth_m,
// orientation_dot, orientation_dot_given_normal) from the world now, for the
// mission whose manipulator is `manipulator_id` and whose given surface
// normal is `normal`. The mission's sensor is the first its manipulator
// released after the window opened; its resin is what was first deposited
// inside the window. A mission that released none has a failed bond and no
// sensor position.
void measureMissionTruth(SimulatedFleet& fleet, const std::string& manipulator_id, const Vector3& normal, MissionRunReport& entry,
                         const MissionTruthWindow& window = {});

// The report's JSON form of one mission (as in `bondline run --report`).
nlohmann::ordered_json missionReportJson(const MissionRunReport& mission);

// The agent's stiffness estimate as the reports give it.
StiffnessMeasurement stiffnessMeasurement(const contact::SurfaceStiffnessEstimate& estimate);
nlohmann::ordered_json stiffnessJson(const StiffnessMeasurement& stiffness);

}  // namespace bondline::runner
