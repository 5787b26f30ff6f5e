#pragma once
// The HTTP API's routes over plain request and response values: method and path
// matching, auth, content type, JSON parsing, validation, and the mapping of
// service replies to status codes. The Beast server (http_server.hpp) only
// moves bytes; everything a client can get wrong is decided here, which is
// also where it is unit-tested.
#include <cstdint>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bondline/api/mission_service.hpp"

namespace bondline::api {

struct HttpRequest {
  std::string method;  // "GET", "HEAD" (answered as GET, the server sends no body), "POST", ...
  std::string target;  // path and query, e.g. "/v1/missions?state=queued"
  std::string content_type;
  std::string authorization;
  std::optional<std::string> last_event_id;
  std::string body;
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

struct RouterOptions {
  // When set, POST endpoints need "Authorization: Bearer <token>" (the scheme
  // in any case, RFC 9110 section 11.1).
  std::string bearer_token;
  // The OpenAPI document served at GET /v1/openapi.json.
  std::string openapi_document;
  // With a token set: the reads need it too (all but GET /v1/health).
  bool protect_reads = false;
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

// One route: a method ("GET" also answers HEAD, "POST"), a path pattern
// ("*" = one non-empty segment) and what it takes. The router checks, in this
// order, the path, the method (405 with Allow), the access (401), the query
// (400), the body (400, 415) and then calls the handler.
struct Route {
  std::string method;
  std::vector<std::string> pattern;
  RouteAccess access = RouteAccess::read;
  std::vector<std::string> query_keys;
  RouteBody body = RouteBody::none;
  std::function<HttpResponse(const RouteCall&)> handler;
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

 private:
  struct Match;
  Match match(const HttpRequest& request) const;
  std::optional<HttpResponse> refused(const HttpRequest& request, const Match& match, bool body_read) const;
  void addApiRoutes();
  HttpResponse eventStream(const RouteCall& call, bool one_mission) const;
  HttpResponse missionCommand(const RouteCall& call, behaviors::MissionCommandKind kind) const;

  MissionService& service_;
  RouterOptions options_;
  std::vector<Route> routes_;
};

// {"error": code, "message": message, "fields": [{"field", "reason"}]} with the
// status; used for the errors the server answers itself (413, 431, ...).
HttpResponse errorResponse(int status, const std::string& code, const std::string& message,
                           const std::vector<FieldIssue>& fields = {});

// "text/event-stream" framing of one event: id, event type, JSON data.
std::string serverSentEvent(const MissionEvent& event);

}  // namespace bondline::api
