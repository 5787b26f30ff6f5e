#pragma once
// Runs a scenario in one process: the shared world, one skill agent per
// vehicle, stepped together on simulation time, driven by their scripted goal
// sequences or (a scenario with missions) by the orchestrator over DDS on a
// private loopback domain; writes telemetry, plots and a report.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "bondline/core/duration_histogram.hpp"
#include "bondline/scenario/scenario_parameters.hpp"

namespace bondline::runner {

struct RunOptions {
  double real_time_factor = 0.0;   // 0: as fast as possible; 1: wall time
  std::string output_directory;    // empty: no files written
  bool show_progress = false;      // a live status line on stderr
  bool write_plots = true;         // when gnuplot is installed
};

// A contact task measured from the simulation's truth (see docs/ARCHITECTURE.md
// for the exact definitions of the windows and bands).
struct ContactReport {
  std::string surface;
  bool contact_made = false;
  std::string failure;
  double force_ref_n = 0.0;
  double force_mean_n = 0.0;
  double force_mean_error_pct = 0.0;
  double force_std_n = 0.0;
  double force_min_n = 0.0;
  double force_max_n = 0.0;
  double settling_time_s = 0.0;
  double overshoot_pct = 0.0;
  int contact_lost_count = 0;
  double contact_time_s = 0.0;
  double hold_s = 0.0;
  double orientation_dot = 0.0;
  double contact_point_error_m = 0.0;
  double stiffness_true_n_per_m = 0.0;       // the surface material's declared k
  // What the simulated contact really did at the end of the hold (truth): the
  // pressing force over the face's depth below the undeformed surface. Equal to
  // k unless more of the tool than its face is in the surface (deep presses
  // into soft walls), or the depth is still creeping.
  double stiffness_effective_n_per_m = 0.0;
  // The agent's own measurement (contact::SurfaceStiffnessEstimator): 1 /
  // compliance when resolved, otherwise the lower bound (kind "lower_bound").
  // Infinite (null in JSON) when nothing was measured.
  double stiffness_estimate_n_per_m = 0.0;
  std::string stiffness_estimate_kind;      // "estimate", "lower_bound", or empty when nothing was measured
  double stiffness_lower_bound_n_per_m = 0.0;
  double stiffness_upper_bound_n_per_m = 0.0;  // infinite when not resolved
  bool stiffness_settled = false;           // the pressed depth had stopped creeping at the end of the hold
  double compliance_m_per_n = 0.0;          // (d_hold - d_touch) / f_hold
  double compliance_std_m_per_n = 0.0;
  double pressed_depth_m = 0.0;             // d_hold - d_touch, the agent's estimate
  double pressed_depth_std_m = 0.0;         // its standard error
  double kappa_m_per_n = 0.0;               // the adaptation's kappa along the normal at the end of the hold
  // Where the correction went (truth, hold window): the body's mean travel
  // along the inward normal since contact detection, and the arm's mean joint
  // motion away from the pose it approached with (q* at the standoff).
  double uav_normal_travel_m = 0.0;
  double arm_joint_travel_rad = 0.0;        // mean |(q1, q2) - at the approach|: joint 3 only squares the tool to the tilt
};

struct VehicleReport {
  std::string id;
  std::string type;
  std::string final_phase;
  double tracking_rms_m = 0.0;
  double max_tracking_error_m = 0.0;
  double max_tilt_rad = 0.0;
  double energy_j = 0.0;
  double remaining_flight_time_s = 0.0;
  int collisions = 0;
  bool finished = false;
  // Wall time of the agent's control ticks over the run (planning is off the tick).
  DurationSummary agent_tick_wall_us;
  std::optional<ContactReport> contact;
};

// The blob perception of one vehicle against the paint's truth (see
// docs/ARCHITECTURE.md, "The detection report", for the exact definitions).
struct DetectionReport {
  std::string vehicle_id;
  int frames = 0;            // colour-depth pairs processed
  int detected_frames = 0;   // pairs that measured the tracked blob
  bool locked = false;       // the estimate locked at least once
  double lock_time_s = 0.0;  // colour stamp of the first locked frame
  int locked_frames = 0;     // frames the errors are taken over
  std::optional<double> rmse_m;            // none if it never locked
  std::optional<double> normal_error_deg;
  std::optional<Vector3> truth_m;          // the paint's mass-weighted centroid at the end
  std::optional<Vector3> estimate_m;       // the last valid filtered estimate
  double time_per_frame_ms = 0.0;          // mean wall time of a pair through the perception
};

struct PhaseSpan {
  std::string name;
  double start_s = 0.0;
  double end_s = 0.0;
};

struct CureReport {
  double force_mean_n = 0.0;
  double force_std_n = 0.0;
  double force_min_n = 0.0;
  double force_max_n = 0.0;
  int contact_lost_count = 0;
  // The mission's own account (from the wrist sensor, since the first touch)
  // of the time the press was outside the resin's window (world.bond).
  double outside_resin_window_s = 0.0;
  double outside_resin_window_agent_s = 0.0;  // the part the agent's holds counted (at its tick rate)
  std::optional<double> min_face_overlap;     // the holds' lowest glued-face fraction over the blob
  double cure_s = 0.0;  // simulation time spent in cure/hold
  double force_reference_n = 0.0;  // what the mission asked for
  // Mean minus reference, with its sign (negative: pressed too lightly); zero
  // when nothing was sampled.
  double force_error_n = 0.0;
  double force_error_pct = 0.0;  // of the reference
};

// The surface's stiffness as the manipulator's agent measured it in a hold.
struct StiffnessMeasurement {
  std::string kind;                  // "estimate" (resolved) or "lower_bound"
  double stiffness_n_per_m = 0.0;    // the estimate, or the lower bound
  double lower_bound_n_per_m = 0.0;  // of the 2-sigma interval
  double upper_bound_n_per_m = 0.0;  // infinite when not resolved
  bool settled = false;              // the depth had stopped creeping
  double pressed_depth_m = 0.0;
  double pressed_depth_std_m = 0.0;
};

// One sensor-mount mission, as the orchestrator ended it and as the
// simulation's truth measured it.
// N: the largest tool force in each surface phase of a mission.
struct ImpactByPhase {
  double approach = 0.0;
  double contact = 0.0;
  double cure = 0.0;
  double detach = 0.0;
};

struct MissionRunReport {
  std::string id;
  std::string outcome;  // "completed" | "aborted" | "failed"
  std::string reason;
  std::vector<PhaseSpan> phases;
  // Sensor contact face centre to the paint centroid, in the plane of the
  // face the sensor is on (the distance an inspector would measure on it).
  double placement_error_m = 0.0;
  // How far the contact face centre lies inside that face's plane (pressed
  // into a soft surface: positive), kept apart from the in-plane error.
  double placement_depth_m = 0.0;
  double orientation_dot = 0.0;    // sensor face normal . the true face's inward normal
  double orientation_dot_given_normal = 0.0;  // the same against the normal the mission was given
  int face = -1;                   // the scene face the sensor is on (SceneRaycaster index), -1: none found
  std::string bond;                // "formed" | "failed"
  std::string bond_reason;
  std::optional<Vector3> paint_centroid_m;   // truth: the resin's mass-weighted centroid
  std::optional<Vector3> blob_estimate_m;    // what the mission acted on (the locked detection)
  std::optional<Vector3> blob_normal;        // and its surface normal
  std::optional<double> blob_radius_m;       // and its radius
  std::optional<double> release_face_overlap;  // the agent's glued-face fraction over the blob at the detach
  std::optional<Vector3> sensor_position_m;  // truth: the released sensor's contact face centre
  CureReport cure;
  // N: the largest force on the tool (weight included) at any physics step
  // from the approach to the end of the detach, the touch's impact above all;
  // and the same per phase.
  double max_impact_n = 0.0;
  ImpactByPhase max_impact_by_phase_n;
  std::string sensor;              // the released sensor's catalog name (empty: none released)
  std::optional<StiffnessMeasurement> stiffness;  // the agent's, from the cure's hold
};

struct RunReport {
  std::string scenario;
  std::string outcome;  // "completed" | "failed"
  std::string reason;   // why it failed; empty when completed
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  double real_time_factor = 0.0;
  std::vector<VehicleReport> vehicles;
  std::vector<MissionRunReport> missions;  // scenarios with a missions section
  std::optional<DetectionReport> detection;  // the first vehicle running blob perception
  std::vector<std::string> files;  // what was written to the output directory
};

RunReport runScenario(const ScenarioParameters& scenario, const RunOptions& options);
std::string toJson(const RunReport& report);

// The checks a mission scenario passes before anything starts: each mission of
// the schedule as the orchestrator will take it (validateMissionSpec), one
// "missions.<id>.<field>: <reason>" per problem. Empty when every mission can
// run. `bondline config check` and runScenario both apply them.
std::vector<std::string> missionProblems(const ScenarioParameters& scenario);

}  // namespace bondline::runner
