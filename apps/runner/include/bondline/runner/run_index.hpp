#pragma once
// The run folder's front page: `index.html` with the run's summary (outcome,
// missions, vehicles, contact and detection figures), its plots inline and a
// link to every file the run wrote, so that a run can be looked at in a
// browser without reading JSON. Self-contained: no script, no network.
#include <string>
#include <string_view>

#include "bondline/runner/scenario_run.hpp"
#include "bondline/runner/scenario_sweep.hpp"

namespace bondline::runner {

// Text made safe inside HTML elements and attribute values (& < > " ').
std::string htmlEscaped(std::string_view text);

// The page's HTML for `report` (its files are linked relative to the folder).
std::string runIndexHtml(const RunReport& report);

// Writes `directory`/index.html; returns its path, empty when it could not be written.
std::string writeRunIndex(const std::string& directory, const RunReport& report);

// A sweep's front page: one row per point (the swept value, outcome and the
// contact figures the study compares) linking that point's own index.html,
// run.json and telemetry; the sweep's plots inline; a link to every file.
std::string sweepIndexHtml(const SweepReport& sweep);
std::string writeSweepIndex(const std::string& directory, const SweepReport& sweep);

}  // namespace bondline::runner
