#pragma once
// A small blocking HTTP/1.1 client for the mission API (`bondline mission ...`
// and the tests), Boost.Beast inside http_client.cpp only. One connection per
// request; every step is bounded by the timeout.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bondline/api/api_status.hpp"

namespace bondline::api {

struct ClientOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = 8080;
  std::string bearer_token;  // sent as "Authorization: Bearer ..." when set
  std::chrono::milliseconds timeout{10'000};
};

// "http://127.0.0.1:8080", "127.0.0.1:8080", "localhost:9000" (https is not supported).
Status<ApiCode> parseServerAddress(const std::string& text, ClientOptions& options);

struct ClientResponse {
  int status = 0;  // 0: no answer (see error)
  std::string content_type;
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
  std::string error;  // transport failure
  std::string header(const std::string& name) const;  // case-insensitive; empty when absent
};

struct ServerSentEvent {
  std::string id;
  std::string type;  // "message" when the stream named none
  std::string data;
};

struct StreamOutcome {
  int status = 0;            // of the response; 0 when there was none
  std::string body;          // the error body when status != 200
  std::string error;         // transport failure or timeout
  bool ended_by_server = false;  // the server closed the stream after its last event
  bool stopped = false;      // on_event returned false
  std::string last_event_id;
};

class HttpClient {
 public:
  explicit HttpClient(ClientOptions options) : options_(std::move(options)) {}

  ClientResponse request(const std::string& method, const std::string& target, const std::string& body = {},
                         const std::string& content_type = "application/json",
                         const std::vector<std::pair<std::string, std::string>>& extra_headers = {}) const;

  // GET `target` as text/event-stream, resuming after `last_event_id` when
  // given; calls `on_event` for every event until it returns false, the server
  // ends the stream, or nothing (not even a heartbeat) arrives for `idle_timeout`.
  StreamOutcome streamEvents(const std::string& target, const std::optional<std::string>& last_event_id,
                             const std::function<bool(const ServerSentEvent&)>& on_event,
                             std::chrono::milliseconds idle_timeout) const;

  const ClientOptions& options() const { return options_; }

 private:
  ClientOptions options_;
};

// Splits a text/event-stream into events as bytes arrive (the SSE framing
// rules: "\n", "\r\n" or "\r" line ends, comments, multi-line data).
class ServerSentEventParser {
 public:
  // An event (its data and the line being read) larger than this is no
  // stream this client reads: a server that never ends a line would
  // otherwise grow the parser without bound.
  static constexpr std::size_t kMaximumEventBytes = 1 << 20;

  // Events completed by this chunk; none once overflowed().
  std::vector<ServerSentEvent> feed(std::string_view chunk);
  // An event passed kMaximumEventBytes: the parser reads nothing more.
  bool overflowed() const { return overflowed_; }

 private:
  void line(std::string_view text, std::vector<ServerSentEvent>& out);
  std::string pending_;
  ServerSentEvent current_;
  bool has_data_ = false;
  bool last_was_cr_ = false;
  bool overflowed_ = false;
};

}  // namespace bondline::api
