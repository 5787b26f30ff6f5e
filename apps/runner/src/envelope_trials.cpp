// The envelope study's trials: how they are drawn, the scenario each one is,
// how its report is read back and how the trials add up.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bondline/core/random.hpp"
#include "bondline/core/sensor_catalog.hpp"
#include "bondline/runner/envelope_study.hpp"

namespace bondline::runner {
namespace {

constexpr double kDegree = M_PI / 180.0;

// Where every trial's face is: its centre 4.5 m up, 6 m along +x from the
// vehicles' take-off points, facing them (-x) when vertical.
constexpr double kFaceCenter[3] = {6.0, 0.0, 4.5};
// The block the face belongs to: the face is its -z side, 3 m by 3 m.
constexpr double kBlockSide_m = 3.0;
constexpr double kBlockThickness_m = 0.6;

std::vector<std::string> rangeIssues(const char* name, StudyRange range, double lowest, double highest,
                                     bool positive) {
  std::vector<std::string> issues;
  char text[240];
  if (!std::isfinite(range.low) || !std::isfinite(range.high) || range.low > range.high) {
    std::snprintf(text, sizeof text, "%s: %g..%g is not a range (low <= high, both finite)", name, range.low,
                  range.high);
    issues.emplace_back(text);
    return issues;
  }
  if (range.low < lowest || range.high > highest || (positive && !(range.low > 0.0))) {
    std::snprintf(text, sizeof text, "%s: %g..%g is outside %s%g..%g", name, range.low, range.high,
                  positive ? "(0, " : "", lowest, highest);
    issues.emplace_back(text);
  }
  return issues;
}

// One Latin-hypercube column: stratum i of `count` taken exactly once, in an
// order the stream shuffles, at a uniform place inside its stratum.
std::vector<double> hypercubeColumn(RandomStream& random, int count) {
  std::vector<int> strata(static_cast<std::size_t>(count));
  std::iota(strata.begin(), strata.end(), 0);
  for (int i = count - 1; i > 0; --i) {
    const int j = static_cast<int>(random.uniform(0.0, 1.0) * (i + 1));
    std::swap(strata[static_cast<std::size_t>(i)], strata[static_cast<std::size_t>(std::min(j, i))]);
  }
  std::vector<double> unit(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    unit[static_cast<std::size_t>(i)] = (strata[static_cast<std::size_t>(i)] + random.uniform(0.0, 1.0)) / count;
  }
  return unit;
}

double linear(StudyRange range, double unit) { return range.low + (range.high - range.low) * unit; }
double logarithmic(StudyRange range, double unit) {
  return std::exp(std::log(range.low) + (std::log(range.high) - std::log(range.low)) * unit);
}

std::string vector3(const double values[3]) {
  char text[160];
  std::snprintf(text, sizeof text, "[%.17g, %.17g, %.17g]", values[0], values[1], values[2]);
  return text;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t middle = values.size() / 2;
  return values.size() % 2 == 1 ? values[middle] : 0.5 * (values[middle - 1] + values[middle]);
}

double number(const nlohmann::json& object, const char* key) {
  const auto found = object.find(key);
  return found != object.end() && found->is_number() ? found->get<double>() : 0.0;
}

std::string text(const nlohmann::json& object, const char* key) {
  const auto found = object.find(key);
  return found != object.end() && found->is_string() ? found->get<std::string>() : std::string();
}

}  // namespace

std::vector<std::string> envelopeStudyIssues(const EnvelopeStudyParameters& parameters) {
  std::vector<std::string> issues;
  const auto add = [&issues](std::vector<std::string> more) {
    issues.insert(issues.end(), more.begin(), more.end());
  };
  if (parameters.trials < 1 || parameters.trials > 100000) issues.emplace_back("trials: must be 1..100000");
  if (parameters.jobs < 0 || parameters.jobs > 256) issues.emplace_back("jobs: must be 0 (one per core)..256");
  add(rangeIssues("face-angle-deg", parameters.face_angle_deg, 0.0, 90.0, false));
  add(rangeIssues("stiffness", parameters.stiffness_n_per_m, 1.0, 1e7, true));
  add(rangeIssues("damping", parameters.damping_n_s_per_m, 1.0, 1e5, true));
  // A sensor catalog entry's mass (core/sensor_catalog.hpp).
  add(rangeIssues("payload-kg", parameters.payload_kg, 0.0, kMaxSensorMassKg, false));
  add(rangeIssues("wind", parameters.wind_speed_m_per_s, 0.0, 20.0, false));
  add(rangeIssues("gust", parameters.gust_standard_deviation_m_per_s, 0.0, 5.0, false));
  add(rangeIssues("force-n", parameters.force_n, 0.1, 100.0, true));
  if (!(parameters.target_offset_m >= 0.0 && parameters.target_offset_m <= 1.0)) {
    issues.emplace_back("target-offset: must be 0..1 m (the face is 3 m by 3 m)");
  }
  if (!(parameters.cure_s >= 1.0 && parameters.cure_s <= 3600.0)) issues.emplace_back("cure-s: must be 1..3600 s");
  if (!(parameters.trial_wall_limit_s > 0.0)) issues.emplace_back("trial-wall-limit-s: must be > 0");
  return issues;
}

std::vector<EnvelopeTrial> sampleEnvelopeTrials(const EnvelopeStudyParameters& parameters) {
  const int count = parameters.trials;
  // One stream per dimension: adding a dimension later leaves the others' draws alone.
  const auto column = [&](const char* name) {
    RandomStream random(parameters.seed, std::string("envelope/") + name);
    return hypercubeColumn(random, count);
  };
  const std::vector<double> angle = column("face_angle");
  const std::vector<double> stiffness = column("stiffness");
  const std::vector<double> damping = column("damping");
  const std::vector<double> payload = column("payload");
  const std::vector<double> wind = column("wind_speed");
  const std::vector<double> direction = column("wind_direction");
  const std::vector<double> gust = column("gust");
  const std::vector<double> force = column("force");
  const std::vector<double> along = column("target_along");
  const std::vector<double> across = column("target_across");
  std::vector<EnvelopeTrial> trials(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EnvelopeTrial& trial = trials[k];
    trial.index = i;
    trial.seed = deriveSeed(parameters.seed, "envelope/trial/" + std::to_string(i)) % 1000000007ull;
    trial.face_angle_deg = linear(parameters.face_angle_deg, angle[k]);
    trial.stiffness_n_per_m = logarithmic(parameters.stiffness_n_per_m, stiffness[k]);
    trial.damping_n_s_per_m = logarithmic(parameters.damping_n_s_per_m, damping[k]);
    trial.payload_kg = linear(parameters.payload_kg, payload[k]);
    trial.wind_speed_m_per_s = linear(parameters.wind_speed_m_per_s, wind[k]);
    trial.wind_direction_rad = 2.0 * M_PI * direction[k];
    trial.gust_standard_deviation_m_per_s = linear(parameters.gust_standard_deviation_m_per_s, gust[k]);
    trial.force_n = linear(parameters.force_n, force[k]);
    trial.target_offset_along_m = parameters.target_offset_m * (2.0 * along[k] - 1.0);
    trial.target_offset_across_m = parameters.target_offset_m * (2.0 * across[k] - 1.0);
  }
  return trials;
}

StudyFace studyFace(const EnvelopeTrial& trial) {
  const double angle = trial.face_angle_deg * kDegree;
  StudyFace face{};
  // Outward normal `angle` below the horizontal, toward -x (the vehicles).
  const double normal[3] = {-std::cos(angle), 0.0, -std::sin(angle)};
  // Up the slope, in the face's plane: (sin, 0, -cos) is perpendicular to the
  // normal and to y, and points up for a vertical wall.
  const double along[3] = {-std::sin(angle), 0.0, std::cos(angle)};
  for (int axis = 0; axis < 3; ++axis) {
    face.center_m[axis] = kFaceCenter[axis];
    face.outward_normal[axis] = normal[axis];
    face.along_slope[axis] = along[axis];
    face.target_m[axis] = kFaceCenter[axis] + trial.target_offset_along_m * along[axis];
  }
  face.target_m[1] += trial.target_offset_across_m;
  return face;
}

std::string trialScenarioYaml(const EnvelopeTrial& trial, const EnvelopeStudyParameters& parameters) {
  const StudyFace face = studyFace(trial);
  const double angle = trial.face_angle_deg * kDegree;
  // The block's local -z side is the face: pitch it by 90 - angle about y
  // (its local -z then maps to (-cos angle, 0, -sin angle)), its centre half
  // a thickness behind the face.
  const double pitch_deg = 90.0 - trial.face_angle_deg;
  double block_center[3];
  for (int axis = 0; axis < 3; ++axis) {
    block_center[axis] = face.center_m[axis] - 0.5 * kBlockThickness_m * face.outward_normal[axis];
  }
  const double wind[3] = {trial.wind_speed_m_per_s * std::cos(trial.wind_direction_rad),
                          trial.wind_speed_m_per_s * std::sin(trial.wind_direction_rad), 0.0};
  // Mounted for the face, as a crew would for the job: the camera looks
  // `angle` up (REP-103: negative pitch is nose up), the nozzle sprays along
  // the face's inward normal when the sprayer faces +x.
  const double nozzle[3] = {std::cos(angle), 0.0, std::sin(angle)};
  std::ostringstream yaml;
  yaml.precision(17);  // exact: the file is the trial
  yaml << "# Envelope study trial " << trial.index << " (bondline sweep): generated; run it alone with\n"
       << "# `bondline run` on this file.\n"
       << "scenario:\n"
       << "  name: envelope_trial_" << trial.index << "\n"
       << "  seed: " << trial.seed << "\n"
       << "  max_duration_s: " << (600.0 + parameters.cure_s) << "\n"
       << "world:\n"
       << "  step_s: 0.001\n"
       << "  bridge:\n"
       << "    - {name: face, center: " << vector3(block_center) << ", size: [" << kBlockSide_m << ", "
       << kBlockSide_m << ", " << kBlockThickness_m << "], rpy_deg: [0, " << pitch_deg
       << ", 0], stiffness: " << trial.stiffness_n_per_m << ", damping: " << trial.damping_n_s_per_m << "}\n"
       << "  wind:\n"
       << "    steady: " << vector3(wind) << "\n"
       << "    gust_standard_deviation: " << trial.gust_standard_deviation_m_per_s << "\n"
       << "  bond:\n"
       << "    required_overlap: 0.5\n"
       << "    worklife_s: 600\n"
       << "    cure_s: " << parameters.cure_s << "\n"
       << "    force_min_n: 1.0\n"
       << "    force_max_n: 25.0\n"
       << "    max_interruption_s: 10\n"
       << "vehicles:\n"
       << "  manipulator:\n"
       << "    type: manipulator\n"
       << "    start: {position: [0.0, -2.0, 0.0], yaw_deg: 0}\n"
       << "    arm: {sensor: study_payload}\n"
       << "    camera: {rpy: [0.0, " << -angle << ", 0.0]}\n"
       << "  sprayer:\n"
       << "    type: sprayer\n"
       << "    start: {position: [0.0, 2.0, 0.0], yaw_deg: 0}\n"
       << "    sprayer: {nozzle_direction: " << vector3(nozzle) << "}\n"
       // The trial's payload: the accelerometer's housing with the trial's mass.
       << "sensors:\n"
       << "  study_payload: {mass_kg: " << trial.payload_kg << ", size_m: [0.04, 0.04, 0.02]}\n"
       << "missions:\n"
       << "  trial:\n"
       << "    target: " << vector3(face.target_m) << "\n"
       << "    normal: " << vector3(face.outward_normal) << "\n"
       << "    force_n: " << trial.force_n << "\n"
       << "    cure_s: " << parameters.cure_s << "\n"
       << "    worklife_s: 600\n"
       << "    sensor: study_payload\n"
       << "    spray_duration_s: 4\n"
       << "    sprayer: sprayer\n"
       << "    manipulator: manipulator\n";
  return yaml.str();
}

EnvelopeTrialResult parseTrialReport(const std::string& report_json) {
  EnvelopeTrialResult result;
  const nlohmann::json report = nlohmann::json::parse(report_json, nullptr, false);
  if (report.is_discarded() || !report.is_object()) {
    result.outcome = "crashed";
    result.reason = "the run report is not JSON";
    return result;
  }
  result.sim_time_s = number(report, "sim_time_s");
  result.wall_time_s = number(report, "wall_time_s");
  result.real_time_factor = number(report, "real_time_factor");
  const auto missions = report.find("missions");
  if (missions == report.end() || !missions->is_array() || missions->empty()) {
    result.outcome = "crashed";
    result.reason = "the run report has no mission";
    return result;
  }
  const nlohmann::json& mission = missions->front();
  result.outcome = text(mission, "outcome");
  result.reason = text(mission, "reason");
  result.bond = text(mission, "bond");
  result.placement_error_m = number(mission, "placement_error_m");
  result.orientation_dot = number(mission, "orientation_dot");
  result.max_impact_n = number(mission, "max_impact_n");
  if (const auto cure = mission.find("cure"); cure != mission.end() && cure->is_object()) {
    result.force_error_pct = number(*cure, "force_error_pct");
    result.force_mean_n = number(*cure, "force_mean_n");
    result.contact_lost_count = static_cast<int>(number(*cure, "contact_lost_count"));
  }
  if (result.outcome.empty()) result.outcome = "crashed";
  return result;
}

EnvelopeSummary summarizeEnvelope(const std::vector<EnvelopeTrialResult>& results) {
  EnvelopeSummary summary;
  summary.trials = static_cast<int>(results.size());
  std::vector<double> placements;
  std::vector<double> rates;
  double force_error_sum = 0.0;
  summary.orientation_min = results.empty() ? 0.0 : 1.0;
  for (const EnvelopeTrialResult& result : results) {
    if (result.falseSuccess()) ++summary.false_successes;
    if (result.missedSuccess()) ++summary.missed_successes;
    if (result.outcome == "refused") ++summary.refused;
    if (result.real_time_factor > 0.0) rates.push_back(result.real_time_factor);
    summary.max_impact_n = std::max(summary.max_impact_n, result.max_impact_n);
    if (!result.mounted()) continue;
    ++summary.mounted;
    placements.push_back(result.placement_error_m);
    summary.placement_max_m = std::max(summary.placement_max_m, result.placement_error_m);
    summary.orientation_min = std::min(summary.orientation_min, result.orientation_dot);
    force_error_sum += std::abs(result.force_error_pct);
    summary.force_error_max_abs_pct = std::max(summary.force_error_max_abs_pct, std::abs(result.force_error_pct));
  }
  if (summary.mounted == 0) summary.orientation_min = 0.0;
  summary.accepted = summary.trials - summary.refused;
  summary.success_rate = summary.accepted > 0 ? static_cast<double>(summary.mounted) / summary.accepted : 0.0;
  summary.placement_median_m = median(placements);
  summary.force_error_mean_abs_pct = summary.mounted > 0 ? force_error_sum / summary.mounted : 0.0;
  summary.real_time_factor_median = median(rates);
  return summary;
}

std::vector<HeatMapCell> successHeatMap(const std::vector<EnvelopeTrial>& trials,
                                        const std::vector<EnvelopeTrialResult>& results, TrialDimension x,
                                        StudyRange x_range, int x_bins, TrialDimension y, StudyRange y_range,
                                        int y_bins) {
  std::vector<HeatMapCell> cells(static_cast<std::size_t>(x_bins * y_bins));
  const double x_step = (x_range.high - x_range.low) / x_bins;
  const double y_step = (y_range.high - y_range.low) / y_bins;
  for (int i = 0; i < x_bins; ++i) {
    for (int j = 0; j < y_bins; ++j) {
      HeatMapCell& cell = cells[static_cast<std::size_t>(i * y_bins + j)];
      cell.x_low = x_range.low + i * x_step;
      cell.x_high = cell.x_low + x_step;
      cell.y_low = y_range.low + j * y_step;
      cell.y_high = cell.y_low + y_step;
    }
  }
  const auto bin = [](double value, StudyRange range, double step, int bins) {
    if (!(step > 0.0)) return 0;
    return std::clamp(static_cast<int>(std::floor((value - range.low) / step)), 0, bins - 1);
  };
  for (std::size_t k = 0; k < trials.size() && k < results.size(); ++k) {
    const int i = bin(x(trials[k]), x_range, x_step, x_bins);
    const int j = bin(y(trials[k]), y_range, y_step, y_bins);
    HeatMapCell& cell = cells[static_cast<std::size_t>(i * y_bins + j)];
    ++cell.trials;
    if (results[k].mounted()) ++cell.mounted;
  }
  return cells;
}

}  // namespace bondline::runner
