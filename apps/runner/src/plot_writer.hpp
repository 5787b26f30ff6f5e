#pragma once
// Plots of a run, drawn by gnuplot when it is installed (the CSV is always there).
#include <string>
#include <vector>

#include "bondline/core/scenario_parameters.hpp"

namespace bondline::runner {

bool gnuplotAvailable();
// Returns the names of the files written into `directory`.
std::vector<std::string> writeFlightPlots(const std::string& directory, const ScenarioParameters& scenario,
                                          const std::vector<std::string>& vehicle_ids);

}  // namespace bondline::runner
