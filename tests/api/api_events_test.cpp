// Server-Sent Events over real sockets: ids strictly increase, a client that
// drops and comes back with Last-Event-ID gets every later event exactly once,
// and a mission's stream ends with the mission.
#include <gmock/gmock.h>

#include <atomic>
#include <thread>

#include "support/api_test_support.hpp"
#include "bondline/core/random.hpp"

namespace bondline::testing {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using nlohmann::json;
using std::chrono::milliseconds;

TEST(ApiEvents, GlobalStreamResumesWithoutGapsOrDuplicatesWhileEventsArrive) {
  // GIVEN a producer adding 400 events in bursts while a client reads (no
  // heartbeats, so that a stream missing events runs into the idle timeout)
  api::ServerOptions options = testServerOptions();
  options.heartbeat_interval = std::chrono::milliseconds(60'000);
  ServedFake fake(options);
  constexpr int kEvents = 400;
  std::thread producer([&] {
    for (int i = 0; i < kEvents / 4; ++i) {
      fake.service.emitServiceEvents(4);
      std::this_thread::sleep_for(std::chrono::microseconds(300));
    }
  });
  // WHEN the client drops the connection after a random number of events each
  // time and resumes with the last id it saw
  RandomStream random(7, "sse-resume");
  const api::HttpClient client = fake.client();
  std::vector<std::uint64_t> seen;
  std::optional<std::string> last_id;
  int connections = 0;
  while (seen.size() < static_cast<std::size_t>(kEvents) && connections < 400) {
    ++connections;
    const int take = 1 + static_cast<int>(random.uniform(0.0, 25.0));
    int taken = 0;
    const api::StreamOutcome outcome = client.streamEvents(
        "/v1/events", last_id,
        [&](const api::ServerSentEvent& event) {
          seen.push_back(std::stoull(event.id));
          EXPECT_EQ(json::parse(event.data)["id"], seen.back());
          return ++taken < take && seen.size() < static_cast<std::size_t>(kEvents);
        },
        milliseconds(2000));
    ASSERT_EQ(outcome.status, 200) << outcome.error << outcome.body;
    ASSERT_TRUE(outcome.stopped) << outcome.error;
    last_id = outcome.last_event_id;
  }
  producer.join();
  // THEN it saw 1..400, each once, in order
  ASSERT_EQ(seen.size(), static_cast<std::size_t>(kEvents));
  for (std::size_t i = 0; i < seen.size(); ++i) ASSERT_EQ(seen[i], i + 1) << "at " << i;
  EXPECT_GT(connections, 20);
}

TEST(ApiEvents, MissionStreamShowsItsOwnEventsAndEndsWithTheMission) {
  ServedFake fake;
  ASSERT_EQ(fake.post("/v1/missions", validMissionRequest()).status, 201);
  ASSERT_EQ(fake.post("/v1/missions", validMissionRequest()).status, 201);
  std::thread mover([&] {
    std::this_thread::sleep_for(milliseconds(50));
    fake.service.moveTo("m-1", behaviors::MissionState::spray_transit);
    fake.service.emitServiceEvents(3);
    fake.service.moveTo("m-1", behaviors::MissionState::cure_hold);
    fake.service.setCureRemaining("m-1", 12.5);
    fake.service.finish("m-1", behaviors::MissionOutcome::completed);
  });
  std::vector<std::string> types;
  std::vector<std::uint64_t> ids;
  const api::StreamOutcome outcome = fake.client().streamEvents(
      "/v1/missions/m-1/events", std::nullopt,
      [&](const api::ServerSentEvent& event) {
        EXPECT_EQ(json::parse(event.data)["mission_id"], "m-1");
        types.push_back(event.type);
        ids.push_back(std::stoull(event.id));
        return true;
      },
      milliseconds(3000));
  mover.join();
  EXPECT_TRUE(outcome.ended_by_server) << outcome.error;
  EXPECT_THAT(types, ElementsAre("mission.submitted", "mission.state", "mission.state", "mission.state",
                                 "mission.progress", "mission.state", "mission.finished"));
  EXPECT_TRUE(std::is_sorted(ids.begin(), ids.end()) && std::adjacent_find(ids.begin(), ids.end()) == ids.end());

  // A client coming back after the end gets nothing more and is closed at once.
  int more = 0;
  const api::StreamOutcome again = fake.client().streamEvents(
      "/v1/missions/m-1/events", std::to_string(ids.back()),
      [&](const api::ServerSentEvent&) {
        ++more;
        return true;
      },
      milliseconds(2000));
  EXPECT_TRUE(again.ended_by_server);
  EXPECT_EQ(more, 0);
  // From an earlier id it gets exactly the rest.
  std::vector<std::uint64_t> rest;
  fake.client().streamEvents(
      "/v1/missions/m-1/events?after=" + std::to_string(ids[3]), std::nullopt,
      [&](const api::ServerSentEvent& event) {
        rest.push_back(std::stoull(event.id));
        return true;
      },
      milliseconds(2000));
  EXPECT_EQ(rest, std::vector<std::uint64_t>(ids.begin() + 4, ids.end()));
}

TEST(ApiEvents, BadResumeIdsAndUnknownMissionsAreRefusedBeforeStreaming) {
  ServedFake fake;
  ASSERT_EQ(fake.post("/v1/missions", validMissionRequest()).status, 201);
  const api::HttpClient client = fake.client();
  EXPECT_EQ(client.request("GET", "/v1/events", {}, {}, {{"Last-Event-ID", "seven"}}).status, 400);
  EXPECT_EQ(client.request("GET", "/v1/events", {}, {}, {{"Last-Event-ID", "-1"}}).status, 400);
  EXPECT_EQ(client.request("GET", "/v1/events?after=1.5").status, 400);
  EXPECT_EQ(client.request("GET", "/v1/events?after=").status, 400);
  EXPECT_EQ(client.request("GET", "/v1/missions/m-9/events").status, 404);
  EXPECT_EQ(client.request("GET", "/v1/events?since=3").status, 400);
}

TEST(ApiEvents, IdleStreamSendsHeartbeatsAndHasEventStreamHeaders) {
  ServedFake fake;
  const int socket = connectLoopback(fake.port);
  ASSERT_GE(socket, 0);
  ASSERT_TRUE(sendAll(socket, "GET /v1/events HTTP/1.1\r\nHost: 127.0.0.1\r\nAccept: text/event-stream\r\n\r\n"));
  const std::string received = readUntilClosed(socket, milliseconds(700));
  ::close(socket);
  EXPECT_EQ(statusOf(received), 200);
  EXPECT_THAT(received, HasSubstr("Content-Type: text/event-stream"));
  EXPECT_THAT(received, HasSubstr("retry: 1000"));
  EXPECT_THAT(received, HasSubstr(": keep-alive"));  // every 200 ms in the test options
}

TEST(ApiEvents, ClosedStreamsAreNoticedAndLetGo) {
  ServedFake fake;
  for (int i = 0; i < 20; ++i) {
    const int socket = connectLoopback(fake.port);
    ASSERT_GE(socket, 0);
    sendAll(socket, "GET /v1/events HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
    readUntilClosed(socket, milliseconds(20));
    ::close(socket);
  }
  const auto deadline = std::chrono::steady_clock::now() + milliseconds(2000);
  while (fake.server->openConnections() > 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(milliseconds(10));
  }
  EXPECT_EQ(fake.server->openConnections(), 0u);
}

TEST(ApiEvents, ParserFollowsTheEventStreamFraming) {
  api::ServerSentEventParser parser;
  std::vector<api::ServerSentEvent> events = parser.feed("retry: 10\n: comment\nid: 4\nevent: a\ndata: {\"x\":\r\n");
  EXPECT_TRUE(events.empty());
  events = parser.feed("data: 1}\r\n\r\ndata: second\r\rid: 9\ndata:third\n\n");
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0].id, "4");
  EXPECT_EQ(events[0].type, "a");
  EXPECT_EQ(events[0].data, "{\"x\":\n1}");
  EXPECT_EQ(events[1].id, "4");  // the last id carries on
  EXPECT_EQ(events[1].type, "message");
  EXPECT_EQ(events[2].id, "9");
  EXPECT_EQ(events[2].data, "third");
}

TEST(ApiEvents, ParserGivesUpOnAnEventLargerThanItsBoundAndReadsNothingMore) {
  api::ServerSentEventParser parser;
  // A line that never ends, fed in pieces as a hostile server would send it.
  const std::string piece(64 * 1024, 'x');
  std::size_t fed = 0;
  std::vector<api::ServerSentEvent> events = parser.feed("data: ");
  while (!parser.overflowed() && fed < 2 * api::ServerSentEventParser::kMaximumEventBytes) {
    events = parser.feed(piece);
    fed += piece.size();
  }
  EXPECT_TRUE(parser.overflowed());
  EXPECT_LE(fed, api::ServerSentEventParser::kMaximumEventBytes + piece.size()) << "it stops at the bound, not later";
  EXPECT_TRUE(parser.feed("\n\ndata: next\n\n").empty()) << "nothing is read after the overflow";
  // Below the bound, a large event is read whole.
  api::ServerSentEventParser big;
  const std::string data(api::ServerSentEventParser::kMaximumEventBytes / 2, 'y');
  events = big.feed("data: " + data + "\n\n");
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].data.size(), data.size());
  EXPECT_FALSE(big.overflowed());
}

}  // namespace
}  // namespace bondline::testing
