#include "serve_command.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <tuple>
#include <vector>

#include "bondline/api/request_framing.hpp"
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

// A whole number of at least 1 (a count).
bool parseCount(const std::string& flag, const std::string& text, std::size_t& value) {
  if (text.empty() || text.size() > 9 || text.find_first_not_of("0123456789") != std::string::npos ||
      std::stoul(text) < 1) {
    std::cerr << "error: " << flag << " '" << text << "': must be a whole number >= 1; nothing was started\n";
    return false;
  }
  value = std::stoul(text);
  return true;
}

// Seconds > 0, kept as milliseconds (at least 1).
bool parseSeconds(const std::string& flag, const std::string& text, std::chrono::milliseconds& value) {
  double seconds = 0.0;
  if (!parseNumber(flag, text, seconds)) return false;
  if (!(seconds > 0.0) || seconds > 1e6) {
    std::cerr << "error: " << flag << " '" << text << "': must be within (0, 1000000] s; nothing was started\n";
    return false;
  }
  value = std::chrono::milliseconds(std::max<long long>(1, std::llround(seconds * 1000.0)));
  return true;
}

}  // namespace

// The HTTP server's limits as flags, each given as text so that a bad value is
// refused with the flag named (exit 2). Empty: the ServerOptions default.
struct ServerLimitFlags {
  std::string max_connections, max_connections_per_client, reserved_connections, max_streams, max_streams_per_client;
  std::string read_timeout, idle_timeout, write_timeout, heartbeat, max_stream_duration;

  void add(CLI::App& command) {
    const api::ServerOptions d;
    const auto seconds = [](std::chrono::milliseconds value) {
      std::ostringstream text;
      text << static_cast<double>(value.count()) / 1000.0;
      return text.str();
    };
    command.add_option("--max-connections", max_connections,
                       "Connections served at once (default " + std::to_string(d.max_connections) + ")")
        ->type_name("N");
    command.add_option("--max-connections-per-client", max_connections_per_client,
                       "Of those, connections one source address may hold (default " +
                           std::to_string(d.max_connections_per_client) + ")")
        ->type_name("N");
    command.add_option("--reserved-connections", reserved_connections,
                       "Connections beyond both caps for GET /v1/health and the token holder only (default " +
                           std::to_string(d.reserved_connections) + ")")
        ->type_name("N");
    command.add_option("--max-streams", max_streams,
                       "Event streams open at once (default " + std::to_string(d.max_streams) + ")")
        ->type_name("N");
    command.add_option("--max-streams-per-client", max_streams_per_client,
                       "Event streams one source address may hold; 429 beyond (default " +
                           std::to_string(d.max_streams_per_client) + ")")
        ->type_name("N");
    command.add_option("--read-timeout", read_timeout,
                       "Seconds a request (and a new connection's first one) may take to arrive (default " +
                           seconds(d.read_timeout) + ")")
        ->type_name("S");
    command.add_option("--idle-timeout", idle_timeout,
                       "Seconds a kept-alive connection may wait for its next request (default " +
                           seconds(d.idle_timeout) + ")")
        ->type_name("S");
    command.add_option("--write-timeout", write_timeout,
                       "Seconds a reader (an event stream's too) may take to accept bytes before it is dropped "
                       "(default " + seconds(d.write_timeout) + ")")
        ->type_name("S");
    command.add_option("--heartbeat", heartbeat,
                       "Seconds without an event after which a stream sends a keep-alive comment (default " +
                           seconds(d.heartbeat_interval) + ")")
        ->type_name("S");
    command.add_option("--max-stream-duration", max_stream_duration,
                       "Seconds after which an event stream is closed; clients resume with Last-Event-ID (default " +
                           seconds(d.max_stream_duration) + ")")
        ->type_name("S");
  }

  bool apply(api::ServerOptions& server) const {
    for (const auto& [flag, text, value] :
         {std::tuple{"--max-connections", &max_connections, &server.max_connections},
          {"--max-connections-per-client", &max_connections_per_client, &server.max_connections_per_client},
          {"--max-streams", &max_streams, &server.max_streams},
          {"--max-streams-per-client", &max_streams_per_client, &server.max_streams_per_client}}) {
      if (!text->empty() && !parseCount(flag, *text, *value)) return false;
    }
    if (!reserved_connections.empty()) {
      // 0 is a choice here: no reserve.
      if (reserved_connections == "0") {
        server.reserved_connections = 0;
      } else if (!parseCount("--reserved-connections", reserved_connections, server.reserved_connections)) {
        return false;
      }
    }
    for (const auto& [flag, text, value] : {std::tuple{"--read-timeout", &read_timeout, &server.read_timeout},
                                            {"--idle-timeout", &idle_timeout, &server.idle_timeout},
                                            {"--write-timeout", &write_timeout, &server.write_timeout},
                                            {"--heartbeat", &heartbeat, &server.heartbeat_interval},
                                            {"--max-stream-duration", &max_stream_duration, &server.max_stream_duration}}) {
      if (!text->empty() && !parseSeconds(flag, *text, *value)) return false;
    }
    return true;
  }
};

struct ServeCommand::State {
  CLI::App* command = nullptr;
  ScenarioLoader load_scenario;
  std::string listen = "127.0.0.1:8080";
  std::string scenario = "bridge_mission";
  std::string rtf;
  std::string journal = service::kDefaultJournalPath;
  std::string token = environment("BONDLINE_TOKEN");
  bool protect_reads = false;
  std::vector<std::string> allowed_hosts;
  ServerLimitFlags limits;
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
  s.command->add_flag("--protect-reads", s.protect_reads,
                      "With --token: every GET (/metrics too) but /v1/health and the dashboard's files "
                      "needs the token too");
  s.command->add_option("--allowed-host", s.allowed_hosts,
                        "Host name the API answers to (repeatable; others get 421, against DNS rebinding; "
                        "default: the --listen address, localhost, 127.0.0.1, ::1; '*': any)")
      ->type_name("NAME");
  s.limits.add(*s.command);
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
  if (protect_reads && token.empty()) return bad("--protect-reads: needs a token (--token or $BONDLINE_TOKEN)");
  server.protect_reads = protect_reads;
  for (const std::string& host : allowed_hosts) {
    if (host.empty() || host.find_first_of(" \t\r\n/[]") != std::string::npos) {
      return bad("--allowed-host '" + host + "': must be a host name or address without port or brackets");
    }
  }
  server.allowed_hosts = allowed_hosts;
  if (!allowed_hosts.empty()) {
    // The defaults stay: the service's own loopback clients must still reach it.
    for (const std::string& host : api::defaultAllowedHosts(server.address)) server.allowed_hosts.push_back(host);
  }
  if (!limits.apply(server)) return kExitBadInput;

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
