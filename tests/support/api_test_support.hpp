#pragma once
// Shared pieces of the API tests: a server on a free loopback port backed by
// the in-memory fake, a client for it, and raw sockets for the bytes no proper
// client would send (oversized headers, slow writers, garbage).
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "bondline/api/http_client.hpp"
#include "bondline/api/http_server.hpp"
#include "support/fake_mission_service.hpp"

namespace bondline::testing {

// Timeouts short enough for tests to watch them work.
api::ServerOptions testServerOptions();

struct ServedFake {
  explicit ServedFake(api::ServerOptions options = testServerOptions());
  ~ServedFake();
  api::HttpClient client(const std::string& token = {}) const;
  api::ClientResponse post(const std::string& target, const nlohmann::json& body, const std::string& token = {}) const;
  api::ClientResponse get(const std::string& target) const;

  FakeMissionService service;
  std::unique_ptr<api::HttpServer> server;
  std::uint16_t port = 0;
};

// A valid POST /v1/missions body.
nlohmann::json validMissionRequest();
// The body parsed (null when it is not JSON).
nlohmann::json bodyOf(const api::ClientResponse& response);
// "field: reason" for every entry of an error body's "fields".
std::vector<std::string> fieldErrors(const api::ClientResponse& response);

// --- raw sockets on 127.0.0.1 ---
int connectLoopback(std::uint16_t port);  // -1 on failure
// To 127.0.0.1 from another loopback source address (e.g. "127.0.0.2"): a
// second client as the server tells clients apart. -1 on failure.
int connectLoopbackFrom(std::uint16_t port, const std::string& source_address);
bool sendAll(int socket, const std::string& bytes);
// Reads until the peer closes or `timeout` passes; `closed` tells which.
std::string readUntilClosed(int socket, std::chrono::milliseconds timeout, bool* closed = nullptr);
// Sends the bytes, shuts the sending side if asked, returns all the server sent.
std::string exchangeRaw(std::uint16_t port, const std::string& bytes,
                        std::chrono::milliseconds timeout = std::chrono::milliseconds(3000), bool shut_write = false);
// The status code of the first response in raw bytes; 0 if none.
int statusOf(const std::string& raw_response);

}  // namespace bondline::testing
