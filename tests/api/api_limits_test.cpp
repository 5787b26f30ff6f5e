// One client's behaviour never stops the server from serving the others:
// slow and idle connections time out, the connection cap answers 503,
// garbage is answered or dropped, and concurrent clients all get served.
#include <gmock/gmock.h>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <set>
#include <thread>

#include "support/api_test_support.hpp"
#include "bondline/core/random.hpp"

namespace bondline::testing {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;
using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

double millisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

TEST(ApiLimits, SlowClientDoesNotBlockAnotherAndIsCutOffAtTheReadTimeout) {
  // GIVEN a client that sends half a request and stalls (read timeout 400 ms)
  ServedFake fake;
  const int slow = connectLoopback(fake.port);
  ASSERT_GE(slow, 0);
  ASSERT_TRUE(sendAll(slow, "POST /v1/missions HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Le"));
  const Clock::time_point stalled_at = Clock::now();
  // WHEN another client works meanwhile
  double slowest_ms = 0.0;
  for (int i = 0; i < 30; ++i) {
    const Clock::time_point start = Clock::now();
    ASSERT_EQ(fake.get("/v1/health").status, 200);
    slowest_ms = std::max(slowest_ms, millisecondsSince(start));
  }
  // THEN it is served at once, and the stalled one is closed after about the timeout
  EXPECT_LT(slowest_ms, 200.0);
  bool closed = false;
  const std::string answer = readUntilClosed(slow, milliseconds(3000), &closed);
  ::close(slow);
  EXPECT_TRUE(closed);
  EXPECT_TRUE(answer.empty()) << answer;
  EXPECT_GT(millisecondsSince(stalled_at), 350.0);
  EXPECT_LT(millisecondsSince(stalled_at), 2000.0);
}

TEST(ApiLimits, TrickleOfBytesDoesNotExtendTheReadDeadline) {
  ServedFake fake;
  const int slow = connectLoopback(fake.port);
  ASSERT_GE(slow, 0);
  const Clock::time_point start = Clock::now();
  bool alive = true;
  // One header byte every 50 ms would take 4 s; the whole request must come within 400 ms.
  for (const char c : std::string("GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa\r\n\r\n")) {
    if (!sendAll(slow, std::string(1, c))) {
      alive = false;
      break;
    }
    bool closed = false;
    readUntilClosed(slow, milliseconds(50), &closed);
    if (closed) {
      alive = false;
      break;
    }
  }
  ::close(slow);
  EXPECT_FALSE(alive);
  EXPECT_LT(millisecondsSince(start), 1500.0);
}

TEST(ApiLimits, IdleKeptAliveConnectionIsClosedAfterTheIdleTimeout) {
  ServedFake fake;
  const int socket = connectLoopback(fake.port);
  ASSERT_GE(socket, 0);
  ASSERT_TRUE(sendAll(socket, "GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"));
  const Clock::time_point start = Clock::now();
  bool closed = false;
  const std::string answer = readUntilClosed(socket, milliseconds(3000), &closed);
  ::close(socket);
  EXPECT_EQ(statusOf(answer), 200);
  EXPECT_TRUE(closed);
  EXPECT_GT(millisecondsSince(start), 500.0);  // idle timeout 600 ms
  EXPECT_LT(millisecondsSince(start), 2000.0);
}

TEST(ApiLimits, PipelinedRequestsAndExpectContinueAreServed) {
  ServedFake fake;
  const std::string two = "GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\nGET /v1/fleet HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
  const std::string answers = exchangeRaw(fake.port, two);
  EXPECT_EQ(statusOf(answers), 200);
  EXPECT_THAT(answers.substr(20), HasSubstr("HTTP/1.1 200"));
  EXPECT_THAT(answers, HasSubstr("\"vehicles\""));

  const int socket = connectLoopback(fake.port);
  const std::string body = validMissionRequest().dump();
  ASSERT_TRUE(sendAll(socket, "POST /v1/missions HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                              "Expect: 100-continue\r\nConnection: close\r\nContent-Length: " +
                                  std::to_string(body.size()) + "\r\n\r\n"));
  const std::string interim = readUntilClosed(socket, milliseconds(300));
  EXPECT_EQ(statusOf(interim), 100);
  ASSERT_TRUE(sendAll(socket, body));
  const std::string final_answer = readUntilClosed(socket, milliseconds(2000));
  ::close(socket);
  EXPECT_EQ(statusOf(final_answer), 201) << final_answer;
}

TEST(ApiLimits, StreamReaderThatStopsReadingIsDroppedAtTheWriteTimeout) {
  // GIVEN an event stream whose client never reads, with a small receive window
  ServedFake fake;
  const int stalled = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const int small = 4096;
  ::setsockopt(stalled, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(fake.port);
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(stalled, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);
  ASSERT_TRUE(sendAll(stalled, "GET /v1/events HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"));
  // WHEN far more events arrive than the socket buffers hold
  for (int i = 0; i < 40; ++i) fake.service.emitServiceEvents(2000);
  // THEN other clients are served at once, and the stalled stream is let go
  // about a write timeout (1 s) after its buffers filled
  const Clock::time_point start = Clock::now();
  for (int i = 0; i < 20; ++i) ASSERT_EQ(fake.get("/v1/health").status, 200);
  EXPECT_LT(millisecondsSince(start), 1000.0);
  const auto deadline = Clock::now() + milliseconds(5000);
  while (fake.server->openConnections() > 0 && Clock::now() < deadline) std::this_thread::sleep_for(milliseconds(20));
  EXPECT_EQ(fake.server->openConnections(), 0u);
  ::close(stalled);
}

TEST(ApiLimits, ConnectionsOverTheCapAre503AndTheCapFreesUp) {
  api::ServerOptions options = testServerOptions();
  options.max_connections = 4;
  options.reserved_connections = 0;  // no room kept for health (api_sharing_test.cpp has that)
  options.read_timeout = milliseconds(5000);
  options.idle_timeout = milliseconds(5000);
  ServedFake fake(options);
  std::vector<int> held;
  for (int i = 0; i < 4; ++i) {
    held.push_back(connectLoopback(fake.port));
    ASSERT_GE(held.back(), 0);
  }
  const auto deadline = Clock::now() + milliseconds(2000);
  while (fake.server->openConnections() < 4 && Clock::now() < deadline) std::this_thread::sleep_for(milliseconds(5));
  const std::string refused = exchangeRaw(fake.port, "GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
  EXPECT_EQ(statusOf(refused), 503);
  EXPECT_THAT(refused, HasSubstr("Retry-After: 1"));
  ::close(held.back());
  held.pop_back();
  const auto freed = Clock::now() + milliseconds(2000);
  while (fake.server->openConnections() > 3 && Clock::now() < freed) std::this_thread::sleep_for(milliseconds(5));
  EXPECT_EQ(fake.get("/v1/health").status, 200);
  for (const int socket : held) ::close(socket);
}

TEST(ApiLimits, RandomGarbageNeverStopsTheServer) {
  ServedFake fake;
  RandomStream random(11, "http-garbage");
  for (int i = 0; i < 60; ++i) {
    std::string bytes;
    const int length = 1 + static_cast<int>(random.uniform(0.0, 3000.0));
    if (i % 3 == 0) bytes = "POST /v1/missions HTTP/1.1\r\nHost: 127.0.0.1\r\n";  // a plausible start, then noise
    for (int k = 0; k < length; ++k) bytes.push_back(static_cast<char>(random.nextRaw() & 0xFF));
    const std::string answer = exchangeRaw(fake.port, bytes, milliseconds(1500), true);
    if (!answer.empty()) {
      EXPECT_GE(statusOf(answer), 400) << i;
    }
  }
  EXPECT_EQ(fake.get("/v1/health").status, 200);
  EXPECT_EQ(fake.service.missionCount(), 0u);
}

TEST(ApiLimits, ConcurrentClientsAreAllServed) {
  ServedFake fake;
  constexpr int kThreads = 8;
  constexpr int kSubmitsEach = 25;
  std::atomic<int> failures{0};
  std::vector<std::thread> threads;
  std::mutex ids_mutex;
  std::set<std::string> ids;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&] {
      const api::HttpClient client = fake.client();
      for (int i = 0; i < kSubmitsEach; ++i) {
        const api::ClientResponse created = client.request("POST", "/v1/missions", validMissionRequest().dump());
        if (created.status != 201) {
          ++failures;
          continue;
        }
        const std::string id = bodyOf(created)["id"];
        {
          std::lock_guard lock(ids_mutex);
          ids.insert(id);
        }
        if (client.request("GET", "/v1/missions/" + id).status != 200) ++failures;
        if (client.request("GET", "/v1/missions?state=queued").status != 200) ++failures;
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_EQ(ids.size(), static_cast<std::size_t>(kThreads * kSubmitsEach));
  EXPECT_EQ(fake.service.missionCount(), static_cast<std::size_t>(kThreads * kSubmitsEach));
}

TEST(ApiLimits, ListenAddressesAreParsedAndLoopbackIsTheDefault) {
  api::ServerOptions options;
  EXPECT_EQ(options.address, "127.0.0.1");
  ASSERT_TRUE(api::parseListenAddress("127.0.0.1:9090", options));
  EXPECT_EQ(options.port, 9090);
  ASSERT_TRUE(api::parseListenAddress(":7000", options));
  EXPECT_EQ(options.address, "127.0.0.1");
  ASSERT_TRUE(api::parseListenAddress("[::1]:7001", options));
  EXPECT_EQ(options.address, "::1");
  EXPECT_FALSE(api::parseListenAddress("127.0.0.1:99999", options));
  EXPECT_FALSE(api::parseListenAddress("bridge:80", options));
  api::ClientOptions client;
  ASSERT_TRUE(api::parseServerAddress("http://127.0.0.1:8123/", client));
  EXPECT_EQ(client.port, 8123);
  EXPECT_FALSE(api::parseServerAddress("https://127.0.0.1:8123", client));
}

}  // namespace
}  // namespace bondline::testing
