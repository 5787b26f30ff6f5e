// The refusals the server answers itself before any route (issue 15: they were
// not counted in the metrics), on real sockets: each one reaches the server's
// on_refusal hook once, with its reason and the status the client got. And
// replayConnection, the fuzzer's model of a connection (request_reader.hpp),
// answers byte sequences with the statuses the real server sends for them.
#include <gmock/gmock.h>
#include <sys/socket.h>
#include <unistd.h>

#include <mutex>
#include <thread>

#include "bondline/api/request_reader.hpp"
#include "support/api_test_support.hpp"

namespace bondline::testing {
namespace {

using std::chrono::milliseconds;

// What the server reported through on_refusal.
class RefusalLog {
 public:
  void add(const api::RefusalRecord& refusal) {
    std::lock_guard lock(mutex_);
    records_.push_back(refusal);
  }
  std::vector<api::RefusalRecord> take() {
    std::lock_guard lock(mutex_);
    return std::exchange(records_, {});
  }

 private:
  std::mutex mutex_;
  std::vector<api::RefusalRecord> records_;
};

api::ServerOptions reportingTo(RefusalLog& log, api::ServerOptions options = testServerOptions()) {
  options.on_refusal = [&log](const api::RefusalRecord& refusal) { log.add(refusal); };
  return options;
}

struct Refused {
  std::string name;
  std::string bytes;
  std::string reason;
  int status;
};

std::vector<Refused> refusedRequests() {
  const std::string json_post = "POST /v1/missions HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n";
  return {
      {"no Host", "GET /v1/health HTTP/1.1\r\n\r\n", "host_missing", 400},
      {"two Hosts", "GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\nHost: 127.0.0.1\r\n\r\n", "host_repeated", 400},
      {"a Host that is no host", "GET /v1/health HTTP/1.1\r\nHost: a b\r\n\r\n", "host_invalid", 400},
      {"another server's Host", "GET /v1/health HTTP/1.1\r\nHost: rebound.example\r\n\r\n", "host_not_allowed", 421},
      {"an ftp target", "GET ftp://127.0.0.1/v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n", "target_invalid", 400},
      {"two Content-Types", json_post + "Content-Type: application/json\r\nContent-Length: 2\r\n\r\n{}",
       "content_type_repeated", 400},
      {"gzip coding", json_post + "Transfer-Encoding: gzip, chunked\r\n\r\n0\r\n\r\n", "transfer_coding_unsupported",
       501},
      {"chunked twice", json_post + "Transfer-Encoding: chunked, chunked\r\n\r\n0\r\n\r\n", "transfer_coding_invalid",
       400},
      {"12 KiB of headers", "GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Pad: " + std::string(12 * 1024, 'a') +
                                "\r\n\r\n",
       "header_too_large", 431},
      {"a body over the limit", json_post + "Content-Length: 100000\r\n\r\n{", "body_too_large", 413},
      {"not HTTP", "HELLO THERE\r\n\r\n", "malformed", 400},
  };
}

TEST(ApiRefusals, EachRefusalBeforeAnyRouteIsReportedOnceWithItsReasonAndStatus) {
  RefusalLog log;
  ServedFake fake(reportingTo(log));
  for (const Refused& refused : refusedRequests()) {
    const std::string answer = exchangeRaw(fake.port, refused.bytes);
    EXPECT_EQ(statusOf(answer), refused.status) << refused.name << "\n" << answer;
    const std::vector<api::RefusalRecord> records = log.take();
    ASSERT_EQ(records.size(), 1u) << refused.name;
    EXPECT_EQ(records[0].reason, refused.reason) << refused.name;
    EXPECT_EQ(records[0].status, refused.status) << refused.name;
  }
  // What a route answers is the router's to count (on_request), not a refusal.
  EXPECT_EQ(statusOf(exchangeRaw(fake.port, "GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n")),
            200);
  EXPECT_EQ(statusOf(exchangeRaw(fake.port, "GET /v1/nothing HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n")),
            404);
  EXPECT_TRUE(log.take().empty());
}

// A connection holding an event stream, once its header arrived; -1 on failure.
int openStream(std::uint16_t port) {
  const int socket = connectLoopback(port);
  if (socket < 0 || !sendAll(socket, "GET /v1/events HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n")) return -1;
  std::string header;
  char chunk[512];
  for (int i = 0; i < 200 && header.find("\r\n\r\n") == std::string::npos; ++i) {
    const ssize_t got = ::recv(socket, chunk, sizeof chunk, MSG_DONTWAIT);
    if (got > 0) header.append(chunk, static_cast<std::size_t>(got));
    std::this_thread::sleep_for(milliseconds(10));
  }
  if (statusOf(header) == 200) return socket;
  ::close(socket);
  return -1;
}

void waitForConnections(const ServedFake& fake, std::size_t count) {
  const auto deadline = std::chrono::steady_clock::now() + milliseconds(3000);
  while (fake.server->openConnections() != count && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(milliseconds(5));
  }
  ASSERT_EQ(fake.server->openConnections(), count);
}

TEST(ApiRefusals, ConnectionsOverTheCapsAndStreamsOverTheirsAreReported) {
  RefusalLog log;
  api::ServerOptions options = reportingTo(log);
  options.max_connections = 1;
  options.max_connections_per_client = 1;
  options.reserved_connections = 1;
  options.max_streams_per_client = 1;
  ServedFake fake(options);
  const int stream = openStream(fake.port);
  ASSERT_GE(stream, 0);

  // The second connection is admitted to the reserve: health and the token holder only.
  const std::string reserved = exchangeRaw(fake.port, "GET /v1/missions HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
  EXPECT_EQ(statusOf(reserved), 503) << reserved;
  std::vector<api::RefusalRecord> records = log.take();
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].reason, "reserved_only");
  EXPECT_EQ(records[0].status, 503);

  // With the reserve taken too, the next connection is turned away at accept.
  waitForConnections(fake, 1);
  const int in_reserve = connectLoopback(fake.port);
  ASSERT_GE(in_reserve, 0);
  waitForConnections(fake, 2);
  const std::string busy = exchangeRaw(fake.port, "GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
  EXPECT_EQ(statusOf(busy), 503) << busy;
  records = log.take();
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].reason, "connection_limit");
  EXPECT_EQ(records[0].status, 503);
  ::close(in_reserve);
  ::close(stream);

  // Streams: one per client address; a second one gets 429.
  api::ServerOptions stream_options = reportingTo(log);
  stream_options.max_streams_per_client = 1;
  ServedFake streams(stream_options);
  const int first = openStream(streams.port);
  ASSERT_GE(first, 0);
  const std::string second = exchangeRaw(streams.port, "GET /v1/events HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
  EXPECT_EQ(statusOf(second), 429) << second;
  records = log.take();
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].reason, "stream_limit");
  EXPECT_EQ(records[0].status, 429);
  ::close(first);
}

// The fuzzer's model of a connection against the real server: the same
// statuses, and the same reasons as the hook reported.
TEST(ReplayConnection, AnswersAsTheServerDoes) {
  RefusalLog log;
  ServedFake fake(reportingTo(log));
  api::Router router(fake.service, api::RouterOptions{});
  const api::ReadLimits limits;
  const api::FramingPolicy policy{api::defaultAllowedHosts("127.0.0.1")};
  for (const Refused& refused : refusedRequests()) {
    const api::ConnectionReplay replay = api::replayConnection(refused.bytes, router, limits, policy);
    ASSERT_EQ(replay.responses.size(), 1u) << refused.name;
    EXPECT_EQ(replay.responses[0].status, statusOf(exchangeRaw(fake.port, refused.bytes))) << refused.name;
    EXPECT_EQ(replay.refusal, std::optional<std::string>(refused.reason)) << refused.name;
    EXPECT_TRUE(replay.closed) << refused.name;
  }
}

TEST(ReplayConnection, ReadsPipelinedRequestsUntilOneClosesAndKeepsAnIncompleteOne) {
  FakeMissionService service;
  api::Router router(service, api::RouterOptions{});
  const api::FramingPolicy policy{api::defaultAllowedHosts("127.0.0.1")};
  const std::string health = "GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  const std::string body = validMissionRequest().dump();
  const std::string post = "POST /v1/missions HTTP/1.1\r\nHost: localhost\r\nContent-Type: application/json\r\n"
                           "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
  const std::string closing = "HEAD /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
  const api::ConnectionReplay replay = api::replayConnection(health + post + closing + health, router, {}, policy);
  ASSERT_EQ(replay.responses.size(), 3u);
  EXPECT_EQ(replay.responses[0].status, 200);
  EXPECT_EQ(replay.responses[1].status, 201);
  EXPECT_EQ(replay.responses[2].status, 200);
  EXPECT_TRUE(replay.responses[2].body.empty()) << "HEAD: no body";
  EXPECT_TRUE(replay.closed);
  EXPECT_FALSE(replay.refusal);
  EXPECT_EQ(service.missionCount(), 1u);

  const std::string cut = post.substr(0, post.size() - 3);
  const api::ConnectionReplay incomplete = api::replayConnection(health + cut, router, {}, policy);
  ASSERT_EQ(incomplete.responses.size(), 1u);
  EXPECT_EQ(incomplete.unread_bytes, cut.size());
  EXPECT_FALSE(incomplete.closed);
  EXPECT_EQ(service.missionCount(), 1u) << "an incomplete request creates nothing";
}

}  // namespace
}  // namespace bondline::testing
