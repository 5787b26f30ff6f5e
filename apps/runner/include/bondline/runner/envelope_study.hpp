#pragma once
// The envelope study (`bondline sweep`): a seeded Monte-Carlo of whole
// sensor-mount missions over what a real bridge varies — the face's angle,
// its stiffness and damping, the payload, the wind and its gusts, the
// pressing force and where on the face the target is. Each trial is one
// generated scenario run by a child `bondline run` (its own process, its own
// private DDS domain), so trials run side by side on every core and any one
// can be run again alone from the scenario file it leaves behind. The study
// scores every trial against the simulation's truth record and checks that
// the mission's own outcome agrees with it (issue 14, items 5 and 9).
#include <cstdint>
#include <string>
#include <vector>

namespace bondline::runner {

// A closed interval one dimension of the study is drawn from.
struct StudyRange {
  double low = 0.0;
  double high = 0.0;
};

struct EnvelopeStudyParameters {
  int trials = 200;
  std::uint64_t seed = 1;
  int jobs = 0;  // child processes at once; 0: one per core
  // The face: its outward normal this far below the horizontal
  // (0 a vertical wall, 90 the underside of the deck).
  StudyRange face_angle_deg{0.0, 90.0};
  StudyRange stiffness_n_per_m{1e2, 1e5};  // drawn log-uniform
  StudyRange damping_n_s_per_m{50.0, 2000.0};  // drawn log-uniform
  StudyRange payload_kg{0.01, 0.25};
  StudyRange wind_speed_m_per_s{0.0, 5.0};  // steady, horizontal, any direction
  StudyRange gust_standard_deviation_m_per_s{0.0, 1.5};
  StudyRange force_n{1.0, 20.0};
  // The target's distance from the face's centre along each in-plane axis.
  double target_offset_m = 0.5;
  double cure_s = 300.0;  // the mission's cure, and the resin's
  double trial_wall_limit_s = 900.0;  // a child still running then is killed (outcome "timeout")
};

// One trial's draw: everything its scenario is generated from.
struct EnvelopeTrial {
  int index = 0;
  std::uint64_t seed = 0;
  double face_angle_deg = 0.0;
  double stiffness_n_per_m = 0.0;
  double damping_n_s_per_m = 0.0;
  double payload_kg = 0.0;
  double wind_speed_m_per_s = 0.0;
  double wind_direction_rad = 0.0;  // where the wind blows toward, from world +x
  double gust_standard_deviation_m_per_s = 0.0;
  double force_n = 0.0;
  double target_offset_along_m = 0.0;   // in the face's plane, up the slope
  double target_offset_across_m = 0.0;  // in the face's plane, along world y
};

// Problems with the parameters, each naming the flag's field; empty when valid.
std::vector<std::string> envelopeStudyIssues(const EnvelopeStudyParameters& parameters);

// Latin hypercube over the study's dimensions: each dimension's range is cut
// into `trials` strata and every stratum is drawn exactly once, so that even
// 200 trials cover every angle and every payload. The same seed gives the
// same trials.
std::vector<EnvelopeTrial> sampleEnvelopeTrials(const EnvelopeStudyParameters& parameters);

// The face a trial presses on, in the world frame (ENU).
struct StudyFace {
  double center_m[3];
  double outward_normal[3];
  double along_slope[3];  // unit, in the face's plane, perpendicular to world y
  double target_m[3];
};
StudyFace studyFace(const EnvelopeTrial& trial);

// The trial's scenario as YAML: the face as a bridge element, the two
// vehicles with the camera and the nozzle mounted for that face, the wind,
// the resin and the one mission.
std::string trialScenarioYaml(const EnvelopeTrial& trial, const EnvelopeStudyParameters& parameters);

// What one trial ended with: the mission's own verdict beside the truth.
struct EnvelopeTrialResult {
  std::string outcome;  // the mission's: completed, failed, aborted; or refused, crashed, timeout
  std::string reason;
  std::string bond;  // the truth record's: formed, failed, none
  double placement_error_m = 0.0;
  double orientation_dot = 0.0;
  double force_error_pct = 0.0;
  double force_mean_n = 0.0;
  int contact_lost_count = 0;
  double max_impact_n = 0.0;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  double real_time_factor = 0.0;
  // What the static balance (agents/contact/reachable_force.hpp) says the
  // manipulator can hold on this trial's face in its wind, and what binds.
  double reachable_force_n = 0.0;
  std::string reach_limit;

  // Mounted: the mission says completed and the truth has a formed bond.
  bool mounted() const { return outcome == "completed" && bond == "formed"; }
  // The mission's verdict contradicts the truth record.
  bool falseSuccess() const { return outcome == "completed" && bond != "formed"; }
  bool missedSuccess() const { return outcome != "completed" && bond == "formed"; }
};

// Reads a child's run report (the JSON `bondline run --report` writes).
EnvelopeTrialResult parseTrialReport(const std::string& report_json);

// The study's figures against issue 14's goals.
struct EnvelopeSummary {
  int trials = 0;
  int refused = 0;   // refused before flying (e.g. a force above what is reachable)
  int accepted = 0;  // trials - refused
  int mounted = 0;
  int false_successes = 0;
  int missed_successes = 0;
  double success_rate = 0.0;  // mounted / accepted
  // Over the mounted trials:
  double placement_median_m = 0.0;
  double placement_max_m = 0.0;
  double orientation_min = 0.0;
  double force_error_mean_abs_pct = 0.0;
  double force_error_max_abs_pct = 0.0;
  // Over every trial that flew:
  double max_impact_n = 0.0;
  double real_time_factor_median = 0.0;
};
EnvelopeSummary summarizeEnvelope(const std::vector<EnvelopeTrialResult>& results);

// A rate table over two of the trial's dimensions (success per cell).
struct HeatMapCell {
  double x_low = 0.0, x_high = 0.0, y_low = 0.0, y_high = 0.0;
  int trials = 0;
  int mounted = 0;
};
using TrialDimension = double (*)(const EnvelopeTrial&);
std::vector<HeatMapCell> successHeatMap(const std::vector<EnvelopeTrial>& trials,
                                        const std::vector<EnvelopeTrialResult>& results, TrialDimension x,
                                        StudyRange x_range, int x_bins, TrialDimension y, StudyRange y_range,
                                        int y_bins);

struct EnvelopeStudyOptions {
  std::string output_directory;
  std::string executable;  // the `bondline` the trials run; empty: this process's own
  bool show_progress = true;
  bool write_plots = true;
};

struct EnvelopeStudyReport {
  std::vector<EnvelopeTrial> trials;
  std::vector<EnvelopeTrialResult> results;
  EnvelopeSummary summary;
  std::vector<std::string> files;  // written into the output directory
  double wall_time_s = 0.0;
};

// Runs every trial, then writes trials.csv, the success tables, the heat maps
// and the statistics (CSV, and PNG when gnuplot is installed), summary.json
// and index.html into the output directory.
EnvelopeStudyReport runEnvelopeStudy(const EnvelopeStudyParameters& parameters, const EnvelopeStudyOptions& options);

}  // namespace bondline::runner
