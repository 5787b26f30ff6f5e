#pragma once
// Plots of a run, drawn by gnuplot when it is installed (the CSV is always there).
#include <optional>
#include <string>
#include <vector>

#include "bondline/core/scenario_parameters.hpp"

namespace bondline::runner {

bool gnuplotAvailable();
// Returns the names of the files written into `directory`.
std::vector<std::string> writeFlightPlots(const std::string& directory, const ScenarioParameters& scenario,
                                          const std::vector<std::string>& vehicle_ids);

// Force reference, the agent's filtered measurement and the true pressing force
// per world axis, with the contact instant marked (paper Figures 10-11).
std::vector<std::string> writeForcePlot(const std::string& directory, const std::string& title,
                                        const std::string& vehicle_id, std::optional<double> contact_time_s);

// One figure over several runs: the magnitude of the measured contact force
// against time since contact. `series` is a flat list of (telemetry file
// relative to directory, contact time, title) triples.
std::vector<std::string> writeSweepForcePlot(const std::string& directory, const std::string& title,
                                             const std::vector<std::string>& series);

// The pressing force through the cure of one mission (truth and the agent's
// filtered measurement) against the reference.
std::vector<std::string> writeCurePlot(const std::string& directory, const std::string& mission_id,
                                       const std::string& vehicle_id, double cure_start_s, double force_n);

}  // namespace bondline::runner
