#pragma once
// A Prometheus page read by the reference parser (tests/support/parse_metrics.py,
// prometheus_client's text_string_to_metric_families run by python3), so the
// tests check the page against a real parser rather than against our own
// idea of the format.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace bondline::testing {

struct ParsedMetrics {
  bool parsed = false;
  std::string error;      // the parser's message (or why python3 did not run)
  nlohmann::json families = nlohmann::json::array();  // [{"name", "type", "documentation", "samples"}]

  const nlohmann::json* family(const std::string& name) const;
  // The value of the one sample with this name and exactly these labels; nullopt when absent.
  std::optional<double> value(const std::string& sample_name, const nlohmann::json& labels = nlohmann::json::object()) const;
  // Every sample of that name (any labels).
  std::vector<nlohmann::json> samples(const std::string& sample_name) const;
};

ParsedMetrics parseMetricsPage(const std::string& page);

}  // namespace bondline::testing
