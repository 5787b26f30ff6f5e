// Stream tickets on real sockets (issue 15): under protect_reads an
// EventSource cannot send the token, so a token holder asks
// POST /v1/stream-tickets for a short-lived single-use ticket and opens the
// stream with ?ticket=. A ticket opens one stream once, only the event
// streams, only within its validity; without the token none is issued.
#include <gmock/gmock.h>

#include <chrono>
#include <set>
#include <thread>

#include "support/api_test_support.hpp"

namespace bondline::testing {
namespace {

using nlohmann::json;
using std::chrono::milliseconds;

constexpr const char* kToken = "s3cret";

api::ServerOptions protectedReads(double ticket_s) {
  api::ServerOptions options = testServerOptions();
  options.bearer_token = kToken;
  options.protect_reads = true;
  options.stream_ticket_s = ticket_s;
  return options;
}

std::string ticketFrom(const ServedFake& fake) {
  const api::ClientResponse issued = fake.post("/v1/stream-tickets", json::object(), kToken);
  EXPECT_EQ(issued.status, 201) << issued.body;
  EXPECT_EQ(issued.header("Cache-Control"), "no-store");
  return bodyOf(issued).value("ticket", "");
}

// Opens `target` and reads its events until the mission's stream ends; the outcome.
api::StreamOutcome follow(const ServedFake& fake, const std::string& target, std::vector<std::string>* types = nullptr) {
  return fake.client().streamEvents(
      target, std::nullopt,
      [&](const api::ServerSentEvent& event) {
        if (types) types->push_back(event.type);
        return true;
      },
      milliseconds(2000));
}

TEST(ApiStreamTickets, GivenProtectedReadsThenATicketOpensOneStreamOnceWithoutTheToken) {
  ServedFake fake(protectedReads(30.0));
  ASSERT_EQ(fake.post("/v1/missions", validMissionRequest(), kToken).status, 201);
  fake.service.finish("m-1", behaviors::MissionOutcome::completed);
  // No token, no ticket: the stream is refused as before.
  EXPECT_EQ(follow(fake, "/v1/missions/m-1/events").status, 401);

  const std::string ticket = ticketFrom(fake);
  ASSERT_EQ(ticket.size(), 32u) << "128 bits, hex";
  const json body = bodyOf(fake.post("/v1/stream-tickets", json::object(), kToken));
  EXPECT_EQ(body.value("expires_in_s", 0.0), 30.0);
  EXPECT_TRUE(body.value("single_use", false));
  EXPECT_NE(body.value("ticket", ""), ticket) << "each ticket is new";

  std::vector<std::string> types;
  const api::StreamOutcome opened = follow(fake, "/v1/missions/m-1/events?ticket=" + ticket, &types);
  EXPECT_EQ(opened.status, 200) << opened.body;
  EXPECT_TRUE(opened.ended_by_server);
  ASSERT_GE(types.size(), 2u);
  EXPECT_EQ(types.front(), "mission.submitted");
  EXPECT_EQ(types.back(), "mission.finished") << "the whole stream, to its end";
  // Used up: the same ticket opens nothing again (an EventSource's automatic
  // reconnect asks for a new one).
  EXPECT_EQ(follow(fake, "/v1/missions/m-1/events?ticket=" + ticket).status, 401);
  // The all-missions stream takes tickets too; the data routes do not.
  const std::string second = ticketFrom(fake);
  EXPECT_EQ(fake.get("/v1/missions?ticket=" + second).status, 401);
  const api::StreamOutcome all = fake.client().streamEvents(
      "/v1/events?after=0&ticket=" + second, std::nullopt, [](const api::ServerSentEvent&) { return false; },
      milliseconds(2000));
  EXPECT_EQ(all.status, 200) << all.body;
  EXPECT_TRUE(all.stopped);
  EXPECT_EQ(follow(fake, "/v1/events?ticket=unknown").status, 401);
}

TEST(ApiStreamTickets, GivenNoTokenThenNoTicketIsIssuedAndAnExpiredTicketOpensNothing) {
  ServedFake fake(protectedReads(0.2));
  const api::ClientResponse anonymous = fake.post("/v1/stream-tickets", json::object());
  EXPECT_EQ(anonymous.status, 401);
  EXPECT_EQ(fake.post("/v1/stream-tickets", json{{"for", "events"}}, kToken).status, 400) << "it takes no fields";
  ASSERT_EQ(fake.post("/v1/missions", validMissionRequest(), kToken).status, 201);
  fake.service.finish("m-1", behaviors::MissionOutcome::completed);
  const std::string ticket = ticketFrom(fake);
  std::this_thread::sleep_for(milliseconds(400));  // twice its 0.2 s
  EXPECT_EQ(follow(fake, "/v1/missions/m-1/events?ticket=" + ticket).status, 401);
  // A fresh one within its time works.
  EXPECT_EQ(follow(fake, "/v1/missions/m-1/events?ticket=" + ticketFrom(fake)).status, 200);
}

TEST(ApiStreamTickets, GivenManyUnusedTicketsThenTheBookStaysBoundedAndTheNewestStillWork) {
  api::StreamTicketBook book(30.0);
  std::set<std::string> issued;
  std::string newest;
  for (std::size_t i = 0; i < api::StreamTicketBook::kMaxOutstanding + 100; ++i) issued.insert(newest = book.issue(1.0));
  EXPECT_EQ(issued.size(), api::StreamTicketBook::kMaxOutstanding + 100) << "no ticket twice";
  EXPECT_EQ(book.outstanding(), api::StreamTicketBook::kMaxOutstanding);
  EXPECT_TRUE(book.valid(newest, 2.0));
  EXPECT_FALSE(book.valid(newest, 31.5)) << "expired";
  EXPECT_TRUE(book.redeem(newest, 2.0));
  EXPECT_FALSE(book.redeem(newest, 2.0)) << "single use";
}

}  // namespace
}  // namespace bondline::testing
