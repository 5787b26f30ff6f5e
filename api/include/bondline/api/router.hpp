#pragma once
// The HTTP API's routes over plain request and response values: method and path
// matching, auth, content type, JSON parsing, validation, and the mapping of
// service replies to status codes. The Beast server (http_server.hpp) only
// moves bytes; everything a client can get wrong is decided here, which is
// also where it is unit-tested.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bondline/api/mission_service.hpp"

namespace bondline::api {

struct HttpRequest {
  std::string method;  // "GET", "POST", ...
  std::string target;  // path and query, e.g. "/v1/missions?state=queued"
  std::string content_type;
  std::string authorization;
  std::optional<std::string> last_event_id;
  std::string body;
  std::string if_none_match = {};  // the dashboard's files answer 304 when it names their ETag
};

// An event stream the server keeps open: SSE from `after_id`, of one mission
// or (mission_id empty) of all.
struct EventStreamRequest {
  std::string mission_id;
  std::uint64_t after_id = 0;
};

struct HttpResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
  std::optional<EventStreamRequest> stream;  // set: answer with an SSE stream instead of `body`
};

// One answered request, as the metrics count it: the route is the template
// that matched ("/v1/missions/{id}"), never the raw path, so the label's
// values stay few; "other" when nothing matched. `seconds` is the router's
// time on it (an event stream: until the stream is set up).
struct RequestRecord {
  std::string method;  // GET, POST, ... or "other"
  std::string route;
  int status = 0;
  double seconds = 0.0;
};

// The route template of a request target, as RequestRecord names it.
std::string routeTemplate(const std::string& target);

struct RouterOptions {
  // When set, POST endpoints need "Authorization: Bearer <token>".
  std::string bearer_token;
  // The OpenAPI document served at GET /v1/openapi.json.
  std::string openapi_document;
  // GET /metrics: the Prometheus page (text format 0.0.4); unset: 404.
  std::function<std::string()> metrics_page;
  // Called once for every request the router answers (metrics, logs).
  std::function<void(const RequestRecord&)> on_request;
};

class Router {
 public:
  Router(MissionService& service, RouterOptions options);
  // Never throws: a failure inside the service is a 500 with a JSON body.
  HttpResponse handle(const HttpRequest& request) const;

 private:
  HttpResponse dispatch(const HttpRequest& request) const;

  MissionService& service_;
  RouterOptions options_;
};

// {"error": code, "message": message, "fields": [{"field", "reason"}]} with the
// status; used for the errors the server answers itself (413, 431, ...).
HttpResponse errorResponse(int status, const std::string& code, const std::string& message,
                           const std::vector<FieldIssue>& fields = {});

// "text/event-stream" framing of one event: id, event type, JSON data.
std::string serverSentEvent(const MissionEvent& event);

}  // namespace bondline::api
