#pragma once
// The HTTP API's routes over plain request and response values: method and path
// matching, auth, content type, JSON parsing, validation, and the mapping of
// service replies to status codes. The Beast server (http_server.hpp) only
// moves bytes; everything a client can get wrong is decided here, which is
// also where it is unit-tested.
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bondline/api/mission_service.hpp"
#include "bondline/api/stream_tickets.hpp"

namespace bondline::api {

struct HttpRequest {
  std::string method;  // "GET", "HEAD" (answered as GET, the server sends no body), "POST", ...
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

struct RouterOptions {
  // When set, POST endpoints need "Authorization: Bearer <token>" (the scheme
  // in any case, RFC 9110 section 11.1).
  std::string bearer_token;
  // The OpenAPI document served at GET /v1/openapi.json.
  std::string openapi_document;
  // GET /metrics: the Prometheus page (text format 0.0.4); unset: 404.
  std::function<std::string()> metrics_page;
  // Called once for every request the router answers (metrics, logs), also
  // for a refusal answered before the body was read (refuseBeforeBody).
  std::function<void(const RequestRecord&)> on_request;
  // With a token set: the reads need it too (all but GET /v1/health and the
  // dashboard's files, which a browser loads before it is given the token).
  bool protect_reads = false;
  // How long a stream ticket (POST /v1/stream-tickets) stays valid.
  double stream_ticket_s = 30.0;
};

// Who may call a route: anyone (open), whoever may read (the token holder when
// reads are protected), or the token holder whenever a token is set (write).
enum class RouteAccess { open, read, write };
enum class RouteBody { none, optional, required };  // a JSON object body

// What a route's handler gets once the checks common to all routes passed.
struct RouteCall {
  const HttpRequest& request;
  const std::vector<std::string>& path;             // percent-decoded segments
  const std::map<std::string, std::string>& query;  // only the route's known keys
  const nlohmann::json& body;                       // null when there was none
};

// One route: a method ("GET" also answers HEAD, "POST"), a path pattern (a
// segment in braces, "{id}", matches any one non-empty segment; "/" is the
// pattern {""}) and what it takes. The pattern joined ("/v1/missions/{id}")
// is the route's template, the name the metrics count it under. The router
// checks, in this order, the path, the method (405 with Allow), the access
// (401), the query (400), the body (400, 415) and then calls the handler.
struct Route {
  std::string method;
  std::vector<std::string> pattern;
  RouteAccess access = RouteAccess::read;
  std::vector<std::string> query_keys;
  RouteBody body = RouteBody::none;
  std::function<HttpResponse(const RouteCall&)> handler;
  // An event stream: a valid stream ticket (?ticket=) stands in for the token.
  bool accepts_ticket = false;
};

class Router {
 public:
  Router(MissionService& service, RouterOptions options);
  Router(const Router&) = delete;  // the routes' handlers hold `this`
  Router& operator=(const Router&) = delete;

  // Never throws: a failure inside the service is a 500 with a JSON body.
  HttpResponse handle(const HttpRequest& request) const;
  // For a request whose body has not been read yet (its header only): the
  // refusal it will get whatever the body (404, 405, 401, 400 for the query,
  // 415), so the server can answer it without reading (or asking for, with
  // "Expect: 100-continue") the body. Nothing when the body decides.
  std::optional<HttpResponse> refuseBeforeBody(const HttpRequest& header) const;
  // Whether the request carries the configured bearer token (false when none is set).
  bool authorized(const HttpRequest& request) const;

  // More routes (e.g. a service's own pages); matched after the API's.
  void add(Route route);
  // The template of the route a target's path names, as RequestRecord names
  // it ("/v1/missions/{id}"); "other" when no route has that path.
  std::string routeTemplate(const std::string& target) const;

 private:
  struct Match;
  Match match(const HttpRequest& request) const;
  std::optional<HttpResponse> refused(const HttpRequest& request, const Match& match, bool body_read) const;
  // Hands one answered request to options_.on_request (when set).
  void record(const HttpRequest& request, const std::string& route_template, const HttpResponse& response,
              std::chrono::steady_clock::time_point start) const;
  void addApiRoutes();
  void addPageRoutes();
  HttpResponse eventStream(const RouteCall& call, bool one_mission) const;
  HttpResponse missionCommand(const RouteCall& call, behaviors::MissionCommandKind kind) const;

  MissionService& service_;
  RouterOptions options_;
  std::vector<Route> routes_;
  mutable StreamTicketBook tickets_;
};

// {"error": code, "message": message, "fields": [{"field", "reason"}]} with the
// status; used for the errors the server answers itself (413, 431, ...).
HttpResponse errorResponse(int status, const std::string& code, const std::string& message,
                           const std::vector<FieldIssue>& fields = {});

// "text/event-stream" framing of one event: id, event type, JSON data.
std::string serverSentEvent(const MissionEvent& event);

}  // namespace bondline::api
