#pragma once
// A scenario run once per value of a swept parameter, with one figure of the
// force responses over all runs: beta of every contact task (the paper's
// Figure 9), or the stiffness of every bridge element (the controller is not
// told: the contact goals must hold across 1e2..1e5 N/m).
#include <string>
#include <vector>

#include "bondline/runner/scenario_run.hpp"

namespace bondline::runner {

struct SweepRun {
  double value = 0.0;
  RunReport report;
  std::string folder;  // <parameter>_<value>, relative to the sweep's run folder
};

struct SweepReport {
  std::string scenario;
  std::string parameter;  // "beta" or "stiffness"
  std::string outcome;    // "completed" when every run completed
  std::vector<SweepRun> runs;
  std::vector<std::string> files;
};

bool hasSweep(const ScenarioParameters& scenario);
// Each run writes into <output_directory>/<parameter>_<value>/ its files,
// run.json and index.html (runner/run_index.hpp).
SweepReport runSweep(const ScenarioParameters& scenario, const RunOptions& options);
std::string toJson(const SweepReport& report);

}  // namespace bondline::runner
