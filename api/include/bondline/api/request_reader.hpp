#pragma once
// How the server turns a connection's bytes into requests, and the refusals it
// answers itself before any route sees one. HttpServer's sessions read with
// these rules over a socket; replayConnection applies them to bytes in memory,
// in one call, for the fuzzer (tests/fuzz) and for tests that pin down how a
// byte sequence is read. No Beast in this header.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bondline/api/request_framing.hpp"
#include "bondline/api/router.hpp"

namespace bondline::api {

struct ReadLimits {
  std::size_t max_header_bytes = 8 * 1024;
  std::size_t max_body_bytes = 64 * 1024;
};

// A refusal the server answers itself, then closes the connection. `reason`
// labels bondline_http_refusals_total: the framing reasons (FramingRefusal),
// header_too_large (431), body_too_large (413), malformed (400: the bytes are
// not HTTP/1.1), and, from the server itself, connection_limit (503 at
// accept), reserved_only (503: a connection over a cap asked for more than
// health) and stream_limit (429).
struct EarlyRefusal {
  std::string reason;
  HttpResponse response;
};

// What a connection carrying `bytes` (and then nothing more) would get.
struct ConnectionReplay {
  std::vector<HttpResponse> responses;   // in order; a refusal or an event stream is the last
  std::optional<std::string> refusal;    // the early refusal's reason, when one ended the connection
  bool closed = false;                   // the server would close after the last response
  std::size_t unread_bytes = 0;          // bytes of a request left incomplete when the input ended
};

// Reads the requests in `bytes` one after the other as a session does: the
// header within limits.max_header_bytes, the framing rules, the router's
// refusals before the body, the body within limits.max_body_bytes, the
// router's answer; on while each asks for keep-alive.
ConnectionReplay replayConnection(std::string_view bytes, const Router& router, const ReadLimits& limits,
                                  const FramingPolicy& policy);

}  // namespace bondline::api
