#pragma once
// `bondline sim SCENARIO [--domain N] [--rtf X] [--dds-config FILE] [--duration S]`:
// the scenario's world and one agent per vehicle, and nothing else, on DDS
// domain N, so that `bondline serve --external-agents --domain N` in another
// process (or on another machine, with --dds-config) drives them. The
// scenario's missions are not run here: the serving orchestrator submits them.
//
// Once the fleet is built and on the bus, stdout gets exactly one line,
//   bondline sim: <n> vehicles on DDS domain <N>
// (flushed), which scripts and tests wait for. Runs until SIGINT or SIGTERM
// (exit 0, the agents' writers leave the bus cleanly) or until --duration
// seconds of simulation time have passed (exit 0). Bad flags or a bad
// scenario: exit 2 with the flag or field named.
#include <functional>
#include <memory>
#include <string>

#include "bondline/scenario/scenario_parameters.hpp"

namespace CLI {
class App;
}

namespace bondline::apps {

// A scenario argument (a file, or an embedded scenario's name) to its
// parameters; throws ConfigError naming what is wrong.
using ScenarioLoader = std::function<ScenarioParameters(const std::string&)>;

class SimCommand {
 public:
  // Adds the `sim` subcommand to `app`.
  SimCommand(CLI::App& app, ScenarioLoader loader);
  ~SimCommand();
  SimCommand(const SimCommand&) = delete;
  SimCommand& operator=(const SimCommand&) = delete;

  bool selected() const;  // after parsing: `sim` was given
  int run() const;

  struct State;

 private:
  std::unique_ptr<State> state_;
};

}  // namespace bondline::apps
