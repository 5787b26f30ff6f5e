#pragma once
// Plots of a run, drawn by gnuplot when it is installed (the CSV is always there).
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "bondline/scenario/scenario_parameters.hpp"

namespace bondline::runner {

bool gnuplotAvailable();
// The lines every plot script starts with: how to re-run it, CSV input, a PNG
// of width x height pixels.
void writeScriptPreamble(std::ostream& script, const std::string& script_name, const std::string& image_name,
                         int width, int height);
// Lists the script in `written`, runs it in `directory` when gnuplot is
// installed (its messages go to gnuplot.log) and lists the image if it drew.
void drawScript(const std::string& directory, const std::string& script_name, const std::string& image_name,
                std::vector<std::string>& written);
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

// One point per run of a stiffness sweep: the wall's stiffness, what the
// contact really did, and the agent's measurement with its interval.
struct StiffnessPoint {
  double true_n_per_m = 0.0;
  double effective_n_per_m = 0.0;
  double estimate_n_per_m = 0.0;
  double lower_n_per_m = 0.0;
  double upper_n_per_m = 0.0;  // infinite when only the lower bound is known
  bool resolved = false;
};
// Writes sweep_stiffness.csv, sweep_stiffness.gp and, with gnuplot,
// sweep_stiffness.png (log-log, measured against true); returns what it wrote.
std::vector<std::string> writeSweepStiffnessPlot(const std::string& directory, const std::string& title,
                                                 const std::vector<StiffnessPoint>& points);

// The pressing force through the cure of one mission (truth and the agent's
// filtered measurement) against the reference.
std::vector<std::string> writeCurePlot(const std::string& directory, const std::string& mission_id,
                                       const std::string& vehicle_id, double cure_start_s, double force_n);

}  // namespace bondline::runner
