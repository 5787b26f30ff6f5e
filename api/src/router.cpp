#include "bondline/api/router.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <iterator>
#include <map>
#include <set>

#include "bondline/api/metrics_registry.hpp"
#include "bondline/api/mission_request.hpp"
#include "bondline/api/mission_view.hpp"
#include "dashboard_route.hpp"
#include "bondline/api/request_framing.hpp"

namespace bondline::api {
namespace {

using nlohmann::json;

constexpr int kMaximumJsonDepth = 32;
constexpr int kRetryAfterSeconds = 2;

struct ParsedTarget {
  std::vector<std::string> segments;  // after the leading '/', percent-decoded
  std::map<std::string, std::string> query;
  std::vector<FieldIssue> errors;  // a malformed query
};

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::optional<std::string> percentDecode(std::string_view text, bool plus_is_space) {
  std::string decoded;
  decoded.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '%') {
      if (i + 2 >= text.size()) return std::nullopt;
      const int high = hexValue(text[i + 1]);
      const int low = hexValue(text[i + 2]);
      if (high < 0 || low < 0) return std::nullopt;
      decoded.push_back(static_cast<char>(high * 16 + low));
      i += 2;
    } else if (plus_is_space && text[i] == '+') {
      decoded.push_back(' ');
    } else {
      decoded.push_back(text[i]);
    }
  }
  return decoded;
}

ParsedTarget parseTarget(const std::string& target) {
  ParsedTarget parsed;
  const std::size_t question = target.find('?');
  const std::string_view path = std::string_view(target).substr(0, question);
  if (path.empty() || path.front() != '/') {
    parsed.segments.push_back("\x01");  // not a path ("*"): matches no route, not even "/"
    return parsed;
  }
  std::size_t start = 1;
  while (start <= path.size()) {
    const std::size_t end = std::min(path.find('/', start), path.size());
    const auto segment = percentDecode(path.substr(start, end - start), false);
    parsed.segments.push_back(segment ? *segment : std::string("\x01"));  // undecodable: matches no route
    start = end + 1;
  }
  if (question == std::string::npos) return parsed;
  std::string_view query = std::string_view(target).substr(question + 1);
  while (!query.empty()) {
    const std::size_t amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    query = amp == std::string_view::npos ? std::string_view() : query.substr(amp + 1);
    if (pair.empty()) continue;
    const std::size_t equals = pair.find('=');
    const auto key = percentDecode(pair.substr(0, equals), true);
    const auto value = percentDecode(equals == std::string_view::npos ? "" : pair.substr(equals + 1), true);
    if (!key || !value) {
      parsed.errors.push_back({"query", "malformed percent-encoding"});
      continue;
    }
    if (!parsed.query.emplace(*key, *value).second) parsed.errors.push_back({"query." + *key, "given twice"});
  }
  return parsed;
}

bool constantTimeEquals(const std::string& a, const std::string& b) {
  // Only the length may leak; the bytes are all compared.
  std::size_t difference = a.size() ^ b.size();
  for (std::size_t i = 0; i < a.size(); ++i) {
    difference |= static_cast<unsigned char>(a[i] ^ (i < b.size() ? b[i] : 0));
  }
  return difference == 0;
}

// Nesting deeper than any valid request is refused before parsing.
bool nestingWithin(const std::string& text, int limit) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > limit) return false;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return true;
}

std::optional<std::uint64_t> parseEventId(std::string text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  std::size_t first = 0;
  while (first < text.size() && std::isspace(static_cast<unsigned char>(text[first]))) ++first;
  text.erase(0, first);
  if (text.empty()) return 0;
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

HttpResponse jsonResponse(int status, const json& body) {
  HttpResponse response;
  response.status = status;
  response.body = body.dump(-1, ' ', false, json::error_handler_t::replace);
  return response;
}

HttpResponse fromReply(ServiceReply reply) {
  switch (reply.status) {
    case ServiceStatus::ok: {
      if (reply.body_text.empty()) return jsonResponse(200, reply.body);
      HttpResponse response;
      response.body = std::move(reply.body_text);
      return response;
    }
    case ServiceStatus::created: {
      HttpResponse response = jsonResponse(201, reply.body);
      if (reply.body.is_object() && reply.body.contains("id") && reply.body["id"].is_string()) {
        response.headers.emplace_back("Location", "/v1/missions/" + reply.body["id"].get<std::string>());
      }
      return response;
    }
    case ServiceStatus::invalid:
      return errorResponse(400, "invalid_request",
                           reply.message.empty() ? "the request has invalid fields" : reply.message, reply.errors);
    case ServiceStatus::not_found: return errorResponse(404, "not_found", reply.message);
    case ServiceStatus::conflict: return errorResponse(409, "conflict", reply.message);
    case ServiceStatus::unavailable: {
      // Starting up or a journal that cannot be written: both pass, so say when to come back.
      HttpResponse response = errorResponse(503, "unavailable", reply.message);
      response.headers.emplace_back("Retry-After", std::to_string(kRetryAfterSeconds));
      return response;
    }
  }
  return errorResponse(500, "internal", "unknown service status");
}

HttpResponse methodNotAllowed(const std::string& allowed) {
  HttpResponse response = errorResponse(405, "method_not_allowed", "this resource allows " + allowed);
  response.headers.emplace_back("Allow", allowed);
  return response;
}


// The token of "Authorization: Bearer <token>": the scheme in any case, then
// one or more spaces (RFC 9110 section 11.4); nothing for another scheme.
std::optional<std::string_view> bearerTokenOf(std::string_view authorization) {
  constexpr std::string_view kScheme = "bearer";
  if (authorization.size() <= kScheme.size()) return std::nullopt;
  for (std::size_t i = 0; i < kScheme.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(authorization[i])) != kScheme[i]) return std::nullopt;
  }
  std::size_t at = kScheme.size();
  if (authorization[at] != ' ') return std::nullopt;
  while (at < authorization.size() && authorization[at] == ' ') ++at;
  std::string_view token = authorization.substr(at);
  while (!token.empty() && (token.back() == ' ' || token.back() == '\t')) token.remove_suffix(1);
  if (token.empty()) return std::nullopt;
  return token;
}

// Finds the first key given twice in one JSON object while the body is parsed
// (nlohmann's parser keeps the last one silently): its dotted path, e.g.
// "hints.spray_standoff_m", or "items[2].name" inside arrays.
class DuplicateKeyFinder {
 public:
  bool operator()(int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start: frames_.push_back({true, {}, childPath(), {}, 0}); break;
      case json::parse_event_t::array_start: frames_.push_back({false, {}, childPath(), {}, 0}); break;
      case json::parse_event_t::key: {
        Frame& frame = frames_.back();
        frame.current_key = parsed.get<std::string>();
        if (!frame.keys.insert(frame.current_key).second && !duplicate_) {
          duplicate_ = join(frame.path, frame.current_key);
        }
        break;
      }
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!frames_.empty()) frames_.pop_back();
        countItem();
        break;
      case json::parse_event_t::value: countItem(); break;
    }
    return true;
  }
  const std::optional<std::string>& duplicate() const { return duplicate_; }

 private:
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string path;
    std::string current_key;
    std::size_t index;
  };
  static std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
  std::string childPath() const {
    if (frames_.empty()) return {};
    const Frame& top = frames_.back();
    return top.object ? join(top.path, top.current_key) : top.path + "[" + std::to_string(top.index) + "]";
  }
  void countItem() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
  }
  std::vector<Frame> frames_;
  std::optional<std::string> duplicate_;
};

// The body as JSON, or the 400 saying why it is not acceptable.
std::optional<HttpResponse> parseJsonBody(const std::string& text, json& body) {
  if (!nestingWithin(text, kMaximumJsonDepth)) {
    return errorResponse(400, "invalid_request", "the body is not acceptable JSON",
                         {{"body", "nested deeper than " + std::to_string(kMaximumJsonDepth) + " levels"}});
  }
  DuplicateKeyFinder duplicates;
  body = json::parse(text, std::ref(duplicates), false);
  if (body.is_discarded()) {
    return errorResponse(400, "invalid_request", "the body is not valid JSON", {{"body", "not valid JSON"}});
  }
  if (const auto& duplicate = duplicates.duplicate()) {
    return errorResponse(400, "invalid_request", "the body gives a key twice",
                         {{*duplicate, "given twice in one JSON object (duplicate keys are refused)"}});
  }
  return std::nullopt;
}

bool isPlaceholder(const std::string& segment) {
  return segment.size() > 2 && segment.front() == '{' && segment.back() == '}';
}

bool matches(const std::vector<std::string>& pattern, const std::vector<std::string>& path) {
  if (pattern.size() != path.size()) return false;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (isPlaceholder(pattern[i]) ? path[i].empty() : pattern[i] != path[i]) return false;
  }
  return true;
}

std::string templateOf(const std::vector<std::string>& pattern) {
  std::string joined;
  for (const std::string& segment : pattern) joined += "/" + segment;
  return joined;
}

HttpResponse unauthorized() {
  HttpResponse response = errorResponse(401, "unauthorized", "this endpoint needs a valid bearer token");
  response.headers.emplace_back("WWW-Authenticate", "Bearer realm=\"bondline\"");
  return response;
}

}  // namespace

HttpResponse errorResponse(int status, const std::string& code, const std::string& message,
                           const std::vector<FieldIssue>& fields) {
  json field_list = json::array();
  for (const FieldIssue& field : fields) field_list.push_back({{"field", field.field}, {"reason", field.reason}});
  json body = {{"error", code}, {"message", message}};
  if (!fields.empty()) body["fields"] = std::move(field_list);
  return jsonResponse(status, body);
}

std::string serverSentEvent(const MissionEvent& event) {
  return "id: " + std::to_string(event.id) + "\nevent: " + event.type +
         "\ndata: " + eventJson(event).dump(-1, ' ', false, json::error_handler_t::replace) + "\n\n";
}

struct Router::Match {
  ParsedTarget target;
  const Route* route = nullptr;  // null: see `allowed`
  std::string allowed;           // the path exists with these methods; empty: no such path
  std::string route_template = "other";  // of the first route with this path, whatever its method
};

Router::Router(MissionService& service, RouterOptions options)
    : service_(service), options_(std::move(options)), tickets_(options_.stream_ticket_s) {
  addApiRoutes();
  addPageRoutes();
}

void Router::add(Route route) { routes_.push_back(std::move(route)); }

bool Router::authorized(const HttpRequest& request) const {
  if (options_.bearer_token.empty()) return false;
  const std::optional<std::string_view> token = bearerTokenOf(request.authorization);
  return token && constantTimeEquals(std::string(*token), options_.bearer_token);
}

Router::Match Router::match(const HttpRequest& request) const {
  Match found{parseTarget(request.target), nullptr, {}};
  const std::string method = request.method == "HEAD" ? "GET" : request.method;
  std::vector<std::string> methods;
  for (const Route& route : routes_) {
    if (!matches(route.pattern, found.target.segments)) continue;
    if (found.route_template == "other") found.route_template = templateOf(route.pattern);
    if (route.method == method) {
      found.route = &route;
      return found;
    }
    if (std::find(methods.begin(), methods.end(), route.method) == methods.end()) methods.push_back(route.method);
    if (route.method == "GET" && std::find(methods.begin(), methods.end(), "HEAD") == methods.end()) {
      methods.push_back("HEAD");
    }
  }
  std::sort(methods.begin(), methods.end());
  for (const std::string& name : methods) found.allowed += (found.allowed.empty() ? "" : ", ") + name;
  return found;
}

std::optional<HttpResponse> Router::refused(const HttpRequest& request, const Match& found, bool body_read) const {
  if (!found.route) {
    if (!found.allowed.empty()) return methodNotAllowed(found.allowed);
    return errorResponse(404, "not_found", "no such resource: " + request.target.substr(0, 200));
  }
  const Route& route = *found.route;
  const bool token_needed = !options_.bearer_token.empty() &&
                            (route.access == RouteAccess::write ||
                             (route.access == RouteAccess::read && options_.protect_reads));
  if (token_needed && !authorized(request)) {
    // A stream ticket opens one stream once: checked on the header, used up
    // when the request is answered.
    const auto ticket = found.target.query.find("ticket");
    const double now_s = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    const bool ticketed = route.accepts_ticket && ticket != found.target.query.end() &&
                          (body_read ? tickets_.redeem(ticket->second, now_s) : tickets_.valid(ticket->second, now_s));
    if (!ticketed) return unauthorized();
  }
  std::vector<FieldIssue> errors = found.target.errors;
  for (const auto& [key, value] : found.target.query) {
    if (std::find(route.query_keys.begin(), route.query_keys.end(), key) == route.query_keys.end()) {
      errors.push_back({"query." + key, "unknown query parameter"});
    }
  }
  if (!errors.empty()) return errorResponse(400, "invalid_request", "the query has invalid parameters", errors);
  if (route.body == RouteBody::none) return std::nullopt;
  if (body_read && request.body.empty()) {
    if (route.body == RouteBody::optional) return std::nullopt;
    return errorResponse(400, "invalid_request", "the request needs a body", {{"body", "is required: a JSON object"}});
  }
  if (const std::string problem = jsonContentTypeProblem(request.content_type); !problem.empty()) {
    return errorResponse(415, "unsupported_media_type", problem, {{"Content-Type", problem}});
  }
  return std::nullopt;
}

std::optional<HttpResponse> Router::refuseBeforeBody(const HttpRequest& header) const {
  const auto start = std::chrono::steady_clock::now();
  std::string route_template = "other";
  std::optional<HttpResponse> refusal;
  try {
    const Match found = match(header);
    route_template = found.route_template;
    refusal = refused(header, found, false);
  } catch (const std::exception& error) {
    refusal = errorResponse(500, "internal", std::string("the service failed: ") + error.what());
  }
  // Refused here, the request is answered now and never reaches handle(): count it here.
  if (refusal) record(header, route_template, *refusal, start);
  return refusal;
}

std::string Router::routeTemplate(const std::string& target) const {
  HttpRequest request;
  request.method = "GET";
  request.target = target;
  return match(request).route_template;
}

void Router::record(const HttpRequest& request, const std::string& route_template, const HttpResponse& response,
                    std::chrono::steady_clock::time_point start) const {
  if (!options_.on_request) return;
  RequestRecord record;
  static constexpr const char* kMethods[] = {"GET", "HEAD", "POST", "PUT", "DELETE", "PATCH", "OPTIONS"};
  const bool known = std::any_of(std::begin(kMethods), std::end(kMethods),
                                 [&](const char* method) { return request.method == method; });
  record.method = known ? request.method : "other";
  record.route = route_template;
  record.status = response.status;
  record.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  try {
    options_.on_request(record);
  } catch (...) {
    // Counting a request must never cost the client its answer.
  }
}

HttpResponse Router::handle(const HttpRequest& request) const {
  const auto start = std::chrono::steady_clock::now();
  std::string route_template = "other";
  HttpResponse response = [&]() -> HttpResponse {
    try {
      const Match found = match(request);
      route_template = found.route_template;
      if (auto refusal = refused(request, found, true)) return *refusal;
      json body;
      if (found.route->body != RouteBody::none && !request.body.empty()) {
        if (auto refusal = parseJsonBody(request.body, body)) return *refusal;
      }
      return found.route->handler(RouteCall{request, found.target.segments, found.target.query, body});
    } catch (const std::exception& error) {
      return errorResponse(500, "internal", std::string("the service failed: ") + error.what());
    } catch (...) {
      return errorResponse(500, "internal", "the service failed");
    }
  }();
  record(request, route_template, response, start);
  return response;
}

void Router::addApiRoutes() {
  const auto reply = [](auto call) {
    return [call](const RouteCall& route) { return fromReply(call(route)); };
  };
  add({"GET", {"v1", "health"}, RouteAccess::open, {}, RouteBody::none,
       reply([this](const RouteCall&) { return service_.health(); })});
  add({"GET", {"v1", "openapi.json"}, RouteAccess::read, {}, RouteBody::none, [this](const RouteCall&) {
         if (options_.openapi_document.empty()) return errorResponse(404, "not_found", "no OpenAPI document built in");
         HttpResponse response;
         response.body = options_.openapi_document;
         return response;
       }});
  add({"GET", {"v1", "world"}, RouteAccess::read, {}, RouteBody::none,
       reply([this](const RouteCall&) { return service_.world(); })});
  add({"GET", {"v1", "sensors"}, RouteAccess::read, {}, RouteBody::none,
       reply([this](const RouteCall&) { return service_.sensors(); })});
  add({"GET", {"v1", "fleet"}, RouteAccess::read, {}, RouteBody::none,
       reply([this](const RouteCall&) { return service_.fleet(); })});
  add({"GET", {"v1", "fleet", "{vehicle}"}, RouteAccess::read, {}, RouteBody::none,
       reply([this](const RouteCall& call) { return service_.vehicle(call.path[2]); })});
  add({"GET", {"v1", "missions"}, RouteAccess::read, {"state"}, RouteBody::none, [this](const RouteCall& call) {
         const auto state = call.query.find("state");
         const std::string filter = state == call.query.end() ? std::string() : state->second;
         if (!filter.empty() && !isKnownStateFilter(filter)) {
           return errorResponse(400, "invalid_request", "the query has invalid parameters",
                                {{"query.state", "unknown state '" + filter + "' (known: " + knownStateFilters() + ")"}});
         }
         return fromReply(service_.list(filter));
       }});
  add({"POST", {"v1", "missions"}, RouteAccess::write, {}, RouteBody::required,
       reply([this](const RouteCall& call) { return service_.submit(call.body); })});
  add({"GET", {"v1", "missions", "{id}"}, RouteAccess::read, {}, RouteBody::none,
       reply([this](const RouteCall& call) { return service_.get(call.path[2]); })});
  const auto stream = [this](bool one_mission) {
    return [this, one_mission](const RouteCall& call) { return eventStream(call, one_mission); };
  };
  add({"GET", {"v1", "events"}, RouteAccess::read, {"after", "ticket"}, RouteBody::none, stream(false), true});
  add({"GET", {"v1", "missions", "{id}", "events"}, RouteAccess::read, {"after", "ticket"}, RouteBody::none,
       stream(true), true});
  add({"POST", {"v1", "stream-tickets"}, RouteAccess::write, {}, RouteBody::optional, [this](const RouteCall& call) {
         if (auto errors = parseEmptyCommand(call.body); !errors.empty()) {
           return errorResponse(400, "invalid_request", "a stream ticket takes no fields", errors);
         }
         const double now_s =
             std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
         HttpResponse response;
         response.status = 201;
         response.body = nlohmann::json{{"ticket", tickets_.issue(now_s)},
                                        {"expires_in_s", tickets_.validitySeconds()},
                                        {"single_use", true}}
                             .dump();
         response.headers.push_back({"Cache-Control", "no-store"});
         return response;
       }});
  for (const behaviors::MissionCommandKind kind :
       {behaviors::MissionCommandKind::pause, behaviors::MissionCommandKind::resume, behaviors::MissionCommandKind::abort}) {
    add({"POST", {"v1", "missions", "{id}", behaviors::missionCommandName(kind)}, RouteAccess::write, {},
         RouteBody::optional, [this, kind](const RouteCall& call) { return missionCommand(call, kind); }});
  }
  add({"POST", {"v1", "missions", "{id}", "requeue"}, RouteAccess::write, {}, RouteBody::optional,
       [this](const RouteCall& call) {
         std::string new_id;
         if (auto errors = parseRequeueCommand(call.body, new_id); !errors.empty()) {
           return errorResponse(400, "invalid_request", "the requeue has invalid fields", errors);
         }
         return fromReply(service_.requeue(call.path[2], new_id));  // 201 with the new mission's Location
       }});
}

// The pages beside the API: the metrics (a read like the API's) and the
// dashboard's files, open even under protect_reads: a browser loads them
// before anyone could type the token into the page, and they hold no data.
void Router::addPageRoutes() {
  add({"GET", {"metrics"}, RouteAccess::read, {}, RouteBody::none, [this](const RouteCall&) {
         if (!options_.metrics_page) return errorResponse(404, "not_found", "no metrics in this server");
         HttpResponse response;
         response.content_type = kMetricsContentType;
         response.body = options_.metrics_page();
         return response;
       }});
  const auto file = [](const RouteCall& call) {
    if (auto found = dashboardFileResponse(call.path, call.request)) return *found;
    return errorResponse(404, "not_found", "no such resource: " + call.request.target.substr(0, 200));
  };
  add({"GET", {""}, RouteAccess::open, {}, RouteBody::none, file});
  add({"GET", {"index.html"}, RouteAccess::open, {}, RouteBody::none, file});
  add({"GET", {"dashboard", "{file}"}, RouteAccess::open, {}, RouteBody::none, file});
}

HttpResponse Router::eventStream(const RouteCall& call, bool one_mission) const {
  std::optional<std::uint64_t> after = 0;
  std::string after_field = "after";
  if (call.request.last_event_id) {
    after = parseEventId(*call.request.last_event_id);
    after_field = "Last-Event-ID";
  } else if (const auto given = call.query.find("after"); given != call.query.end()) {
    after = given->second.empty() ? std::nullopt : parseEventId(given->second);
  }
  if (!after) {
    return errorResponse(400, "invalid_request", "the event id to resume after is not valid",
                         {{after_field, "must be a non-negative integer event id"}});
  }
  EventStreamRequest stream{one_mission ? call.path[2] : std::string(), *after};
  if (!stream.mission_id.empty() && !service_.events(stream.mission_id, UINT64_MAX, 0).found) {
    return errorResponse(404, "not_found", "no mission '" + stream.mission_id + "'");
  }
  HttpResponse response;
  response.content_type = "text/event-stream";
  response.stream = stream;
  return response;
}

HttpResponse Router::missionCommand(const RouteCall& call, behaviors::MissionCommandKind kind) const {
  behaviors::MissionCommand command{kind, {}};
  if (kind == behaviors::MissionCommandKind::abort) {
    if (auto errors = parseAbortCommand(call.body, command.reason); !errors.empty()) {
      return errorResponse(400, "invalid_request", "the abort has invalid fields", errors);
    }
  } else if (auto errors = parseEmptyCommand(call.body); !errors.empty()) {
    return errorResponse(400, "invalid_request", std::string("the ") + behaviors::missionCommandName(kind) +
                                                     " takes no fields", errors);
  }
  return fromReply(service_.command(call.path[2], command));
}

}  // namespace bondline::api
