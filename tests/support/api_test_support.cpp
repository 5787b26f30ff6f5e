#include "api_test_support.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

namespace bondline::testing {

api::ServerOptions testServerOptions() {
  api::ServerOptions options;
  options.port = 0;
  options.threads = 2;
  options.read_timeout = std::chrono::milliseconds(400);
  options.idle_timeout = std::chrono::milliseconds(600);
  options.write_timeout = std::chrono::milliseconds(1000);
  options.event_poll_interval = std::chrono::milliseconds(10);
  options.heartbeat_interval = std::chrono::milliseconds(200);
  return options;
}

ServedFake::ServedFake(api::ServerOptions options) {
  auto started = api::HttpServer::start(service, options);
  if (!started) throw std::runtime_error(started.message());
  server = std::move(started.value());
  port = server->port();
}

ServedFake::~ServedFake() { server->stop(); }

api::HttpClient ServedFake::client(const std::string& token) const {
  api::ClientOptions options;
  options.port = port;
  options.bearer_token = token;
  options.timeout = std::chrono::milliseconds(3000);
  return api::HttpClient(options);
}

api::ClientResponse ServedFake::post(const std::string& target, const nlohmann::json& body,
                                     const std::string& token) const {
  return client(token).request("POST", target, body.is_null() ? std::string() : body.dump());
}

api::ClientResponse ServedFake::get(const std::string& target) const { return client().request("GET", target); }

nlohmann::json validMissionRequest() {
  return {{"site", "pier-wall"}, {"force_n", 5.0}, {"cure_s", 30.0}, {"worklife_s", 600.0}, {"sensor", "accelerometer"}};
}

nlohmann::json bodyOf(const api::ClientResponse& response) {
  const nlohmann::json body = nlohmann::json::parse(response.body, nullptr, false);
  return body.is_discarded() ? nlohmann::json() : body;
}

std::vector<std::string> fieldErrors(const api::ClientResponse& response) {
  std::vector<std::string> list;
  const nlohmann::json body = bodyOf(response);
  if (!body.is_object() || !body.contains("fields")) return list;
  for (const auto& field : body["fields"]) {
    list.push_back(field.value("field", "") + ": " + field.value("reason", ""));
  }
  return list;
}

namespace {

// Connects `socket` to 127.0.0.1:`port`; closes it and gives -1 when that fails.
int connectToLoopback(int socket, std::uint16_t port) {
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(port);
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(socket, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    ::close(socket);
    return -1;
  }
  return socket;
}

}  // namespace

int connectLoopback(std::uint16_t port) {
  const int socket = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (socket < 0) return -1;
  return connectToLoopback(socket, port);
}

int connectLoopbackFrom(std::uint16_t port, const std::string& source_address) {
  const int socket = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (socket < 0) return -1;
  sockaddr_in source{};
  source.sin_family = AF_INET;
  if (::inet_pton(AF_INET, source_address.c_str(), &source.sin_addr) != 1 ||
      ::bind(socket, reinterpret_cast<const sockaddr*>(&source), sizeof source) != 0) {
    ::close(socket);
    return -1;
  }
  return connectToLoopback(socket, port);
}

bool sendAll(int socket, const std::string& bytes) {
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t written = ::send(socket, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (written <= 0) return false;
    sent += static_cast<std::size_t>(written);
  }
  return true;
}

std::string readUntilClosed(int socket, std::chrono::milliseconds timeout, bool* closed) {
  std::string received;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  if (closed) *closed = false;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return received;
    pollfd wait{socket, POLLIN, 0};
    if (::poll(&wait, 1, static_cast<int>(left.count())) <= 0) return received;
    char chunk[4096];
    const ssize_t got = ::recv(socket, chunk, sizeof chunk, 0);
    if (got <= 0) {
      if (closed) *closed = true;
      return received;
    }
    received.append(chunk, static_cast<std::size_t>(got));
  }
}

std::string exchangeRaw(std::uint16_t port, const std::string& bytes, std::chrono::milliseconds timeout,
                        bool shut_write) {
  const int socket = connectLoopback(port);
  if (socket < 0) return {};
  sendAll(socket, bytes);
  if (shut_write) ::shutdown(socket, SHUT_WR);
  std::string received = readUntilClosed(socket, timeout);
  ::close(socket);
  return received;
}

int statusOf(const std::string& raw_response) {
  if (raw_response.rfind("HTTP/1.", 0) != 0 || raw_response.size() < 12) return 0;
  return std::atoi(raw_response.substr(9, 3).c_str());
}

}  // namespace bondline::testing
