#pragma once
// What loading a scenario text reports: every problem, or "" when it loads.
#include <string>

#include "bondline/core/config_error.hpp"
#include "bondline/scenario/scenario_parameters.hpp"

namespace bondline::testing {

inline std::string scenarioErrorsOf(const std::string& text) {
  try {
    loadScenarioText(text, "test.yaml");
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

}  // namespace bondline::testing
