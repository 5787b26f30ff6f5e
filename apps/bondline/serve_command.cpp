#include "serve_command.hpp"

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "bondline/service/serve.hpp"

namespace bondline::apps {
namespace {

constexpr int kExitBadInput = 2;
// A submission's thread waits (asleep) for the journal's group commit; one
// fsync serves every submission waiting at the time, so the threads are what
// lets a batch grow: with 2, at most 2 submissions could share an fsync.
constexpr int kHttpThreads = 16;

std::string environment(const char* name) {
  const char* value = std::getenv(name);
  return value ? std::string(value) : std::string();
}

// Numbers are read here rather than by CLI11 so that every bad value is exit 2
// with the flag named, like the rest of serve's input.
bool parseNumber(const std::string& flag, const std::string& text, double& value) {
  char* end = nullptr;
  errno = 0;
  value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno != 0 || !std::isfinite(value)) {
    std::cerr << "error: " << flag << " '" << text << "': not a finite number; nothing was started\n";
    return false;
  }
  return true;
}

}  // namespace

struct ServeCommand::State {
  CLI::App* command = nullptr;
  ScenarioLoader load_scenario;
  std::string listen = "127.0.0.1:8080";
  std::string scenario = "bridge_mission";
  std::string rtf;
  std::string journal = service::kDefaultJournalPath;
  std::string token = environment("BONDLINE_TOKEN");
  bool external_agents = false;
  std::string domain;
  std::string dds_config;
  bool quiet = false;

  int run() const;
  int bad(const std::string& message) const {
    std::cerr << "error: " << message << "; nothing was started\n";
    return kExitBadInput;
  }
};

ServeCommand::ServeCommand(CLI::App& app, ScenarioLoader load_scenario) : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.load_scenario = std::move(load_scenario);
  s.command = app.add_subcommand(
      "serve", "The mission service: orchestrator, journal and HTTP API over an embedded or external fleet");
  s.command->add_option("--listen", s.listen,
                        "Address and port to listen on (default 127.0.0.1:8080; port 0 picks a free one)")
      ->type_name("ADDRESS:PORT");
  s.command->add_option("--scenario", s.scenario,
                        "Scenario YAML file or embedded name: its world and agents (embedded), its vehicles and "
                        "named sites (default bridge_mission; its missions section is not submitted)")
      ->type_name("FILE|NAME");
  s.command->add_option("--rtf", s.rtf,
                        "Embedded world: real-time factor, 1 = wall time (default), 0 = as fast as possible")
      ->type_name("X");
  s.command->add_option("--journal", s.journal,
                        "SQLite journal of missions and events, created when absent; a restart on it continues "
                        "(default ./" + std::string(service::kDefaultJournalPath) + ")")
      ->type_name("PATH");
  s.command->add_option("--token", s.token,
                        "Bearer token required by the mutating endpoints (default $BONDLINE_TOKEN; empty: none)")
      ->type_name("T");
  s.command->add_flag("--external-agents", s.external_agents,
                      "No world here: drive the agents of `bondline sim` found over DDS on --domain");
  s.command->add_option("--domain", s.domain,
                        "DDS domain id 0..232 (required with --external-agents; embedded: a private free id)")
      ->type_name("N");
  s.command->add_option("--dds-config", s.dds_config,
                        "Cyclone DDS configuration file for several machines (default: loopback only, see docs/DDS.md)")
      ->type_name("FILE");
  s.command->add_flag("--quiet", s.quiet, "No progress line on stderr");
  s.command->footer(
      "Once it accepts connections it prints `bondline serve: listening on ADDRESS:PORT` on stdout;\n"
      "GET /v1/health answers 200 once the fleet is connected. SIGINT or SIGTERM stop it (exit 0).\n"
      "Drive it with `bondline mission submit|get|list|pause|resume|abort|watch` (docs/API.md).");
}

ServeCommand::~ServeCommand() = default;

bool ServeCommand::selected() const { return state_->command->parsed(); }
int ServeCommand::run() const { return state_->run(); }

int ServeCommand::State::run() const {
  api::ServerOptions server;
  server.bearer_token = token;
  server.threads = kHttpThreads;
  if (const auto listened = api::parseListenAddress(listen, server); !listened) return bad(listened.message());

  service::ServeOptions options;
  options.external_agents = external_agents;
  options.journal_path = journal;
  options.dds_config_path = dds_config;
  options.show_progress = !quiet;
  if (journal.empty()) return bad("--journal: must name a file");
  if (!rtf.empty()) {
    if (external_agents) {
      return bad("--rtf: only for the embedded world; with --external-agents the pace is `bondline sim --rtf`'s");
    }
    if (!parseNumber("--rtf", rtf, options.real_time_factor)) return kExitBadInput;
    if (options.real_time_factor < 0.0) return bad("--rtf '" + rtf + "': must be >= 0");
  }
  if (!domain.empty()) {
    if (domain.find_first_not_of("0123456789") != std::string::npos || domain.size() > 3 || std::stoul(domain) > 232) {
      return bad("--domain '" + domain + "': must be a DDS domain id within [0, 232]");
    }
    options.domain_id = static_cast<std::uint32_t>(std::stoul(domain));
  } else if (external_agents) {
    return bad("--domain: required with --external-agents (the domain `bondline sim --domain N` runs on)");
  }
  options.scenario = load_scenario(scenario);  // ConfigError: reported by main, exit 2
  if (options.scenario.vehicles.empty()) return bad("--scenario " + scenario + ": the scenario has no vehicle");
  return service::runServe(options, server);
}

}  // namespace bondline::apps
