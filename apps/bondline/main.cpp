// The bondline executable: one binary, one subcommand per job.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "bondline/core/arm_kinematics.hpp"
#include "bondline/core/logging.hpp"
#include "bondline/core/schema_entry.hpp"
#include "bondline/core/units.hpp"
#include "bondline/scenario/scenario_parameters.hpp"
#include "bondline/runner/run_index.hpp"
#include "bondline/runner/scenario_run.hpp"
#include "bondline/runner/scenario_sweep.hpp"
#include "sweep_command.hpp"
#include "detect_command.hpp"
#include "embedded_configs.hpp"
#include "mission_command.hpp"
#include "plan_command.hpp"
#include "serve_command.hpp"
#include "sim_command.hpp"

namespace {

constexpr int kExitCompleted = 0;
constexpr int kExitRunFailed = 1;
constexpr int kExitBadInput = 2;
constexpr const char* kDefaultScenario = "bridge_mission";

std::string embeddedNames() {
  std::string names;
  for (std::size_t i = 0; i < bondline::embedded::embeddedFileCount(); ++i) {
    names += (i ? ", " : "") + std::string(bondline::embedded::embeddedFileName(i));
  }
  return names;
}

// A scenario argument is a file path, or the name of an embedded scenario.
bondline::ScenarioParameters loadScenarioArgument(const std::string& argument) {
  if (std::filesystem::exists(argument)) return bondline::loadScenarioFile(argument);
  const std::string_view text = bondline::embedded::embeddedFile(argument);
  if (text.empty()) {
    bondline::ConfigErrors errors;
    errors.add(argument, "no such file, and not an embedded scenario (embedded: " + embeddedNames() + ")");
    throw bondline::ConfigError(errors);
  }
  return bondline::loadScenarioText(text, "embedded:" + argument);
}

std::string defaultRunDirectory(const std::string& scenario_name) {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  return "runs/" + scenario_name + "-" + stamp;
}

bool writeReport(const std::string& path, const std::string& json) {
  if (path.empty()) return true;
  std::ofstream report_file(path);
  if (!report_file) {
    std::cerr << "error: --report " << path << ": cannot write the file\n";
    return false;
  }
  report_file << json << "\n";
  return true;
}

int runSweep(const bondline::ScenarioParameters& scenario, const bondline::runner::RunOptions& options,
             const std::string& report_path) {
  const bondline::runner::SweepReport sweep = bondline::runner::runSweep(scenario, options);
  const std::string json = bondline::runner::toJson(sweep);
  std::ofstream(options.output_directory + "/sweep.json") << json << "\n";
  if (!writeReport(report_path, json)) return kExitBadInput;
  std::printf("%s: %s, %zu runs sweeping %s\n", sweep.scenario.c_str(), sweep.outcome.c_str(), sweep.runs.size(),
              sweep.parameter.c_str());
  for (const auto& run : sweep.runs) {
    for (const auto& vehicle : run.report.vehicles) {
      if (!vehicle.contact) continue;
      const auto& contact = *vehicle.contact;
      std::printf("  %s = %g: %s, force error %.2f %%, std %.3f N, settling %.2f s, overshoot %.1f %%, lost %d, "
                  "orientation %.5f, placement %.4f m, stiffness %s %.3g N/m\n",
                  sweep.parameter.c_str(), run.value, run.report.outcome.c_str(), contact.force_mean_error_pct,
                  contact.force_std_n, contact.settling_time_s, contact.overshoot_pct, contact.contact_lost_count,
                  contact.orientation_dot, contact.contact_point_error_m,
                  contact.stiffness_estimate_kind == "lower_bound" ? "at least" : "estimate",
                  contact.stiffness_estimate_n_per_m);
    }
  }
  std::printf("  run folder: %s\n", options.output_directory.c_str());
  if (const std::string index = bondline::runner::writeSweepIndex(options.output_directory, sweep); !index.empty()) {
    std::printf("  run report: %s\n", index.c_str());
  }
  return sweep.outcome == "completed" ? kExitCompleted : kExitRunFailed;
}

// The loader reads the missions section with the mission's own declaration
// (core/mission_spec.hpp), ranges included; this checks the typed missions
// once more as the orchestrator will take them, so a scenario changed in code
// is held to the same rules before anything starts.
bool missionsValid(const bondline::ScenarioParameters& scenario) {
  const std::vector<std::string> problems = bondline::runner::missionProblems(scenario);
  if (problems.empty()) return true;
  std::cerr << "error: the configuration is not valid; nothing was started:\n";
  for (const std::string& problem : problems) std::cerr << problem << "\n";
  return false;
}

int runCommand(const std::string& scenario_argument, const std::string& report_path, double real_time_factor,
               std::string output_directory, bool quiet, bool no_plots) {
  const bondline::ScenarioParameters scenario = loadScenarioArgument(scenario_argument);
  if (!missionsValid(scenario)) return kExitBadInput;
  if (output_directory.empty()) output_directory = defaultRunDirectory(scenario.name);
  bondline::runner::RunOptions options;
  options.real_time_factor = real_time_factor;
  options.output_directory = output_directory;
  options.show_progress = !quiet;
  options.write_plots = !no_plots;
  if (bondline::runner::hasSweep(scenario)) return runSweep(scenario, options, report_path);
  const bondline::runner::RunReport report = bondline::runner::runScenario(scenario, options);
  const std::string json = bondline::runner::toJson(report);
  std::ofstream(output_directory + "/run.json") << json << "\n";
  if (!writeReport(report_path, json)) return kExitBadInput;
  std::printf("%s: %s after %.1f s simulated in %.2f s (%.0fx real time)\n", report.scenario.c_str(),
              report.outcome.c_str(), report.sim_time_s, report.wall_time_s, report.real_time_factor);
  if (!report.reason.empty()) std::printf("  reason: %s\n", report.reason.c_str());
  for (const auto& mission : report.missions) {
    std::printf("  mission %s: %s, bond %s, placement %.4f m, orientation %.5f, cure %.2f N (std %.3f, %.2f..%.2f) for "
                "%.0f s, contact lost %d\n",
                mission.id.c_str(), mission.outcome.c_str(), mission.bond.c_str(), mission.placement_error_m,
                mission.orientation_dot, mission.cure.force_mean_n, mission.cure.force_std_n, mission.cure.force_min_n,
                mission.cure.force_max_n, mission.cure.cure_s, mission.cure.contact_lost_count);
    std::printf("   ");
    for (const auto& phase : mission.phases) std::printf(" %s %.1f-%.1f s", phase.name.c_str(), phase.start_s, phase.end_s);
    std::printf("\n");
  }
  for (const auto& vehicle : report.vehicles) {
    if (!report.missions.empty()) {
      std::printf("  %-12s %-11s energy %.0f J, %.0f s of flight left, collisions %d\n", vehicle.id.c_str(),
                  vehicle.type.c_str(), vehicle.energy_j, vehicle.remaining_flight_time_s, vehicle.collisions);
      continue;
    }
    std::printf("  %-12s %-11s tracking rms %.3f m, max tilt %.3f rad, energy %.0f J, collisions %d, %s\n",
                vehicle.id.c_str(), vehicle.type.c_str(), vehicle.tracking_rms_m, vehicle.max_tilt_rad,
                vehicle.energy_j, vehicle.collisions, vehicle.final_phase.c_str());
    if (vehicle.contact && vehicle.contact->contact_made) {
      const auto& contact = *vehicle.contact;
      std::printf("  %-12s contact on %s: %.2f N held %.0f s, error %.2f %%, std %.3f N, settling %.2f s, "
                  "overshoot %.1f %%, lost %d, orientation %.5f, placement %.4f m\n",
                  "", contact.surface.c_str(), contact.force_ref_n, contact.hold_s, contact.force_mean_error_pct,
                  contact.force_std_n, contact.settling_time_s, contact.overshoot_pct, contact.contact_lost_count,
                  contact.orientation_dot, contact.contact_point_error_m);
      if (contact.stiffness_estimate_kind == "estimate") {
        std::printf("  %-12s surface stiffness %.3g N/m (%.3g..%.3g)%s; true %.3g N/m, effective %.3g N/m\n", "",
                    contact.stiffness_estimate_n_per_m, contact.stiffness_lower_bound_n_per_m,
                    contact.stiffness_upper_bound_n_per_m, contact.stiffness_settled ? "" : ", still creeping",
                    contact.stiffness_true_n_per_m, contact.stiffness_effective_n_per_m);
      } else if (contact.stiffness_estimate_kind == "lower_bound") {
        std::printf("  %-12s surface stiffness at least %.3g N/m (pressed depth %.3f +- %.3f mm, below what odometry "
                    "resolves); true %.3g N/m, effective %.3g N/m\n",
                    "", contact.stiffness_lower_bound_n_per_m, 1e3 * contact.pressed_depth_m,
                    1e3 * contact.pressed_depth_std_m, contact.stiffness_true_n_per_m,
                    contact.stiffness_effective_n_per_m);
      }
    }
  }
  std::printf("  run folder: %s\n", output_directory.c_str());
  if (const std::string index = bondline::runner::writeRunIndex(output_directory, report); !index.empty()) {
    std::printf("  run report: %s\n", index.c_str());
  }
  return report.outcome == "completed" ? kExitCompleted : kExitRunFailed;
}

int configCheck(const std::string& path) {
  const bondline::ScenarioParameters scenario = loadScenarioArgument(path);
  if (!missionsValid(scenario)) return kExitBadInput;
  std::printf("%s: valid scenario '%s' with %zu vehicle(s) and %zu bridge element(s)\n", path.c_str(),
              scenario.name.c_str(), scenario.vehicles.size(), scenario.world.bridge.size());
  return 0;
}

int configSchema() {
  std::printf("| key | type | unit | default | range | meaning |\n|---|---|---|---|---|---|\n");
  for (const bondline::SchemaEntry& entry : bondline::scenarioSchema()) {
    std::printf("| %s | %s | %s | %s | %s | %s |\n", entry.path.c_str(), entry.type.c_str(), entry.unit.c_str(),
                entry.default_text.c_str(), entry.range_text.c_str(), entry.description.c_str());
  }
  return 0;
}

int armOptimal(double delta_deg, const std::string& scenario_argument, const std::string& vehicle_id) {
  bondline::ArmParameters arm;
  if (!scenario_argument.empty()) {
    const bondline::ScenarioParameters scenario = loadScenarioArgument(scenario_argument);
    const bondline::VehicleSetup* found = nullptr;
    for (const auto& setup : scenario.vehicles) {
      if (setup.vehicle.arm && (vehicle_id.empty() || setup.vehicle.id == vehicle_id)) {
        found = &setup;
        break;
      }
    }
    if (!found) {
      std::cerr << "error: --vehicle: no manipulator '" << vehicle_id << "' in " << scenario_argument << "\n";
      return kExitBadInput;
    }
    arm = *found->vehicle.arm;
  }
  const bondline::ArmKinematics kinematics(arm);
  const bondline::OptimalArmPose pose = kinematics.optimalPose(bondline::degreesToRadians(delta_deg));
  const bondline::Vector2 tip = kinematics.endEffectorPosition(pose.joints);
  std::printf("approach angle delta: %.3f deg (%.6f rad)\n", delta_deg, pose.approach_angle);
  std::printf("q* = [%.6f, %.6f, %.6f] rad  ([%.2f, %.2f, %.2f] deg)\n", pose.joints.x(), pose.joints.y(),
              pose.joints.z(), bondline::radiansToDegrees(pose.joints.x()),
              bondline::radiansToDegrees(pose.joints.y()), bondline::radiansToDegrees(pose.joints.z()));
  std::printf("dexterity %.4f  reach %.4f  limits %.4f  (normalised)  manifold %.4f\n", pose.measures.dexterity,
              pose.measures.reach, pose.measures.limits, pose.measures.manifold);
  std::printf("contact face in the arm base frame: x %.4f m forward, y %.4f m up\n", tip.x(), tip.y());
  return 0;
}

// --log-level, --log-format and --log-file, on every command and subcommand
// (the same three values whichever level of the command line names them).
struct LogFlags {
  std::string level = bondline::logging::levelName(bondline::logging::Settings{}.level);
  std::string format = bondline::logging::formatName(bondline::logging::Settings{}.format);
  std::string file;
};

void addLogFlags(CLI::App& command, LogFlags& flags) {
  command.add_option("--log-level", flags.level,
                     "Diagnostic log level: " + bondline::logging::levelNames() + " (default warn)")
      ->type_name("LEVEL")
      ->group("Logging");
  command.add_option("--log-format", flags.format,
                     "Log lines as text, or json: one object per line (time, level, component, mission, vehicle, "
                     "message)")
      ->type_name("FORMAT")
      ->group("Logging");
  command.add_option("--log-file", flags.file, "Append the log to this file instead of stderr")
      ->type_name("PATH")
      ->group("Logging");
  for (CLI::App* subcommand : command.get_subcommands([](CLI::App*) { return true; })) addLogFlags(*subcommand, flags);
}

// Read here rather than by CLI11 so that a bad value is exit 2 with the flag
// named and the choices listed, before anything starts.
int applyLogFlags(const LogFlags& flags) {
  const auto level = bondline::logging::levelFromName(flags.level);
  if (!level) {
    std::cerr << "error: --log-level '" << flags.level << "': must be one of " << bondline::logging::levelNames()
              << "; nothing was started\n";
    return kExitBadInput;
  }
  const auto format = bondline::logging::formatFromName(flags.format);
  if (!format) {
    std::cerr << "error: --log-format '" << flags.format << "': must be one of " << bondline::logging::formatNames()
              << "; nothing was started\n";
    return kExitBadInput;
  }
  if (const auto configured = bondline::logging::configure({*level, *format, flags.file}); !configured) {
    std::cerr << "error: --log-file " << flags.file << ": " << configured.message() << "; nothing was started\n";
    return kExitBadInput;
  }
  return kExitCompleted;
}

int runSelected(int argc, char** argv);

}  // namespace

int main(int argc, char** argv) {
  const int exit_code = runSelected(argc, argv);
  bondline::logging::flush();
  return exit_code;
}

namespace {

int runSelected(int argc, char** argv) {
  CLI::App app{"Bondline: two drones mount inspection sensors on bridges with a two-component adhesive.\n"
               "Simulation, control and mission tools in one executable."};
  app.require_subcommand(1);

  auto* run = app.add_subcommand("run", "Run a scenario in one process (world, agents) and write a report");
  std::string scenario_argument = kDefaultScenario;
  std::string report_path;
  std::string output_directory;
  double real_time_factor = 0.0;
  bool quiet = false;
  bool no_plots = false;
  run->add_option("scenario", scenario_argument,
                  "Scenario YAML file, or the name of an embedded scenario (default: the main job, '" +
                      std::string(kDefaultScenario) + "')");
  run->add_option("--report", report_path, "Also write the JSON report to this file");
  run->add_option("--rtf", real_time_factor, "Real-time factor: 1 = wall time, 0 = as fast as possible")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--out", output_directory, "Run folder for telemetry, plots and run.json (default runs/NAME-TIME)");
  run->add_flag("--quiet", quiet, "No progress line");
  run->add_flag("--no-plots", no_plots, "Do not draw plots (CSV only)");

  auto* config = app.add_subcommand("config", "Check scenario files and list every configuration key");
  config->require_subcommand(1);
  auto* check = config->add_subcommand("check", "Validate a scenario file and report every problem");
  std::string check_path;
  check->add_option("scenario", check_path, "Scenario YAML file or embedded scenario name")->required();
  auto* schema = config->add_subcommand("schema", "Print every key with its unit, default and range (Markdown)");
  auto* show = config->add_subcommand("show", "Print an embedded scenario");
  std::string show_name = kDefaultScenario;
  show->add_option("name", show_name, "Embedded scenario name");

  auto* arm = app.add_subcommand("arm", "Arm kinematics tools");
  arm->require_subcommand(1);
  auto* optimal = arm->add_subcommand("optimal", "Optimal arm pose q* for an approach angle (dexterity x reach x limits)");
  double delta_deg = 0.0;
  std::string arm_scenario;
  std::string arm_vehicle;
  optimal->add_option("--delta-deg", delta_deg, "Approach angle in the body x-z plane, degrees (0 = forward)")
      ->check(CLI::Range(-180.0, 180.0));
  optimal->add_option("--scenario", arm_scenario, "Take the arm from this scenario (default: the reference arm)");
  optimal->add_option("--vehicle", arm_vehicle, "Manipulator id within --scenario (default: the first)");

  auto* plan = app.add_subcommand("plan", "Time-optimal trajectory (TOPP-RA) through a waypoint CSV, sampled every --ts");
  bondline::apps::PlanOptions plan_options;
  plan->add_option("--waypoints", plan_options.waypoints_path, "CSV: header of DoF names, then >= 2 waypoint rows (required)");
  plan->add_option("--limits", plan_options.limits_path,
                   "CSV: the same header, then velocity limits and acceleration limits rows, all > 0 (required)");
  plan->add_option("--ts", plan_options.sample_time, "Sample time, s (default 0.01)");
  plan->add_option("--gridpoints", plan_options.gridpoints, "TOPP-RA gridpoints (default max(100, 2 x waypoints))");
  plan->add_option("--step-dofs", plan_options.step_dofs, "DoFs moved as steps at the final waypoint, e.g. fx,beta")
      ->delimiter(',');
  plan->add_option("--out", plan_options.output_path, "Write the trajectory CSV: t, positions, <name>_d, <name>_dd");
  bool model_correct = false;
  std::string model_scenario = "contact_wall";
  std::string model_vehicle;
  int model_passes = 1;
  plan->add_flag("--model-correct", model_correct,
                 "Fly the plan on a simulated copy of the manipulator, correct q1..q3 by eq. (21) and report both "
                 "flights' end-effector errors; --out then holds the corrected plan (needs DoFs x,y,z,yaw,q1,q2,q3)");
  plan->add_option("--model-scenario", model_scenario, "Scenario (file or embedded name) whose manipulator is copied")
      ->capture_default_str();
  plan->add_option("--model-vehicle", model_vehicle, "Manipulator id within --model-scenario (default: the first)");
  plan->add_option("--model-passes", model_passes, "Rehearse-and-correct rounds (the paper: 1)")
      ->check(CLI::Range(1, 5))
      ->capture_default_str();

  auto* detect = app.add_subcommand(
      "detect", "Find paint blobs in RGB-D frames (colour PNG + 16-bit depth PNG): one frame or a recording; JSON on stdout");
  bondline::apps::DetectOptions detect_options;
  detect->add_option("--color", detect_options.color_path, "One frame: 8-bit colour PNG");
  detect->add_option("--depth", detect_options.depth_path, "One frame: 16-bit single-channel depth PNG, same size, aligned");
  detect->add_option("--frames", detect_options.frames_folder,
                     "A recording: folder of <stem>_color.png + <stem>_depth.png, or color/ + depth/ subfolders");
  detect->add_option("--frame-list", detect_options.frame_list, "A recording: file of 'colour-path depth-path' lines");
  detect->add_option("--intrinsics", detect_options.intrinsics_path,
                     "JSON file with fx, fy, cx, cy, width, height (instead of --fx --fy --cx --cy)");
  detect->add_option("--fx", detect_options.fx, "Focal length x, px (required without --intrinsics)");
  detect->add_option("--fy", detect_options.fy, "Focal length y, px (required without --intrinsics)");
  detect->add_option("--cx", detect_options.cx, "Principal point x, px (required without --intrinsics)");
  detect->add_option("--cy", detect_options.cy, "Principal point y, px (required without --intrinsics)");
  detect->add_option("--output", detect_options.output_path, "Write the JSON lines to this file instead of stdout");
  detect->add_option("--read-ahead", detect_options.read_ahead,
                     "A recording: frames read before they are detected back to back (default 16, 1..64)");
  detect->add_option("--depth-scale", detect_options.depth_scale, "Metres per depth unit (default 0.001: millimetres)");
  detect->add_option("--hsv-lo", detect_options.hsv_low, "Lower HSV bound h,s,v (default 5,150,50)");
  detect->add_option("--hsv-hi", detect_options.hsv_high, "Upper HSV bound h,s,v (default 22,255,255)");
  detect->footer(bondline::apps::kDetectHelpFooter);

  const bondline::apps::MissionCommands mission_commands(app);
  const bondline::apps::ServeCommand serve_command(app, loadScenarioArgument);
  const bondline::apps::SimCommand sim_command(app, loadScenarioArgument);
  const bondline::apps::SweepCommand sweep_command(app);
  LogFlags log_flags;
  addLogFlags(app, log_flags);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // CLI11 prints the message naming the flag; --help and --version are not errors.
    return app.exit(error) == 0 ? kExitCompleted : kExitBadInput;
  }
  if (const int refused = applyLogFlags(log_flags); refused != kExitCompleted) return refused;
  bondline::logging::logger(bondline::logging::Component::cli)
      .debug("bondline " + app.get_subcommands().front()->get_name() + ", log level " + log_flags.level);
  try {
    if (*run) return runCommand(scenario_argument, report_path, real_time_factor, output_directory, quiet, no_plots);
    if (*check) return configCheck(check_path);
    if (*optimal) return armOptimal(delta_deg, arm_scenario, arm_vehicle);
    if (*plan) {
      if (model_correct) {
        const bondline::ScenarioParameters scenario = loadScenarioArgument(model_scenario);
        const bondline::VehicleSetup* found = nullptr;
        for (const auto& setup : scenario.vehicles) {
          if (setup.vehicle.arm && (model_vehicle.empty() || setup.vehicle.id == model_vehicle)) {
            found = &setup;
            break;
          }
        }
        if (!found) {
          std::cerr << "error: --model-vehicle: no manipulator '" << model_vehicle << "' in " << model_scenario << "\n";
          return kExitBadInput;
        }
        plan_options.model_correction = bondline::apps::ModelCorrectionOptions{
            found->vehicle, found->controller, scenario.world.gravity, scenario.world.step_s, scenario.seed,
            model_passes};
      }
      return bondline::apps::runPlanCommand(plan_options);
    }
    if (*detect) return bondline::apps::runDetectCommand(detect_options);
    if (mission_commands.selected()) return mission_commands.run();
    if (serve_command.selected()) return serve_command.run();
    if (sim_command.selected()) return sim_command.run();
    if (sweep_command.selected()) return sweep_command.run();
    if (*schema) return configSchema();
    if (*show) {
      const std::string_view text = bondline::embedded::embeddedFile(show_name);
      if (text.empty()) {
        std::cerr << "error: no embedded scenario '" << show_name << "' (embedded: " << embeddedNames() << ")\n";
        return kExitBadInput;
      }
      std::cout << text;
      return 0;
    }
  } catch (const bondline::ConfigError& error) {
    std::cerr << "error: the configuration is not valid; nothing was started:\n" << error.what();
    return kExitBadInput;
  } catch (const std::filesystem::filesystem_error& error) {
    std::cerr << "error: " << error.what() << "\n";
    return kExitBadInput;
  }
  return 0;
}

}  // namespace
