#pragma once
// What the envelope study writes: the trial table, success tables, heat
// maps, statistics, summary.json and the study's index.html.
#include <string>
#include <vector>

#include "bondline/runner/envelope_study.hpp"

namespace bondline::runner {

// Returns the names of the files written into `directory` (PNG files only
// when `write_plots` and gnuplot is installed).
std::vector<std::string> writeEnvelopeOutputs(const std::string& directory, const EnvelopeStudyParameters& parameters,
                                              const EnvelopeStudyReport& report, bool write_plots);

// summary.json's content.
std::string envelopeSummaryJson(const EnvelopeStudyParameters& parameters, const EnvelopeStudyReport& report);

}  // namespace bondline::runner
