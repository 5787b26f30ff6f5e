#pragma once
// A scenario run once per value of a swept parameter (today: beta of every
// contact task, as the paper's Figure 9), with one figure over all runs.
#include <string>
#include <vector>

#include "bondline/runner/scenario_run.hpp"

namespace bondline::runner {

struct SweepRun {
  double value = 0.0;
  RunReport report;
};

struct SweepReport {
  std::string scenario;
  std::string parameter;  // "beta"
  std::string outcome;    // "completed" when every run completed
  std::vector<SweepRun> runs;
  std::vector<std::string> files;
};

bool hasSweep(const ScenarioParameters& scenario);
// Each run writes into <output_directory>/beta_<value>/.
SweepReport runBetaSweep(const ScenarioParameters& scenario, const RunOptions& options);
std::string toJson(const SweepReport& report);

}  // namespace bondline::runner
