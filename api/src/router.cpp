#include "bondline/api/router.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <iterator>
#include <map>

#include "bondline/api/metrics_registry.hpp"
#include "bondline/api/mission_request.hpp"
#include "bondline/api/mission_view.hpp"
#include "dashboard_route.hpp"

namespace bondline::api {
namespace {

using nlohmann::json;

constexpr int kMaximumJsonDepth = 32;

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
    parsed.segments.push_back("");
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

std::string lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text;
}

bool isJsonContentType(const std::string& content_type) {
  std::string media = lowercase(content_type.substr(0, content_type.find(';')));
  media.erase(std::remove_if(media.begin(), media.end(), [](unsigned char c) { return std::isspace(c); }), media.end());
  return media == "application/json";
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
    case ServiceStatus::unavailable: return errorResponse(503, "unavailable", reply.message);
  }
  return errorResponse(500, "internal", "unknown service status");
}

HttpResponse methodNotAllowed(const std::string& allowed) {
  HttpResponse response = errorResponse(405, "method_not_allowed", "this resource allows " + allowed);
  response.headers.emplace_back("Allow", allowed);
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

Router::Router(MissionService& service, RouterOptions options) : service_(service), options_(std::move(options)) {}

std::string routeTemplate(const std::string& target) {
  const std::vector<std::string> path = parseTarget(target).segments;
  const auto at = [&](std::size_t i) -> const std::string& { return path[i]; };
  if (path.size() == 1 && at(0) == "metrics") return "/metrics";
  if (path.size() < 2 || at(0) != "v1") return "other";
  if (path.size() == 2) {
    for (const char* fixed : {"health", "openapi.json", "fleet", "events", "missions"}) {
      if (at(1) == fixed) return std::string("/v1/") + fixed;
    }
    return "other";
  }
  if (path.size() == 3 && at(1) == "fleet" && !at(2).empty()) return "/v1/fleet/{vehicle}";
  if (at(1) != "missions" || at(2).empty()) return "other";
  if (path.size() == 3) return "/v1/missions/{id}";
  if (path.size() == 4 && at(3) == "events") return "/v1/missions/{id}/events";
  if (path.size() == 4 && behaviors::missionCommandFromName(at(3))) return "/v1/missions/{id}/" + at(3);
  return "other";
}

HttpResponse Router::handle(const HttpRequest& request) const {
  if (!options_.on_request) return dispatch(request);
  const auto start = std::chrono::steady_clock::now();
  HttpResponse response = dispatch(request);
  RequestRecord record;
  static constexpr const char* kMethods[] = {"GET", "HEAD", "POST", "PUT", "DELETE", "PATCH", "OPTIONS"};
  const bool known = std::any_of(std::begin(kMethods), std::end(kMethods),
                                 [&](const char* method) { return request.method == method; });
  record.method = known ? request.method : "other";
  record.route = routeTemplate(request.target);
  record.status = response.status;
  record.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  try {
    options_.on_request(record);
  } catch (...) {
    // Counting a request must never cost the client its answer.
  }
  return response;
}

HttpResponse Router::dispatch(const HttpRequest& request) const {
  try {
    const ParsedTarget target = parseTarget(request.target);
    const std::vector<std::string>& path = target.segments;
    const auto is = [&](std::initializer_list<const char*> expected) {
      if (path.size() != expected.size()) return false;
      std::size_t i = 0;
      for (const char* part : expected) {
        if (part[0] != '*' && path[i] != part) return false;
        if (part[0] == '*' && path[i].empty()) return false;
        ++i;
      }
      return true;
    };
    const bool get = request.method == "GET";
    const bool post = request.method == "POST";
    const auto query = [&](std::initializer_list<const char*> allowed) {
      std::vector<FieldIssue> errors = target.errors;
      for (const auto& [key, value] : target.query) {
        if (std::none_of(allowed.begin(), allowed.end(), [&](const char* name) { return key == name; })) {
          errors.push_back({"query." + key, "unknown query parameter"});
        }
      }
      return errors;
    };
    const auto badQuery = [](const std::vector<FieldIssue>& errors) {
      return errorResponse(400, "invalid_request", "the query has invalid parameters", errors);
    };
    // POST: auth, then content type, then a JSON body (empty allowed when `body_optional`).
    const auto readBody = [&](bool body_optional, json& body) -> std::optional<HttpResponse> {
      if (!options_.bearer_token.empty() &&
          !constantTimeEquals(request.authorization, "Bearer " + options_.bearer_token)) {
        HttpResponse response = errorResponse(401, "unauthorized", "this endpoint needs a valid bearer token");
        response.headers.emplace_back("WWW-Authenticate", "Bearer realm=\"bondline\"");
        return response;
      }
      if (request.body.empty()) {
        if (body_optional) {
          body = nullptr;
          return std::nullopt;
        }
        return errorResponse(400, "invalid_request", "the request needs a body",
                             {{"body", "is required: a JSON object"}});
      }
      if (!isJsonContentType(request.content_type)) {
        return errorResponse(415, "unsupported_media_type",
                             "the body must be application/json, got '" + request.content_type + "'");
      }
      if (!nestingWithin(request.body, kMaximumJsonDepth)) {
        return errorResponse(400, "invalid_request", "the body is not acceptable JSON",
                             {{"body", "nested deeper than " + std::to_string(kMaximumJsonDepth) + " levels"}});
      }
      body = json::parse(request.body, nullptr, false);
      if (body.is_discarded()) {
        return errorResponse(400, "invalid_request", "the body is not valid JSON", {{"body", "not valid JSON"}});
      }
      return std::nullopt;
    };

    if (is({"v1", "health"}) || is({"v1", "openapi.json"}) || is({"v1", "world"}) || is({"v1", "fleet"}) ||
        is({"v1", "fleet", "*"}) ||
        is({"v1", "events"}) || is({"v1", "missions", "*"}) || is({"v1", "missions", "*", "events"})) {
      if (!get) return methodNotAllowed("GET");
      const bool events = is({"v1", "events"}) || is({"v1", "missions", "*", "events"});
      if (auto errors = query(events ? std::initializer_list<const char*>{"after"}
                                     : std::initializer_list<const char*>{});
          !errors.empty()) {
        return badQuery(errors);
      }
      if (is({"v1", "health"})) return fromReply(service_.health());
      if (is({"v1", "openapi.json"})) {
        if (options_.openapi_document.empty()) return errorResponse(404, "not_found", "no OpenAPI document built in");
        HttpResponse response;
        response.body = options_.openapi_document;
        return response;
      }
      if (is({"v1", "world"})) return fromReply(service_.world());
      if (is({"v1", "fleet"})) return fromReply(service_.fleet());
      if (is({"v1", "fleet", "*"})) return fromReply(service_.vehicle(path[2]));
      if (!events) return fromReply(service_.get(path[2]));
      std::optional<std::uint64_t> after = 0;
      std::string after_field = "after";
      if (request.last_event_id) {
        after = parseEventId(*request.last_event_id);
        after_field = "Last-Event-ID";
      } else if (const auto given = target.query.find("after"); given != target.query.end()) {
        after = given->second.empty() ? std::nullopt : parseEventId(given->second);
      }
      if (!after) {
        return errorResponse(400, "invalid_request", "the event id to resume after is not valid",
                             {{after_field, "must be a non-negative integer event id"}});
      }
      EventStreamRequest stream{is({"v1", "events"}) ? std::string() : path[2], *after};
      if (!stream.mission_id.empty() && !service_.events(stream.mission_id, UINT64_MAX, 0).found) {
        return errorResponse(404, "not_found", "no mission '" + stream.mission_id + "'");
      }
      HttpResponse response;
      response.content_type = "text/event-stream";
      response.stream = stream;
      return response;
    }
    if (is({"metrics"})) {
      if (!get) return methodNotAllowed("GET");
      if (auto errors = query({}); !errors.empty()) return badQuery(errors);
      if (!options_.metrics_page) return errorResponse(404, "not_found", "no metrics in this server");
      HttpResponse response;
      response.content_type = kMetricsContentType;
      response.body = options_.metrics_page();
      return response;
    }
    if (is({"v1", "missions"})) {
      if (get) {
        if (auto errors = query({"state"}); !errors.empty()) return badQuery(errors);
        const auto state = target.query.find("state");
        const std::string filter = state == target.query.end() ? std::string() : state->second;
        if (!filter.empty() && !isKnownStateFilter(filter)) {
          return badQuery({{"query.state", "unknown state '" + filter + "' (known: " + knownStateFilters() + ")"}});
        }
        return fromReply(service_.list(filter));
      }
      if (!post) return methodNotAllowed("GET, POST");
      if (auto errors = query({}); !errors.empty()) return badQuery(errors);
      json body;
      if (auto refused = readBody(false, body)) return *refused;
      return fromReply(service_.submit(body));
    }
    // POST /v1/missions/{id}/<command>: the path segment is the one place a command is a name.
    const std::optional<behaviors::MissionCommandKind> command_kind =
        is({"v1", "missions", "*", "*"}) ? behaviors::missionCommandFromName(path[3]) : std::nullopt;
    if (command_kind) {
      if (!post) return methodNotAllowed("POST");
      if (auto errors = query({}); !errors.empty()) return badQuery(errors);
      json body;
      if (auto refused = readBody(true, body)) return *refused;
      behaviors::MissionCommand command{*command_kind, {}};
      if (*command_kind == behaviors::MissionCommandKind::abort) {
        if (auto errors = parseAbortCommand(body, command.reason); !errors.empty()) {
          return errorResponse(400, "invalid_request", "the abort has invalid fields", errors);
        }
      } else if (auto errors = parseEmptyCommand(body); !errors.empty()) {
        return errorResponse(400, "invalid_request", "the " + path[3] + " takes no fields", errors);
      }
      return fromReply(service_.command(path[2], command));
    }
    if (auto dashboard = dashboardFileResponse(path, request)) return *dashboard;
    return errorResponse(404, "not_found", "no such resource: " + request.target.substr(0, 200));
  } catch (const std::exception& error) {
    return errorResponse(500, "internal", std::string("the service failed: ") + error.what());
  } catch (...) {
    return errorResponse(500, "internal", "the service failed");
  }
}

}  // namespace bondline::api
