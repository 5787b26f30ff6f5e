#include "sweep_command.hpp"

#include <CLI/CLI.hpp>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <optional>

#include "bondline/runner/envelope_study.hpp"

namespace bondline::apps {
namespace {

constexpr int kExitDone = 0;
constexpr int kExitContradicted = 1;
constexpr int kExitBadInput = 2;

std::optional<double> parseNumber(std::string_view text) {
  double value = 0.0;
  const auto [stop, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || stop != text.data() + text.size() || text.empty() || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

// "LOW,HIGH" (or one number for both) into the range; the error names the flag.
std::optional<std::string> parseRange(const std::string& flag, const std::string& text, runner::StudyRange& range) {
  if (text.empty()) return std::nullopt;
  const std::size_t comma = text.find(',');
  const std::optional<double> low = parseNumber(std::string_view(text).substr(0, comma));
  const std::optional<double> high =
      comma == std::string::npos ? low : parseNumber(std::string_view(text).substr(comma + 1));
  if (!low || !high) return flag + ": expected LOW,HIGH (two finite numbers), got '" + text + "'";
  range = {*low, *high};
  return std::nullopt;
}

std::string defaultDirectory() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  return std::string("runs/envelope_sweep-") + stamp;
}

}  // namespace

struct SweepCommand::State {
  CLI::App* command = nullptr;
  runner::EnvelopeStudyParameters parameters;
  std::string angle, stiffness, damping, payload, wind, gust, force;
  std::string output_directory;
  bool quiet = false;
  bool no_plots = false;

  int run();
};

SweepCommand::SweepCommand(CLI::App& app) : state_(std::make_unique<State>()) {
  State& s = *state_;
  runner::EnvelopeStudyParameters& p = s.parameters;
  s.command = app.add_subcommand("sweep",
                                 "Envelope study: a seeded Monte-Carlo of whole missions over face angle, stiffness, "
                                 "damping, payload, wind and force, one process per trial on every core");
  s.command->add_option("--trials", p.trials, "Number of trials (missions)")->capture_default_str();
  s.command->add_option("--seed", p.seed, "Study seed: the same seed draws the same trials")->capture_default_str();
  s.command->add_option("--jobs", p.jobs, "Trials run at once (0: one per core)")->capture_default_str();
  s.command->add_option("--cure-s", p.cure_s, "Cure of every mission and of its resin, s")->capture_default_str();
  s.command->add_option("--face-angle-deg", s.angle, "Face angle LOW,HIGH: its normal this far below the horizontal, deg (default 0,90)");
  s.command->add_option("--stiffness", s.stiffness, "Surface stiffness LOW,HIGH, N/m, drawn log-uniform (default 100,100000)");
  s.command->add_option("--damping", s.damping, "Surface damping LOW,HIGH, N s/m, drawn log-uniform (default 50,2000)");
  s.command->add_option("--payload-kg", s.payload, "Sensor mass LOW,HIGH, kg (default 0.01,0.25)");
  s.command->add_option("--wind", s.wind, "Steady wind speed LOW,HIGH, m/s, any horizontal direction (default 0,5)");
  s.command->add_option("--gust", s.gust, "Gust standard deviation LOW,HIGH, m/s per axis (default 0,1.5)");
  s.command->add_option("--force-n", s.force, "Pressing force LOW,HIGH, N (default 1,20)");
  s.command->add_option("--target-offset-m", p.target_offset_m, "Target up to this far from the face's centre, m")
      ->capture_default_str();
  s.command->add_option("--trial-wall-limit-s", p.trial_wall_limit_s, "Kill a trial still running after this long, s")
      ->capture_default_str();
  s.command->add_option("--out", s.output_directory, "Study folder (default runs/envelope_sweep-TIME)");
  s.command->add_flag("--quiet", s.quiet, "No progress bar");
  s.command->add_flag("--no-plots", s.no_plots, "Do not draw plots (CSV only)");
}

SweepCommand::~SweepCommand() = default;
bool SweepCommand::selected() const { return state_->command->parsed(); }
int SweepCommand::run() const { return state_->run(); }

int SweepCommand::State::run() {
  const std::pair<const char*, std::pair<std::string*, runner::StudyRange*>> ranges[] = {
      {"--face-angle-deg", {&angle, &parameters.face_angle_deg}},
      {"--stiffness", {&stiffness, &parameters.stiffness_n_per_m}},
      {"--damping", {&damping, &parameters.damping_n_s_per_m}},
      {"--payload-kg", {&payload, &parameters.payload_kg}},
      {"--wind", {&wind, &parameters.wind_speed_m_per_s}},
      {"--gust", {&gust, &parameters.gust_standard_deviation_m_per_s}},
      {"--force-n", {&force, &parameters.force_n}},
  };
  for (const auto& [flag, target] : ranges) {
    if (const std::optional<std::string> error = parseRange(flag, *target.first, *target.second)) {
      std::cerr << "error: " << *error << "\n";
      return kExitBadInput;
    }
  }
  if (const std::vector<std::string> issues = runner::envelopeStudyIssues(parameters); !issues.empty()) {
    std::cerr << "error: the study's flags are not valid; nothing was run:\n";
    for (const std::string& issue : issues) std::cerr << "  --" << issue << "\n";
    return kExitBadInput;
  }
  runner::EnvelopeStudyOptions options;
  options.output_directory = output_directory.empty() ? defaultDirectory() : output_directory;
  options.show_progress = !quiet;
  options.write_plots = !no_plots;
  const runner::EnvelopeStudyReport report = runner::runEnvelopeStudy(parameters, options);
  const runner::EnvelopeSummary& s = report.summary;
  std::printf("envelope study: %d trials in %.0f s, %d refused (force not reachable), %d mounted (%.1f %% of %d "
              "accepted), verdict against truth: %d false successes, %d missed\n",
              s.trials, report.wall_time_s, s.refused, s.mounted, 100.0 * s.success_rate, s.accepted,
              s.false_successes, s.missed_successes);
  std::printf("  mounted: placement median %.2f mm, max %.2f mm; orientation min %.6f; cure force error mean %.2f %%, "
              "max %.2f %%; largest impact %.1f N; real-time factor median %.0fx\n",
              1e3 * s.placement_median_m, 1e3 * s.placement_max_m, s.orientation_min, s.force_error_mean_abs_pct,
              s.force_error_max_abs_pct, s.max_impact_n, s.real_time_factor_median);
  int broken = 0;
  for (const runner::EnvelopeTrialResult& result : report.results) {
    if (result.outcome == "crashed" || result.outcome == "timeout") ++broken;
  }
  if (broken > 0) std::printf("  %d trial(s) crashed or timed out (see trials.csv)\n", broken);
  std::printf("  study folder: %s\n  study report: %s/index.html\n", options.output_directory.c_str(),
              options.output_directory.c_str());
  return s.false_successes + s.missed_successes + broken > 0 ? kExitContradicted : kExitDone;
}

}  // namespace bondline::apps
