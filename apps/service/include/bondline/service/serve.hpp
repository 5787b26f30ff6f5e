#pragma once
// `bondline serve`: the orchestrator, its journal and the HTTP mission API in
// one process, over a fleet that is either
//  - embedded (default): the scenario's world and one skill agent per vehicle
//    in this process (runner::SimulatedFleet) on a private loopback DDS domain
//    (or --domain), stepped on a thread of its own at a real-time factor; or
//  - external (--external-agents): agents found over DDS on --domain, run by
//    `bondline sim` in another process (or on other machines, --dds-config).
// Mission time is the agents' clock (the simulation's), offset so that it
// continues from the journal's last mission time after a restart.
//
// Restart on the same journal: missions that never left the queue are queued
// again; started ones are re-attached when their agents still run the goals
// the journal last sent them (external agents that kept running), otherwise
// marked `interrupted` (an embedded world always starts afresh).
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bondline/api/http_server.hpp"
#include "bondline/api/mission_request.hpp"
#include "bondline/api/mission_service.hpp"
#include "bondline/api/world_view.hpp"
#include "bondline/scenario/scenario_parameters.hpp"

namespace bondline::service {

inline constexpr const char* kDefaultJournalPath = "bondline-journal.sqlite";

struct ServeOptions {
  ScenarioParameters scenario;
  double real_time_factor = 1.0;  // embedded: 1 = wall time, 0 = as fast as possible
  std::string journal_path = kDefaultJournalPath;
  bool external_agents = false;
  std::optional<std::uint32_t> domain_id;  // required with external_agents; embedded: a private id when empty
  std::string dds_config_path;             // empty: the pinned loopback configuration
  bool show_progress = false;              // a status line on stderr when it is a terminal
  double discovery_timeout_s = 10.0;       // wall time: embedded agents must match within it
  double reattach_wait_s = 5.0;            // wall time: external agents of in-flight missions must report within it
};

// The named sites of a scenario, as the mission API resolves them.
SiteCatalog siteCatalog(const ScenarioParameters& scenario);
// What the mission API fills in for a request over this scenario: its sites,
// and the vehicles a request gets when it names none (the scenario's one
// sprayer and one manipulator; none of a type that has two).
api::MissionRequestContext missionRequests(const ScenarioParameters& scenario);
// What GET /v1/world shows of a scenario: its bridge, sites, resin and vehicles.
api::WorldDescription worldDescription(const ScenarioParameters& scenario);

// What a start found in the journal and did with it.
struct StartupSummary {
  std::size_t journaled_missions = 0;
  std::uint64_t last_event_id = 0;
  double mission_time_s = 0.0;  // where mission time starts
  std::vector<std::string> reattached;
  std::vector<std::string> interrupted;
  std::vector<std::string> requeued;
  std::vector<std::string> warnings;
  std::uint32_t domain_id = 0;
  std::size_t vehicles = 0;  // embedded: the world's; external: the scenario's
};

class ServeSession {
 public:
  struct Start;
  // Opens the journal, joins the bus (and builds the world), reconciles the
  // journal and starts the run loop. `cancelled` (checked while waiting for
  // discovery) stops a start early.
  static Start start(const ServeOptions& options, const std::function<bool()>& cancelled = {});
  ~ServeSession();  // stop()
  ServeSession(const ServeSession&) = delete;
  ServeSession& operator=(const ServeSession&) = delete;

  // What the HTTP server serves: 503 on health and submit until the fleet is connected.
  api::MissionService& service();
  bool fleetConnected() const;
  // False once the run loop stopped on an error (see failure()).
  bool running() const;
  std::string failure() const;
  double missionTime() const;
  const StartupSummary& startup() const;
  // GET /metrics (text format 0.0.4), the router's hook that counts requests
  // and the server's that counts its own refusals: for
  // api::ServerOptions::metrics_page, on_request and on_refusal.
  std::string metricsPage() const;
  void onRequest(const api::RequestRecord& record);
  void onRefusal(const std::string& reason, int status);
  // Stops the run loop and joins it. Idempotent.
  void stop();

  struct Implementation;

 private:
  explicit ServeSession(std::unique_ptr<Implementation> implementation);
  std::unique_ptr<Implementation> implementation_;
};

struct ServeSession::Start {
  std::unique_ptr<ServeSession> session;
  std::string error;  // why it did not start
  int exit_code = 0;  // 2: bad input (journal, DDS configuration, domain); 1: the fleet did not connect
};

// The whole command: starts, prints `bondline serve: listening on ADDRESS:PORT`
// on stdout once connections are accepted, serves until SIGINT/SIGTERM, stops.
// Returns the exit code (0 after a clean stop).
int runServe(const ServeOptions& options, const api::ServerOptions& server);

}  // namespace bondline::service
