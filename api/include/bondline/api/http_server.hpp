#pragma once
// The HTTP/1.1 server of the mission API (Boost.Beast inside http_server.cpp
// only). It reads requests within limits and timeouts, hands them to the
// Router, writes the answers, and keeps Server-Sent Event streams going.
//
// Limits: headers over max_header_bytes -> 431 (however the bytes arrive), a
// body over max_body_bytes -> 413 (both then close the connection); a request
// must arrive within read_timeout once its first byte has (a new connection's
// first byte too), a kept-alive connection is closed after idle_timeout
// without one, and a reader that does not take its answer within
// write_timeout is dropped. Each connection's work runs on its own strand, so
// one client's input never blocks another's.
//
// Sharing (one client must not lock out the others): a source address holds
// at most max_connections_per_client of the max_connections; beyond either,
// up to reserved_connections more are admitted for GET /v1/health and for
// requests carrying the bearer token only (anything else there gets 503 with
// Retry-After; one address holds at most a quarter of the reserve, at least
// 1), and beyond those a connection is answered 503 and closed.
// Event streams: at most max_streams, max_streams_per_client per address
// (429 beyond), a keep-alive comment after heartbeat_interval without an
// event, closed after max_stream_duration (clients resume with Last-Event-ID)
// or when the reader stops taking bytes for write_timeout.
//
// Before a route sees a request, request_framing.hpp's rules apply (one Host
// among allowed_hosts, one Content-Type, chunked as the only transfer coding,
// absolute-form targets); a request whose header already fails is answered
// without its body being read, and without "100 Continue".
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bondline/api/mission_service.hpp"
#include "bondline/api/api_status.hpp"
#include "bondline/api/router.hpp"

namespace bondline::api {

// A connection or request the server refused itself, before any route (the
// router's answers are RequestRecords): `reason` as EarlyRefusal names it
// (request_reader.hpp), `status` the status it was answered with.
struct RefusalRecord {
  std::string reason;
  int status = 0;
};

struct ServerOptions {
  std::string address = "127.0.0.1";  // loopback unless told otherwise
  std::uint16_t port = 8080;          // 0: any free port (see HttpServer::port())
  int threads = 2;
  std::size_t max_connections = 256;
  std::size_t max_connections_per_client = 32;  // per source address
  std::size_t reserved_connections = 16;        // beyond the caps: health and the token holder only
  std::size_t max_body_bytes = 64 * 1024;
  std::size_t max_header_bytes = 8 * 1024;
  std::chrono::milliseconds read_timeout{10'000};
  std::chrono::milliseconds idle_timeout{30'000};
  std::chrono::milliseconds write_timeout{10'000};
  std::string bearer_token;  // empty: no auth
  bool protect_reads = false;  // with a token: every read but health and the dashboard's files needs it too
  double stream_ticket_s = 30.0;  // how long a ticket of POST /v1/stream-tickets opens an event stream
  // Host names the server answers to (see FramingPolicy); empty: the listen
  // address, localhost, 127.0.0.1 and ::1 (defaultAllowedHosts); "*": any.
  std::vector<std::string> allowed_hosts;
  // Event streams: how often they look for new events, and how often an idle
  // stream sends a comment so that proxies and clients see it alive.
  std::chrono::milliseconds event_poll_interval{50};
  std::chrono::milliseconds heartbeat_interval{15'000};
  std::size_t max_streams = 128;
  std::size_t max_streams_per_client = 8;
  std::chrono::milliseconds max_stream_duration{3'600'000};
  // GET /metrics and the per-request hook (RouterOptions says what they do).
  std::function<std::string()> metrics_page;
  std::function<void(const RequestRecord&)> on_request;
  // Called for every refusal of the server's own (any thread).
  std::function<void(const RefusalRecord&)> on_refusal;
};

class HttpServer {
 public:
  // Binds and starts serving on its own threads. Fails (with the reason) when
  // the address cannot be bound or the options make no sense.
  static Result<std::unique_ptr<HttpServer>, ApiCode> start(MissionService& service, const ServerOptions& options);
  ~HttpServer();  // stop()
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  std::uint16_t port() const;
  std::size_t openConnections() const;
  // Closes the listener and every connection; joins the threads. Idempotent;
  // call it from the thread that owns the server. port() is 0 afterwards.
  void stop();

  struct Implementation;

 private:
  explicit HttpServer(std::unique_ptr<Implementation> implementation);
  std::unique_ptr<Implementation> implementation_;
};

// `bondline serve`'s HTTP part: serves until SIGINT or SIGTERM (or until
// `keep_running` returns false, checked every 100 ms), then stops. Calls
// `on_listening` with the bound port once it accepts connections. Returns 0
// after a clean stop, 2 when it could not start (the reason to
// `on_start_failure`, or to the api log when none is given).
int runService(MissionService& service, const ServerOptions& options,
               const std::function<void(std::uint16_t port)>& on_listening = {},
               const std::function<bool()>& keep_running = {},
               const std::function<void(const std::string& reason)>& on_start_failure = {});

// "127.0.0.1:8080", "0.0.0.0:80", "[::1]:8080", ":8080" (= 127.0.0.1), "8080".
Status<ApiCode> parseListenAddress(const std::string& text, ServerOptions& options);

// The OpenAPI document (docs/openapi.json) built into the library.
std::string openApiDocument();

}  // namespace bondline::api
