#include "bondline/runner/scenario_sweep.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "bondline/runner/run_index.hpp"
#include "plot_writer.hpp"

namespace bondline::runner {
namespace {

std::string label(const char* format, double value) {
  char text[32];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

// What a sweep varies, and how a run is named after it.
struct SweptParameter {
  std::string name;
  const std::vector<double>* values;
  const char* format;  // the value in folder names and titles
  const char* unit;
  void (*apply)(ScenarioParameters&, double);
};

SweptParameter sweptParameter(const ScenarioParameters& scenario) {
  if (!scenario.stiffness_sweep.empty()) {
    return {"stiffness", &scenario.stiffness_sweep, "%g", " N/m", [](ScenarioParameters& variant, double stiffness) {
              for (BridgeElement& element : variant.world.bridge) element.material.stiffness = stiffness;
            }};
  }
  return {"beta", &scenario.beta_sweep, "%.2f", "", [](ScenarioParameters& variant, double beta) {
            for (VehicleSetup& setup : variant.vehicles) {
              if (setup.contact) setup.skills.contact.beta = beta;
            }
          }};
}

}  // namespace

bool hasSweep(const ScenarioParameters& scenario) {
  return !scenario.beta_sweep.empty() || !scenario.stiffness_sweep.empty();
}

SweepReport runSweep(const ScenarioParameters& scenario, const RunOptions& options) {
  const SweptParameter parameter = sweptParameter(scenario);
  SweepReport sweep;
  sweep.scenario = scenario.name;
  sweep.parameter = parameter.name;
  sweep.outcome = "completed";
  std::vector<std::string> series;  // per run: telemetry file, contact time, title
  for (const double value : *parameter.values) {
    ScenarioParameters variant = scenario;
    variant.beta_sweep.clear();
    variant.stiffness_sweep.clear();
    const std::string value_label = label(parameter.format, value);
    variant.name = scenario.name + "_" + parameter.name + "_" + value_label;
    parameter.apply(variant, value);
    RunOptions run_options = options;
    const std::string folder = parameter.name + "_" + value_label;
    if (!options.output_directory.empty()) run_options.output_directory = options.output_directory + "/" + folder;
    SweepRun run{value, runScenario(variant, run_options), folder};
    if (run.report.outcome != "completed") sweep.outcome = "failed";
    if (!options.output_directory.empty()) {
      std::ofstream(run_options.output_directory + "/run.json") << toJson(run.report) << "\n";
      writeRunIndex(run_options.output_directory, run.report);
      for (const VehicleReport& vehicle : run.report.vehicles) {
        if (vehicle.contact && vehicle.contact->contact_made) {
          series.push_back(folder + "/telemetry_" + vehicle.id + ".csv");
          series.push_back(std::to_string(vehicle.contact->contact_time_s));
          series.push_back(parameter.name + " = " + value_label + parameter.unit);
          break;
        }
      }
    }
    sweep.runs.push_back(std::move(run));
  }
  if (!options.output_directory.empty() && options.write_plots) {
    for (const std::string& file : writeSweepForcePlot(options.output_directory, scenario.name, series)) {
      sweep.files.push_back(file);
    }
    if (sweep.parameter == "stiffness") {
      std::vector<StiffnessPoint> points;
      for (const SweepRun& run : sweep.runs) {
        for (const VehicleReport& vehicle : run.report.vehicles) {
          if (!vehicle.contact || vehicle.contact->stiffness_estimate_kind.empty()) continue;
          const ContactReport& contact = *vehicle.contact;
          points.push_back({contact.stiffness_true_n_per_m, contact.stiffness_effective_n_per_m,
                            contact.stiffness_estimate_n_per_m, contact.stiffness_lower_bound_n_per_m,
                            contact.stiffness_upper_bound_n_per_m, contact.stiffness_estimate_kind == "estimate"});
          break;
        }
      }
      for (const std::string& file : writeSweepStiffnessPlot(options.output_directory, scenario.name, points)) {
        sweep.files.push_back(file);
      }
    }
  }
  return sweep;
}

std::string toJson(const SweepReport& report) {
  nlohmann::ordered_json json;
  json["scenario"] = report.scenario;
  json["outcome"] = report.outcome;
  json["sweep"] = report.parameter;
  // One line per value with the figures the study compares (the full reports follow).
  json["summary"] = nlohmann::ordered_json::array();
  for (const SweepRun& run : report.runs) {
    for (const VehicleReport& vehicle : run.report.vehicles) {
      if (!vehicle.contact || !vehicle.contact->contact_made) continue;
      const ContactReport& contact = *vehicle.contact;
      nlohmann::ordered_json line;
      line[report.parameter] = run.value;
      line["settling_time_s"] = contact.settling_time_s;
      line["overshoot_pct"] = contact.overshoot_pct;
      line["force_std_n"] = contact.force_std_n;
      line["force_mean_error_pct"] = contact.force_mean_error_pct;
      line["contact_lost_count"] = contact.contact_lost_count;
      line["uav_normal_travel_m"] = contact.uav_normal_travel_m;
      line["arm_joint_travel_rad"] = contact.arm_joint_travel_rad;
      line["orientation_dot"] = contact.orientation_dot;
      line["contact_point_error_m"] = contact.contact_point_error_m;
      const auto finite = [](double value) { return std::isfinite(value) ? nlohmann::ordered_json(value) : nullptr; };
      line["stiffness_true_n_per_m"] = contact.stiffness_true_n_per_m;
      line["stiffness_effective_n_per_m"] = finite(contact.stiffness_effective_n_per_m);
      line["stiffness_estimate_n_per_m"] = finite(contact.stiffness_estimate_n_per_m);
      line["stiffness_estimate_kind"] = contact.stiffness_estimate_kind.empty()
                                            ? nlohmann::ordered_json(nullptr)
                                            : nlohmann::ordered_json(contact.stiffness_estimate_kind);
      json["summary"].push_back(line);
      break;
    }
  }
  json["runs"] = nlohmann::ordered_json::array();
  for (const SweepRun& run : report.runs) {
    nlohmann::ordered_json entry;
    entry[report.parameter] = run.value;
    entry["report"] = nlohmann::ordered_json::parse(toJson(run.report));
    json["runs"].push_back(entry);
  }
  json["files"] = report.files;
  return json.dump(2);
}

}  // namespace bondline::runner
