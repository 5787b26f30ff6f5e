#pragma once
// `bondline serve`: the mission service (orchestrator, journal, HTTP API) over
// an embedded simulated fleet or, with --external-agents, agents found over
// DDS. Exit codes: 0 stopped cleanly (SIGINT, SIGTERM), 1 it failed while
// running (or the fleet never connected), 2 bad input: a flag, the scenario, the
// journal file or the DDS configuration (nothing was started).
#include <functional>
#include <memory>
#include <string>

#include "bondline/scenario/scenario_parameters.hpp"

namespace CLI {
class App;
}

namespace bondline::apps {

class ServeCommand {
 public:
  using ScenarioLoader = std::function<ScenarioParameters(const std::string& file_or_embedded_name)>;
  // Adds `serve` to `app`; `load_scenario` reads --scenario (throws ConfigError).
  ServeCommand(CLI::App& app, ScenarioLoader load_scenario);
  ~ServeCommand();
  ServeCommand(const ServeCommand&) = delete;
  ServeCommand& operator=(const ServeCommand&) = delete;

  bool selected() const;  // after parsing: `serve` was given
  int run() const;

  struct State;

 private:
  std::unique_ptr<State> state_;
};

}  // namespace bondline::apps
