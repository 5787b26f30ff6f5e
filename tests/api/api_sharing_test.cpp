// One client must not lock out the others (issue 15), on real sockets: each
// source address gets a share of the connections, capacity beyond the caps is
// kept for health and the token holder, a new connection that sends nothing
// is closed at the read timeout, streams are capped per client and end after
// their maximum duration. Other clients come from other loopback source
// addresses (127.0.0.2, ...), all to 127.0.0.1.
#include <gmock/gmock.h>
#include <unistd.h>

#include <thread>

#include "support/api_test_support.hpp"

namespace bondline::testing {
namespace {

using ::testing::HasSubstr;
using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

double millisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Connections that send nothing, held until the end of the test.
struct HeldConnections {
  ~HeldConnections() {
    for (const int socket : sockets) ::close(socket);
  }
  void open(std::uint16_t port, const std::string& source, int count) {
    for (int i = 0; i < count; ++i) {
      const int socket = connectLoopbackFrom(port, source);
      ASSERT_GE(socket, 0) << source;
      sockets.push_back(socket);
    }
  }
  std::vector<int> sockets;
};

void waitForConnections(const ServedFake& fake, std::size_t count) {
  const auto deadline = Clock::now() + milliseconds(3000);
  // Exactly: a closed request's session may take a moment to go.
  while (fake.server->openConnections() != count && Clock::now() < deadline) std::this_thread::sleep_for(milliseconds(5));
  ASSERT_EQ(fake.server->openConnections(), count);
}

// One request from `source` on a new connection; the raw answer.
std::string requestFrom(std::uint16_t port, const std::string& source, const std::string& request) {
  const int socket = connectLoopbackFrom(port, source);
  if (socket < 0) return {};
  sendAll(socket, request);
  const std::string answer = readUntilClosed(socket, milliseconds(2000));
  ::close(socket);
  return answer;
}

std::string get(const std::string& target, const std::string& extra = {}) {
  return "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n" + extra + "\r\n";
}

std::string postMission(const std::string& extra = {}) {
  const std::string body = validMissionRequest().dump();
  return "POST /v1/missions HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\nContent-Type: application/json\r\n" +
         extra + "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
}

api::ServerOptions sharedOptions() {
  api::ServerOptions options = testServerOptions();
  options.max_connections = 8;
  options.max_connections_per_client = 3;
  options.reserved_connections = 8;  // 2 per address
  options.read_timeout = milliseconds(5000);  // the held connections stay for the test
  options.idle_timeout = milliseconds(5000);
  options.bearer_token = "s3cret";
  return options;
}

TEST(ApiSharing, ASourceAddressGetsItsShareAndTheOthersAreServed) {
  ServedFake fake(sharedOptions());
  HeldConnections hog;
  hog.open(fake.port, "127.0.0.2", 3);
  waitForConnections(fake, 3);
  // Another client is served in full: reads and writes.
  EXPECT_EQ(statusOf(requestFrom(fake.port, "127.0.0.1", get("/v1/missions"))), 200);
  EXPECT_EQ(statusOf(requestFrom(fake.port, "127.0.0.1", postMission("Authorization: Bearer s3cret\r\n"))), 201);
  // The hog's next connection is over its share: only health and the token holder.
  const std::string refused = requestFrom(fake.port, "127.0.0.2", get("/v1/missions"));
  EXPECT_EQ(statusOf(refused), 503) << refused;
  EXPECT_THAT(refused, HasSubstr("Retry-After: 1"));
  EXPECT_THAT(refused, HasSubstr("only GET /v1/health and the token holder"));
  EXPECT_EQ(statusOf(requestFrom(fake.port, "127.0.0.2", get("/v1/health"))), 200);
  EXPECT_EQ(statusOf(requestFrom(fake.port, "127.0.0.2", postMission("Authorization: Bearer s3cret\r\n"))), 201);
  EXPECT_EQ(statusOf(requestFrom(fake.port, "127.0.0.2", postMission())), 503);
  EXPECT_EQ(fake.service.missionCount(), 2u);
}

TEST(ApiSharing, WhenEveryConnectionIsTakenHealthAndTheTokenHolderStillGetThrough) {
  ServedFake fake(sharedOptions());
  HeldConnections crowd;
  crowd.open(fake.port, "127.0.0.2", 3);
  crowd.open(fake.port, "127.0.0.3", 3);
  crowd.open(fake.port, "127.0.0.4", 2);
  waitForConnections(fake, 8);  // max_connections
  EXPECT_EQ(statusOf(requestFrom(fake.port, "127.0.0.1", get("/v1/missions"))), 503);
  EXPECT_EQ(statusOf(requestFrom(fake.port, "127.0.0.1", get("/v1/health"))), 200);
  EXPECT_EQ(statusOf(requestFrom(fake.port, "127.0.0.1", get("/v1/missions", "Authorization: Bearer s3cret\r\n"))), 200);
  // One address takes at most a quarter of the reserve (2 of 8).
  HeldConnections reserve;
  reserve.open(fake.port, "127.0.0.5", 2);
  waitForConnections(fake, 10);
  EXPECT_EQ(statusOf(requestFrom(fake.port, "127.0.0.5", get("/v1/health"))), 503);
  EXPECT_EQ(statusOf(requestFrom(fake.port, "127.0.0.1", get("/v1/health"))), 200);
  // The reserve taken in full: a plain 503 and close, for everyone.
  waitForConnections(fake, 10);
  reserve.open(fake.port, "127.0.0.6", 2);
  reserve.open(fake.port, "127.0.0.7", 2);
  reserve.open(fake.port, "127.0.0.8", 2);
  waitForConnections(fake, 16);
  const std::string full = requestFrom(fake.port, "127.0.0.1", get("/v1/health"));
  EXPECT_EQ(statusOf(full), 503);
  EXPECT_THAT(full, HasSubstr("Retry-After: 1"));
}

TEST(ApiSharing, ANewConnectionThatSendsNothingIsClosedAtTheReadTimeout) {
  api::ServerOptions options = testServerOptions();
  options.read_timeout = milliseconds(300);
  options.idle_timeout = milliseconds(5000);
  ServedFake fake(options);
  const int silent = connectLoopback(fake.port);
  ASSERT_GE(silent, 0);
  const Clock::time_point start = Clock::now();
  bool closed = false;
  readUntilClosed(silent, milliseconds(4000), &closed);
  ::close(silent);
  EXPECT_TRUE(closed);
  EXPECT_GT(millisecondsSince(start), 250.0);
  EXPECT_LT(millisecondsSince(start), 2000.0) << "closed at the read timeout (300 ms), not the idle one (5 s)";
}

TEST(ApiSharing, StreamsAreCappedPerClientAndFreedWhenOneEnds) {
  api::ServerOptions options = testServerOptions();
  options.max_streams_per_client = 2;
  ServedFake fake(options);
  const std::string open_stream = "GET /v1/events HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  std::vector<int> streams;
  for (int i = 0; i < 2; ++i) {
    streams.push_back(connectLoopback(fake.port));
    ASSERT_TRUE(sendAll(streams.back(), open_stream));
    EXPECT_EQ(statusOf(readUntilClosed(streams.back(), milliseconds(300))), 200);
  }
  const std::string third = exchangeRaw(fake.port, open_stream, milliseconds(1500));
  EXPECT_EQ(statusOf(third), 429) << third;
  EXPECT_THAT(third, HasSubstr("Retry-After: 1"));
  EXPECT_THAT(third, HasSubstr("at most 2 per client address"));
  // Another address still gets one.
  const int other = connectLoopbackFrom(fake.port, "127.0.0.2");
  ASSERT_TRUE(sendAll(other, open_stream));
  EXPECT_EQ(statusOf(readUntilClosed(other, milliseconds(300))), 200);
  ::close(other);
  // One ends: its place is free again.
  ::close(streams.back());
  streams.pop_back();
  const auto deadline = Clock::now() + milliseconds(3000);
  int status = 0;
  while (Clock::now() < deadline) {
    const int again = connectLoopback(fake.port);
    sendAll(again, open_stream);
    status = statusOf(readUntilClosed(again, milliseconds(200)));
    ::close(again);
    if (status == 200) break;
    std::this_thread::sleep_for(milliseconds(20));
  }
  EXPECT_EQ(status, 200);
  for (const int socket : streams) ::close(socket);
}

TEST(ApiSharing, AStreamSendsKeepAlivesAtItsIntervalAndEndsAfterItsMaximumDuration) {
  api::ServerOptions options = testServerOptions();
  options.heartbeat_interval = milliseconds(100);
  options.max_stream_duration = milliseconds(700);
  ServedFake fake(options);
  const int socket = connectLoopback(fake.port);
  ASSERT_TRUE(sendAll(socket, "GET /v1/events HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"));
  const Clock::time_point start = Clock::now();
  bool closed = false;
  const std::string received = readUntilClosed(socket, milliseconds(4000), &closed);
  const double lasted_ms = millisecondsSince(start);
  ::close(socket);
  EXPECT_TRUE(closed) << "the server ends the stream";
  EXPECT_GT(lasted_ms, 600.0);
  EXPECT_LT(lasted_ms, 2500.0);
  std::size_t keep_alives = 0;
  for (std::size_t at = received.find(": keep-alive"); at != std::string::npos; at = received.find(": keep-alive", at + 1)) {
    ++keep_alives;
  }
  // One per 100 ms of silence over 700 ms: about 6; at least 3 under load.
  EXPECT_GE(keep_alives, 3u) << received;
  EXPECT_LE(keep_alives, 8u) << received;
}

TEST(ApiSharing, LimitsThatMakeNoSenseAreRefused) {
  FakeMissionService service;
  api::ServerOptions options = testServerOptions();
  options.max_connections_per_client = 0;
  EXPECT_FALSE(api::HttpServer::start(service, options));
  options = testServerOptions();
  options.max_streams_per_client = 0;
  EXPECT_FALSE(api::HttpServer::start(service, options));
  options = testServerOptions();
  options.max_stream_duration = milliseconds(0);
  EXPECT_FALSE(api::HttpServer::start(service, options));
}

}  // namespace
}  // namespace bondline::testing
