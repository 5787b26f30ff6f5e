#include "support/metrics_parser.hpp"

#include <fstream>
#include <iterator>

#include "support/child_process.hpp"
#include "support/scratch_directory.hpp"

namespace bondline::testing {

using nlohmann::json;

const json* ParsedMetrics::family(const std::string& name) const {
  for (const json& entry : families) {
    if (entry.value("name", "") == name) return &entry;
  }
  return nullptr;
}

std::vector<json> ParsedMetrics::samples(const std::string& sample_name) const {
  std::vector<json> found;
  for (const json& entry : families) {
    for (const json& sample : entry["samples"]) {
      if (sample.value("name", "") == sample_name) found.push_back(sample);
    }
  }
  return found;
}

std::optional<double> ParsedMetrics::value(const std::string& sample_name, const json& labels) const {
  for (const json& sample : samples(sample_name)) {
    if (sample["labels"] != labels) continue;
    if (!sample["value"].is_number()) return std::nullopt;
    return sample["value"].get<double>();
  }
  return std::nullopt;
}

ParsedMetrics parseMetricsPage(const std::string& page) {
  ParsedMetrics parsed;
  const ScratchDirectory directory("metrics-page");
  const std::string path = directory.path("metrics.txt");
  std::ofstream(path, std::ios::binary) << page;
  const std::string errors_path = directory.path("parser-stderr.txt");
  const CommandResult run = runCommand(
      "exec " BONDLINE_SYSTEM_PYTHON3 " " BONDLINE_SOURCE_DIR "/tests/support/parse_metrics.py " + path + " 2>" + errors_path,
      /*with_stderr=*/false, 60.0);
  if (run.exit_code != 0) {
    std::ifstream errors(errors_path);
    const std::string text((std::istreambuf_iterator<char>(errors)), std::istreambuf_iterator<char>());
    parsed.error = BONDLINE_SYSTEM_PYTHON3 " parse_metrics.py exited " + std::to_string(run.exit_code) + ": " + text;
    return parsed;
  }
  const json document = json::parse(run.output, nullptr, false);
  if (document.is_discarded() || !document.contains("families")) {
    parsed.error = "parse_metrics.py printed no JSON: " + run.output.substr(0, 500);
    return parsed;
  }
  parsed.parsed = true;
  parsed.families = document["families"];
  return parsed;
}

}  // namespace bondline::testing
