// The server's sockets (Boost.Beast and Asio; it costs about 30 s and 1 GiB to
// compile): parsing within limits, timeouts, and the event streams. The header
// -> request steps are request_reader.cpp's; what to answer is the Router's.
#include "bondline/api/http_server.hpp"

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include <array>
#include <atomic>
#include <csignal>
#include <mutex>
#include <optional>
#include <thread>

#include "bondline/api/request_framing.hpp"
#include "bondline/api/router.hpp"
#include "bondline/core/logging.hpp"
#include "connection_ledger.hpp"
#include "embedded_documents.hpp"
#include "request_header.hpp"

namespace bondline::api {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kEventsPerWrite = 64;
constexpr std::size_t kLingerBytes = 256 * 1024;
constexpr std::chrono::milliseconds kLingerTime{1000};

// What a connection over every cap gets before it is closed.
std::string busyResponse() {
  const std::string body = R"({"error":"unavailable","message":"too many connections, try again later"})";
  return "HTTP/1.1 503 Service Unavailable\r\nServer: bondline\r\nContent-Type: application/json\r\n"
         "Connection: close\r\nRetry-After: 1\r\nContent-Length: " +
         std::to_string(body.size()) + "\r\n\r\n" + body;
}

LedgerLimits ledgerLimits(const ServerOptions& options) {
  return {options.max_connections, options.max_connections_per_client, options.reserved_connections,
          options.max_streams, options.max_streams_per_client};
}

RouterOptions routerOptions(const ServerOptions& options) {
  RouterOptions router;
  router.bearer_token = options.bearer_token;
  router.openapi_document = openApiDocument();
  router.protect_reads = options.protect_reads;
  router.stream_ticket_s = options.stream_ticket_s;
  router.metrics_page = options.metrics_page;
  router.on_request = options.on_request;
  return router;
}

FramingPolicy framingPolicy(const ServerOptions& options) {
  return {options.allowed_hosts.empty() ? defaultAllowedHosts(options.address) : options.allowed_hosts};
}

HttpResponse withRetryAfter(HttpResponse response) {
  response.headers.emplace_back("Retry-After", "1");
  return response;
}

}  // namespace

struct HttpServer::Implementation {
  Implementation(MissionService& service, const ServerOptions& server_options)
      : service(service),
        options(server_options),
        framing(framingPolicy(server_options)),
        router(service, routerOptions(server_options)),
        ledger(ledgerLimits(server_options)),
        busy_response(busyResponse()),
        acceptor(context),
        retry_timer(context) {}

  void accept();
  void countRefusal(const std::string& reason, int status) const {
    if (options.on_refusal) options.on_refusal(RefusalRecord{reason, status});
  }

  MissionService& service;
  ServerOptions options;
  FramingPolicy framing;
  Router router;
  ConnectionLedger ledger;
  std::string busy_response;
  std::atomic<std::size_t> connections{0};
  asio::io_context context;  // after `connections` and `ledger`: its handlers (sessions) die first
  tcp::acceptor acceptor;
  asio::steady_timer retry_timer;
  std::vector<std::thread> threads;
};

namespace {

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(HttpServer::Implementation& server, tcp::socket socket, std::string client, Admission admission)
      : server_(server),
        stream_(std::move(socket)),
        timer_(stream_.get_executor()),
        client_(std::move(client)),
        admission_(admission) {
    ++server_.connections;
  }
  ~Session() {
    if (streaming_) server_.ledger.closeStream(client_);
    server_.ledger.release(client_, admission_);
    --server_.connections;
  }

  void start() { awaitRequest(); }

 private:
  const ServerOptions& options() const { return server_.options; }

  // Idle until the first byte of a request, then the whole request within
  // read_timeout. A new connection gets no idle grace: its first byte must
  // come within read_timeout too.
  void awaitRequest() {
    if (buffer_.size() > 0) return readHeader();
    stream_.expires_after(served_ == 0 ? options().read_timeout : options().idle_timeout);
    stream_.async_read_some(buffer_.prepare(4096),
                            [self = shared_from_this()](beast::error_code error, std::size_t bytes) {
                              if (error) return self->close();
                              self->buffer_.commit(bytes);
                              self->readHeader();
                            });
  }

  void readHeader() {
    parser_.emplace();
    parser_->header_limit(static_cast<std::uint32_t>(options().max_header_bytes));
    parser_->body_limit(options().max_body_bytes);
    deadline_ = Clock::now() + options().read_timeout;
    stream_.expires_at(deadline_);
    http::async_read_header(stream_, buffer_, *parser_,
                            [self = shared_from_this()](beast::error_code error, std::size_t header_bytes) {
                              self->onHeader(error, header_bytes);
                            });
  }

  ReadLimits limits() const { return {options().max_header_bytes, options().max_body_bytes}; }

  void onHeader(beast::error_code error, std::size_t header_bytes) {
    head_ = !error && parser_->get().method() == http::verb::head;
    if (error) return onReadError(error);
    HeaderReading reading = readRequestHeader(parser_->get(), header_bytes, limits(), server_.framing);
    if (reading.refusal) return refuseAndClose(std::move(*reading.refusal));
    request_ = std::move(reading.request);
    if (auto refused = refuseReserved()) return refuseAndClose(std::move(*refused));
    if (parser_->is_done()) return handle();
    // A body is coming: a request that fails whatever it holds is answered now,
    // before it is read (and in place of "100 Continue").
    if (auto refused = server_.router.refuseBeforeBody(request_)) return answerAndClose(*refused);
    if (beast::iequals(parser_->get()[http::field::expect], "100-continue")) {
      stream_.expires_after(options().write_timeout);
      static const char kContinue[] = "HTTP/1.1 100 Continue\r\n\r\n";
      asio::async_write(stream_, asio::buffer(kContinue, sizeof kContinue - 1),
                        [self = shared_from_this()](beast::error_code write_error, std::size_t) {
                          if (write_error) return self->close();
                          self->readBody();
                        });
      return;
    }
    readBody();
  }

  // A connection admitted over a cap serves health and the token holder only.
  std::optional<EarlyRefusal> refuseReserved() const {
    if (admission_ != Admission::reserved) return std::nullopt;
    const std::string_view path = std::string_view(request_.target).substr(0, request_.target.find('?'));
    const bool health = path == "/v1/health" && (request_.method == "GET" || request_.method == "HEAD");
    if (health || server_.router.authorized(request_)) return std::nullopt;
    return EarlyRefusal{"reserved_only",
                        withRetryAfter(errorResponse(503, "unavailable",
                                                     "too many connections (from your address or in all): only GET "
                                                     "/v1/health and the token holder are served now; try again later"))};
  }

  void readBody() {
    stream_.expires_at(deadline_);
    http::async_read(stream_, buffer_, *parser_, [self = shared_from_this()](beast::error_code error, std::size_t) {
      if (error) return self->onReadError(error);
      self->request_.body = std::move(self->parser_->get().body());
      self->handle();
    });
  }

  void onReadError(beast::error_code error) {
    if (auto refusal = refusalOfReadError(error, limits())) return refuseAndClose(std::move(*refusal));
    close();  // the peer went away, timed out, or the socket failed: nobody to answer
  }

  void handle() {
    ++served_;
    if (request_.body.empty()) request_.body = std::move(parser_->get().body());
    const bool keep_alive = parser_->get().keep_alive();
    HttpResponse response = server_.router.handle(request_);
    if (response.stream && !head_) return startStream(*response.stream);
    response.stream.reset();
    write(std::move(response), keep_alive);
  }

  http::response<http::string_body> toBeast(HttpResponse response, bool keep_alive) const {
    http::response<http::string_body> message{static_cast<http::status>(response.status), 11};
    message.set(http::field::server, "bondline");
    message.set(http::field::content_type, response.content_type);
    message.set(http::field::cache_control, "no-store");
    for (const auto& [name, value] : response.headers) message.set(name, value);
    message.body() = std::move(response.body);
    message.keep_alive(keep_alive);
    message.prepare_payload();
    return message;
  }

  // The answer to HEAD: the same header, Content-Length included, no body.
  static http::response<http::empty_body> headerOnly(const http::response<http::string_body>& full) {
    http::response<http::empty_body> head{full.result(), full.version()};
    for (const auto& field : full) head.insert(field.name_string(), field.value());
    return head;
  }

  template <class Message, class Then>
  void send(std::shared_ptr<Message> message, Then then) {
    stream_.expires_after(options().write_timeout);
    http::async_write(stream_, *message, [self = shared_from_this(), message, then](beast::error_code error, std::size_t) {
      if (error) return self->close();
      then(*self);
    });
  }

  template <class Then>
  void sendResponse(const HttpResponse& response, bool keep_alive, Then then) {
    auto full = std::make_shared<http::response<http::string_body>>(toBeast(response, keep_alive));
    if (head_) return send(std::make_shared<http::response<http::empty_body>>(headerOnly(*full)), then);
    send(full, then);
  }

  void write(HttpResponse response, bool keep_alive) {
    sendResponse(response, keep_alive, [keep_alive](Session& self) {
      if (!keep_alive) return self.close();
      self.awaitRequest();
    });
  }

  // A refusal of the server's own, before any route: counted, answered, closed.
  void refuseAndClose(EarlyRefusal refusal) {
    server_.countRefusal(refusal.reason, refusal.response.status);
    answerAndClose(refusal.response);
  }

  // After a refused request the client may still be sending: answer, stop
  // sending, and read what comes (briefly) so the answer is not lost to a reset.
  void answerAndClose(const HttpResponse& response) {
    sendResponse(response, false, [](Session& self) {
      beast::error_code ignored;
      self.stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
      self.stream_.expires_after(kLingerTime);
      self.linger(0);
    });
  }

  void linger(std::size_t drained) {
    if (drained > kLingerBytes) return close();
    stream_.async_read_some(asio::buffer(discard_), [self = shared_from_this(), drained](beast::error_code error,
                                                                                          std::size_t bytes) {
      if (error) return self->close();
      self->linger(drained + bytes);
    });
  }

  // --- Server-Sent Events ---
  void startStream(const EventStreamRequest& request) {
    if (!server_.ledger.openStream(client_)) {
      server_.countRefusal("stream_limit", 429);
      return write(withRetryAfter(errorResponse(
                       429, "too_many_streams",
                       "too many event streams (at most " + std::to_string(options().max_streams_per_client) +
                           " per client address, " + std::to_string(options().max_streams) + " in all)")),
                   false);
    }
    streaming_ = true;
    stream_request_ = request;
    after_id_ = request.after_id;
    stream_ends_ = Clock::now() + options().max_stream_duration;
    text_ =
        "HTTP/1.1 200 OK\r\nServer: bondline\r\nContent-Type: text/event-stream\r\nCache-Control: no-store\r\n"
        "Connection: close\r\nX-Accel-Buffering: no\r\n\r\nretry: 1000\n\n";
    // The client sends nothing more; a completed read means it has gone.
    stream_.socket().async_read_some(asio::buffer(discard_), [self = shared_from_this()](beast::error_code, std::size_t) {
      self->close();
    });
    writeStream();
  }

  void writeStream() {
    // A reader that takes nothing for write_timeout (its buffers full) is dropped.
    stream_.expires_after(options().write_timeout);
    asio::async_write(stream_, asio::buffer(text_), [self = shared_from_this()](beast::error_code error, std::size_t) {
      if (error || self->closed_) return self->close();
      self->last_write_ = Clock::now();
      self->pump();
    });
  }

  void pump() {
    if (closed_) return;
    stream_.expires_never();
    if (Clock::now() >= stream_ends_) return finishStream();  // the client resumes with Last-Event-ID
    const EventPage page = server_.service.events(stream_request_.mission_id, after_id_, kEventsPerWrite);
    if (!page.events.empty()) {
      text_.clear();
      for (const MissionEvent& event : page.events) text_ += serverSentEvent(event);
      after_id_ = page.events.back().id;
      return writeStream();
    }
    if (!page.found || page.complete) return finishStream();
    if (Clock::now() - last_write_ >= options().heartbeat_interval) {
      text_ = ": keep-alive\n\n";
      return writeStream();
    }
    timer_.expires_after(options().event_poll_interval);
    timer_.async_wait([self = shared_from_this()](beast::error_code error) {
      if (error) return;
      self->pump();
    });
  }

  void finishStream() {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    close();
  }

  void close() {
    if (closed_) return;
    closed_ = true;
    timer_.cancel();
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
    stream_.close();
  }

  HttpServer::Implementation& server_;
  beast::tcp_stream stream_;
  asio::steady_timer timer_;
  const std::string client_;  // the source address
  const Admission admission_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  HttpRequest request_;
  bool head_ = false;
  std::size_t served_ = 0;
  Clock::time_point deadline_;
  std::array<char, 4096> discard_{};
  bool streaming_ = false;
  EventStreamRequest stream_request_;
  std::uint64_t after_id_ = 0;
  std::string text_;
  Clock::time_point last_write_ = Clock::now();
  Clock::time_point stream_ends_;
  bool closed_ = false;
};

}  // namespace

void HttpServer::Implementation::accept() {
  acceptor.async_accept(asio::make_strand(context), [this](beast::error_code error, tcp::socket socket) {
    if (error == asio::error::operation_aborted || !acceptor.is_open()) return;
    if (error) {
      // Out of descriptors or similar: try again shortly rather than spin.
      retry_timer.expires_after(std::chrono::milliseconds(50));
      retry_timer.async_wait([this](beast::error_code wait_error) {
        if (!wait_error) accept();
      });
      return;
    }
    beast::error_code peer_error;
    const tcp::endpoint peer = socket.remote_endpoint(peer_error);
    const std::string client = peer_error ? std::string("?") : peer.address().to_string();
    const Admission admission = ledger.admit(client);
    if (admission == Admission::refused) {
      countRefusal("connection_limit", 503);
      beast::error_code ignored;
      socket.non_blocking(true, ignored);
      socket.write_some(asio::buffer(busy_response), ignored);
      socket.shutdown(tcp::socket::shutdown_both, ignored);
      socket.close(ignored);
    } else {
      std::make_shared<Session>(*this, std::move(socket), client, admission)->start();
    }
    accept();
  });
}

HttpServer::HttpServer(std::unique_ptr<Implementation> implementation) : implementation_(std::move(implementation)) {}

HttpServer::~HttpServer() { stop(); }

Result<std::unique_ptr<HttpServer>, ApiCode> HttpServer::start(MissionService& service, const ServerOptions& options) {
  if (options.threads < 1 || options.threads > 64) return failure(ApiCode::invalid_option, "threads: must be within [1, 64]");
  if (options.max_connections < 1) return failure(ApiCode::invalid_option, "max_connections: must be >= 1");
  if (options.max_connections_per_client < 1) {
    return failure(ApiCode::invalid_option, "max_connections_per_client: must be >= 1");
  }
  if (options.max_streams < 1 || options.max_streams_per_client < 1) {
    return failure(ApiCode::invalid_option, "max_streams and max_streams_per_client: must be >= 1");
  }
  if (options.max_body_bytes < 1 || options.max_header_bytes < 256) {
    return failure(ApiCode::invalid_option, "max_body_bytes must be >= 1 and max_header_bytes >= 256");
  }
  using std::chrono::milliseconds;
  for (const milliseconds timeout : {options.read_timeout, options.idle_timeout, options.write_timeout,
                                     options.event_poll_interval, options.heartbeat_interval,
                                     options.max_stream_duration}) {
    if (timeout <= milliseconds(0)) return failure(ApiCode::invalid_option, "timeouts and intervals must be > 0");
  }
  beast::error_code error;
  const asio::ip::address address = asio::ip::make_address(options.address, error);
  if (error) return failure(ApiCode::invalid_option, "listen address '" + options.address + "': " + error.message());
  auto implementation = std::make_unique<Implementation>(service, options);
  tcp::acceptor& acceptor = implementation->acceptor;
  const tcp::endpoint endpoint(address, options.port);
  acceptor.open(endpoint.protocol(), error);
  if (!error) acceptor.set_option(asio::socket_base::reuse_address(true), error);
  if (!error) acceptor.bind(endpoint, error);
  if (!error) acceptor.listen(asio::socket_base::max_listen_connections, error);
  if (error) {
    return failure(ApiCode::cannot_listen, "cannot listen on " + options.address + ":" + std::to_string(options.port) +
                                               ": " + error.message());
  }
  implementation->accept();
  for (int i = 0; i < options.threads; ++i) {
    implementation->threads.emplace_back([context = &implementation->context] {
      for (;;) {
        try {
          context->run();
          return;
        } catch (const std::exception& failure) {
          // A handler must never take the server down; log and keep serving.
          logging::logger(logging::Component::api).error(std::string("a connection failed: ") + failure.what());
        }
      }
    });
  }
  return std::unique_ptr<HttpServer>(new HttpServer(std::move(implementation)));
}

std::uint16_t HttpServer::port() const {
  if (!implementation_) return 0;
  beast::error_code error;
  const tcp::endpoint endpoint = implementation_->acceptor.local_endpoint(error);
  return error ? 0 : endpoint.port();
}

std::size_t HttpServer::openConnections() const {
  return implementation_ ? implementation_->connections.load() : 0;
}

void HttpServer::stop() {
  if (!implementation_) return;
  implementation_->context.stop();
  for (std::thread& thread : implementation_->threads) thread.join();
  // Destroying the context destroys every session with its socket.
  implementation_.reset();
}

int runService(MissionService& service, const ServerOptions& options,
               const std::function<void(std::uint16_t port)>& on_listening, const std::function<bool()>& keep_running,
               const std::function<void(const std::string& reason)>& on_start_failure) {
  auto started = HttpServer::start(service, options);
  if (!started) {
    if (on_start_failure) {
      on_start_failure(started.message());
    } else {
      logging::logger(logging::Component::api).error("cannot start: " + started.message());
    }
    return 2;
  }
  std::unique_ptr<HttpServer> server = std::move(started.value());
  if (on_listening) on_listening(server->port());
  asio::io_context signal_context;
  asio::signal_set signals(signal_context, SIGINT, SIGTERM);
  bool signalled = false;
  signals.async_wait([&](const beast::error_code& error, int) {
    if (!error) signalled = true;
  });
  while (!signalled && (!keep_running || keep_running())) {
    signal_context.run_for(std::chrono::milliseconds(100));
  }
  signals.cancel();
  server->stop();
  return 0;
}

Status<ApiCode> parseListenAddress(const std::string& text, ServerOptions& options) {
  std::string host = "127.0.0.1";
  std::string port_text = text;
  if (const std::size_t colon = text.rfind(':'); colon != std::string::npos) {
    host = text.substr(0, colon);
    port_text = text.substr(colon + 1);
    if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
    if (host.empty()) host = "127.0.0.1";
  }
  if (port_text.empty() || port_text.size() > 5 ||
      port_text.find_first_not_of("0123456789") != std::string::npos || std::stoul(port_text) > 65535) {
    return failure(ApiCode::invalid_option, "--listen '" + text + "': the port must be a number within [0, 65535]");
  }
  beast::error_code error;
  asio::ip::make_address(host, error);
  if (error) return failure(ApiCode::invalid_option, "--listen '" + text + "': '" + host + "' is not an IP address");
  options.address = host;
  options.port = static_cast<std::uint16_t>(std::stoul(port_text));
  return {};
}

std::string openApiDocument() { return std::string(embedded::embeddedFile("openapi")); }

}  // namespace bondline::api
