#pragma once
// The end-to-end tests' side of `bondline serve`: the server as a child
// process on an ephemeral loopback port, an HTTP client for it, and the waits
// the tests need (a mission reaching a state, an event stream followed to
// its end). Every wait is bounded by wall time.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bondline/api/http_client.hpp"
#include "support/child_process.hpp"
#include "support/scratch_directory.hpp"

namespace bondline::testing {

double secondsSince(std::chrono::steady_clock::time_point start);
// Polls `done` every `period` until it holds or `timeout_s` passes; true when it held.
bool pollFor(const std::function<bool()>& done, double timeout_s,
             std::chrono::milliseconds period = std::chrono::milliseconds(20));

// A DDS domain id of this test process's own (100..229, see bus::DomainClaim),
// held until the process exits; the processes a test starts are handed it.
std::uint32_t claimTestDomain();

// The embedded bridge_mission scenario with a resin that cures in `cure_s`
// (the world's bond) -- so a mission with that cure forms its bond in CI
// time -- written to `path`. Returns `path`.
std::string writeShortCureScenario(const std::string& path, double cure_s);

// A POST /v1/missions body for the named site.
nlohmann::json missionRequest(const std::string& id, double cure_s, const std::string& site = "pier-wall");

struct StreamedEvent {
  std::uint64_t id = 0;
  std::string type;       // the SSE event name
  nlohmann::json data;    // the parsed data line: {"id", "mission_id", "type", "time_s", "data"}
};

class ServeProcess {
 public:
  static constexpr double kStartTimeout_s = 30.0;

  // Starts `bondline serve --listen 127.0.0.1:0 --journal JOURNAL <extra...>`,
  // waits for "bondline serve: listening on 127.0.0.1:PORT" and for
  // GET /v1/health to answer 200. ready() tells whether both happened;
  // failure() says what went wrong (with the server's stderr).
  ServeProcess(const std::string& journal, const std::vector<std::string>& extra_arguments);

  bool ready() const { return ready_; }
  std::string failure() const;
  std::uint16_t port() const { return port_; }
  BondlineProcess& process() { return *process_; }

  api::HttpClient client(std::chrono::milliseconds timeout = std::chrono::milliseconds(10'000)) const;
  api::ClientResponse get(const std::string& target) const;
  api::ClientResponse post(const std::string& target, const nlohmann::json& body) const;
  // The body of a 200 GET, or null.
  nlohmann::json getJson(const std::string& target) const;

  // Polls GET /v1/missions/{id} until `done(view)` holds; the last view seen
  // (null when the mission was never readable). `reached` tells whether it held.
  nlohmann::json waitForMission(const std::string& mission_id, const std::function<bool(const nlohmann::json&)>& done,
                                double timeout_s, bool* reached = nullptr) const;

  // Follows `target` (an SSE endpoint) from after `last_event_id` until
  // `stop(event)` returns true, the server ends the stream, or `timeout_s`
  // passes; every event received, in order.
  std::vector<StreamedEvent> follow(const std::string& target, std::optional<std::uint64_t> last_event_id,
                                    const std::function<bool(const StreamedEvent&)>& stop, double timeout_s,
                                    api::StreamOutcome* outcome = nullptr) const;

 private:
  std::unique_ptr<BondlineProcess> process_;
  std::uint16_t port_ = 0;
  bool ready_ = false;
  std::string failure_;
};

// The state and the phase names of a mission view, for messages.
// serve's /v1/health shows both vehicles of the two-process scenarios alive.
bool bothVehiclesAlive(const ServeProcess& serve);

std::string describeMission(const nlohmann::json& view);
bool isFinished(const nlohmann::json& view);

}  // namespace bondline::testing
