#pragma once
// What the HTTP API needs from whoever runs the missions. The routes (router.hpp)
// translate HTTP to these calls and the replies back to HTTP; nothing here knows
// about sockets. Two implementations: OrchestratorMissionService (the real
// orchestrator and journal) and, in the tests, an in-memory fake.
//
// Every call may come from any HTTP thread at any time: implementations are
// thread-safe. Replies carry JSON bodies in the shapes of docs/API.md
// (mission_view.hpp builds them), so both implementations look the same to a
// client.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bondline/behaviors/mission_command.hpp"
#include "bondline/core/field_issue.hpp"

namespace bondline::api {

enum class ServiceStatus {
  ok,           // 200
  created,      // 201
  invalid,      // 400: `errors` lists each offending field
  not_found,    // 404
  conflict,     // 409: an illegal transition or a duplicate id; `message` says why
  unavailable,  // 503: e.g. the journal cannot be written; nothing was done
};

struct ServiceReply {
  ServiceStatus status = ServiceStatus::ok;
  nlohmann::json body = nlohmann::json::object();
  std::vector<FieldIssue> errors;
  std::string message;
  // When set, the body already serialised (an implementation's cache of a
  // view); `body` is then not used.
  std::string body_text;

  static ServiceReply success(nlohmann::json body, ServiceStatus status = ServiceStatus::ok) {
    ServiceReply reply;
    reply.status = status;
    reply.body = std::move(body);
    return reply;
  }
  // The body whichever way it is held.
  nlohmann::json bodyJson() const { return body_text.empty() ? body : nlohmann::json::parse(body_text); }

  static ServiceReply serialized(std::string text) {
    ServiceReply reply;
    reply.body_text = std::move(text);
    return reply;
  }
  static ServiceReply failure(ServiceStatus status, std::string message,
                              std::vector<FieldIssue> errors = {}) {
    ServiceReply reply;
    reply.status = status;
    reply.message = std::move(message);
    reply.errors = std::move(errors);
    return reply;
  }
};

// One entry of the event stream. Ids are strictly increasing across the whole
// service and never reused (they continue across a restart on the same journal).
struct MissionEvent {
  std::uint64_t id = 0;
  std::string mission_id;  // empty for service-wide events
  std::string type;        // "mission.submitted", "mission.state", "mission.progress", ...
  double time_s = 0.0;     // mission time
  nlohmann::json data = nlohmann::json::object();
};

struct EventPage {
  bool found = true;  // false: no such mission
  std::vector<MissionEvent> events;  // id > after_id, oldest first
  // For one mission's stream: the mission has ended and `events` reaches its
  // last event; the stream can close.
  bool complete = false;
};

class MissionService {
 public:
  virtual ~MissionService() = default;

  // POST /v1/missions: the request body as parsed JSON. created + the mission
  // view; invalid + field errors (nothing changed); conflict for a duplicate id.
  virtual ServiceReply submit(const nlohmann::json& request) = 0;
  // GET /v1/missions[?state=]: {"missions": [summary...]} in submission order.
  // `state_filter` empty = all; see isKnownStateFilter() for the accepted values.
  virtual ServiceReply list(const std::string& state_filter) = 0;
  // GET /v1/missions/{id}: the mission view.
  virtual ServiceReply get(const std::string& mission_id) = 0;
  // POST /v1/missions/{id}/pause|resume|abort: ok + the mission view after the
  // command; conflict (409) when the state machine refuses it.
  virtual ServiceReply command(const std::string& mission_id, const behaviors::MissionCommand& command) = 0;
  // POST /v1/missions/{id}/requeue: created + the new mission's view (the
  // interrupted mission's spec queued again, `new_id` or a name the service
  // gives); conflict for a mission that is not interrupted; invalid when the
  // spec no longer fits (the fleet, the world) or `new_id` is not a valid id.
  virtual ServiceReply requeue(const std::string& /*mission_id*/, const std::string& /*new_id*/) {
    return ServiceReply::failure(ServiceStatus::conflict, "this service does not re-queue missions");
  }
  // Events after `after_id`, at most `limit`; `mission_id` empty = every mission.
  virtual EventPage events(const std::string& mission_id, std::uint64_t after_id, std::size_t limit) = 0;
  // GET /v1/fleet: {"vehicles": [...]}; GET /v1/fleet/{vehicle}; GET /v1/health.
  virtual ServiceReply fleet() = 0;
  virtual ServiceReply vehicle(const std::string& vehicle_id) = 0;
  virtual ServiceReply health() = 0;
  // GET /v1/sensors: the sensor catalog a mission's "sensor" names from
  // (world_view.hpp); not_found from a service that has none.
  virtual ServiceReply sensors() {
    return ServiceReply::failure(ServiceStatus::not_found, "this service has no sensor catalog");
  }
  // GET /v1/world: the static scene (world_view.hpp); not_found from a service that describes none.
  virtual ServiceReply world() {
    return ServiceReply::failure(ServiceStatus::not_found, "this service describes no world");
  }
};

}  // namespace bondline::api
