// The envelope study's run: a pool of child `bondline run` processes, one per
// trial, the progress line, and what the study writes.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "bondline/agents/contact/reachable_force.hpp"
#include "bondline/runner/envelope_study.hpp"
#include "bondline/core/config_error.hpp"
#include "bondline/scenario/scenario_parameters.hpp"
#include "envelope_outputs.hpp"

extern char** environ;

namespace bondline::runner {
namespace {

namespace fs = std::filesystem;
using SteadyClock = std::chrono::steady_clock;

std::string trialDirectoryName(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "trial_%04d", index);
  return name;
}

std::string readFile(const fs::path& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

// The last non-empty line a child wrote: why it refused or crashed.
std::string lastLine(const std::string& text) {
  std::istringstream lines(text);
  std::string line;
  std::string last;
  while (std::getline(lines, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  }
  return last;
}

struct RunningTrial {
  pid_t pid = -1;
  int index = 0;
  SteadyClock::time_point started;
  bool killed = false;
};

pid_t spawnTrial(const std::string& executable, const fs::path& directory) {
  const std::string scenario = (directory / "scenario.yaml").string();
  const std::string report = (directory / "report.json").string();
  const std::string log = (directory / "log.txt").string();
  const std::string out = directory.string();
  std::vector<std::string> arguments = {executable, "run",   scenario, "--quiet", "--no-plots",
                                        "--report", report, "--out",   out};
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int error = posix_spawn(&pid, executable.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) throw std::runtime_error("could not start " + executable + ": " + std::strerror(error));
  return pid;
}

EnvelopeTrialResult finishedTrial(const fs::path& directory, int wait_status, bool killed) {
  const std::string log = readFile(directory / "log.txt");
  if (killed) {
    EnvelopeTrialResult result;
    result.outcome = "timeout";
    result.reason = "still running at the study's per-trial wall limit; killed";
    return result;
  }
  const bool exited = WIFEXITED(wait_status);
  const int code = exited ? WEXITSTATUS(wait_status) : -1;
  if (exited && code == 2) {
    // Bad input: the scenario was refused before anything flew (for example
    // a force the resin's window does not allow).
    EnvelopeTrialResult result;
    result.outcome = "refused";
    result.reason = lastLine(log);
    return result;
  }
  if (!fs::exists(directory / "report.json")) {
    EnvelopeTrialResult result;
    result.outcome = "crashed";
    result.reason = exited ? "exit status " + std::to_string(code) + ": " + lastLine(log)
                           : "killed by signal " + std::to_string(WTERMSIG(wait_status));
    return result;
  }
  return parseTrialReport(readFile(directory / "report.json"));
}

// What the static balance allows on the trial's face, for the tables: the
// same check `bondline run` refuses a mission with.
void noteReach(const EnvelopeTrial& trial, const EnvelopeStudyParameters& parameters, EnvelopeTrialResult& result) {
  // The trial's world and vehicles at the lowest force: a force above the
  // reachable one would be refused by the loader, which is what is asked.
  EnvelopeTrial gentle = trial;
  gentle.force_n = parameters.force_n.low;
  ScenarioParameters scenario;
  try {
    scenario = loadScenarioText(trialScenarioYaml(gentle, parameters), "trial");
  } catch (const ConfigError&) {
    result.reach_limit = "not reachable at the lowest force";
    return;
  }
  for (const VehicleSetup& setup : scenario.vehicles) {
    if (!setup.vehicle.arm) continue;
    const contact::ReachableForce reach = contact::reachablePressingForce(
        setup.vehicle, setup.controller, scenario.world.gravity, trial.face_angle_deg * M_PI / 180.0,
        scenario.world.wind);
    result.reachable_force_n = reach.max_force_n;
    result.reach_limit = reach.limit;
    return;
  }
}

std::string minutesSeconds(double seconds) {
  char text[32];
  const int whole = static_cast<int>(std::lround(std::max(0.0, seconds)));
  std::snprintf(text, sizeof text, "%dm%02ds", whole / 60, whole % 60);
  return text;
}

void printProgress(int done, int total, int mounted, double elapsed_s) {
  constexpr int kBarWidth = 30;
  const int filled = total > 0 ? done * kBarWidth / total : 0;
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kBarWidth, '.');
  const double eta = done > 0 ? elapsed_s * (total - done) / done : 0.0;
  std::fprintf(stderr, "\renvelope [%s] %d/%d trials, %d mounted, %d not, %s elapsed, eta %s   ", bar.c_str(), done,
               total, mounted, done - mounted, minutesSeconds(elapsed_s).c_str(), minutesSeconds(eta).c_str());
  std::fflush(stderr);
}

}  // namespace

EnvelopeStudyReport runEnvelopeStudy(const EnvelopeStudyParameters& parameters, const EnvelopeStudyOptions& options) {
  if (const std::vector<std::string> issues = envelopeStudyIssues(parameters); !issues.empty()) {
    throw std::invalid_argument(issues.front());
  }
  const SteadyClock::time_point start = SteadyClock::now();
  const std::string executable =
      options.executable.empty() ? fs::read_symlink("/proc/self/exe").string() : options.executable;
  const fs::path root(options.output_directory);
  fs::create_directories(root / "trials");

  EnvelopeStudyReport report;
  report.trials = sampleEnvelopeTrials(parameters);
  report.results.resize(report.trials.size());
  for (const EnvelopeTrial& trial : report.trials) {
    const fs::path directory = root / "trials" / trialDirectoryName(trial.index);
    fs::create_directories(directory);
    const std::string yaml = trialScenarioYaml(trial, parameters);
    std::ofstream(directory / "scenario.yaml") << yaml;
  }

  const int jobs = parameters.jobs > 0 ? parameters.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<RunningTrial> running;
  std::size_t next = 0;
  int done = 0;
  int mounted = 0;
  const auto limit = std::chrono::duration<double>(parameters.trial_wall_limit_s);
  while (next < report.trials.size() || !running.empty()) {
    while (next < report.trials.size() && static_cast<int>(running.size()) < jobs) {
      const int index = report.trials[next].index;
      const fs::path directory = root / "trials" / trialDirectoryName(index);
      running.push_back({spawnTrial(executable, directory), index, SteadyClock::now(), false});
      ++next;
    }
    int status = 0;
    const pid_t finished = waitpid(-1, &status, WNOHANG);
    if (finished > 0) {
      const auto found = std::find_if(running.begin(), running.end(),
                                      [finished](const RunningTrial& trial) { return trial.pid == finished; });
      if (found == running.end()) continue;  // not one of ours
      const fs::path directory = root / "trials" / trialDirectoryName(found->index);
      EnvelopeTrialResult& result = report.results[static_cast<std::size_t>(found->index)];
      result = finishedTrial(directory, status, found->killed);
      noteReach(report.trials[static_cast<std::size_t>(found->index)], parameters, result);
      if (result.mounted()) ++mounted;
      ++done;
      running.erase(found);
      if (options.show_progress) {
        printProgress(done, static_cast<int>(report.trials.size()), mounted,
                      std::chrono::duration<double>(SteadyClock::now() - start).count());
      }
      continue;
    }
    for (RunningTrial& trial : running) {
      if (!trial.killed && SteadyClock::now() - trial.started > limit) {
        kill(trial.pid, SIGKILL);
        trial.killed = true;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (options.show_progress) std::fprintf(stderr, "\n");

  report.summary = summarizeEnvelope(report.results);
  report.wall_time_s = std::chrono::duration<double>(SteadyClock::now() - start).count();
  report.files = writeEnvelopeOutputs(options.output_directory, parameters, report, options.write_plots);
  return report;
}

}  // namespace bondline::runner
