#include "bondline/runner/scenario_sweep.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>

#include "plot_writer.hpp"

namespace bondline::runner {
namespace {

std::string label(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", value);
  return text;
}

}  // namespace

bool hasSweep(const ScenarioParameters& scenario) { return !scenario.beta_sweep.empty(); }

SweepReport runBetaSweep(const ScenarioParameters& scenario, const RunOptions& options) {
  SweepReport sweep;
  sweep.scenario = scenario.name;
  sweep.parameter = "beta";
  sweep.outcome = "completed";
  std::vector<std::string> series;  // per run: telemetry file, contact time, title
  for (const double beta : scenario.beta_sweep) {
    ScenarioParameters variant = scenario;
    variant.beta_sweep.clear();
    variant.name = scenario.name + "_beta_" + label(beta);
    for (VehicleSetup& setup : variant.vehicles) {
      if (setup.contact) setup.contact->beta = beta;
    }
    RunOptions run_options = options;
    const std::string folder = "beta_" + label(beta);
    if (!options.output_directory.empty()) run_options.output_directory = options.output_directory + "/" + folder;
    SweepRun run{beta, runScenario(variant, run_options)};
    if (run.report.outcome != "completed") sweep.outcome = "failed";
    if (!options.output_directory.empty()) {
      std::ofstream(run_options.output_directory + "/run.json") << toJson(run.report) << "\n";
      for (const VehicleReport& vehicle : run.report.vehicles) {
        if (vehicle.contact && vehicle.contact->contact_made) {
          series.push_back(folder + "/telemetry_" + vehicle.id + ".csv");
          series.push_back(std::to_string(vehicle.contact->contact_time_s));
          series.push_back("beta = " + label(beta));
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
