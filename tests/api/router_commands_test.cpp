// Operator commands reach the service as typed values: the route's path
// segment is read once into a MissionCommand, with the abort's reason (or the
// default); a body the command does not take, or an unknown command, reaches
// nothing.
#include <gmock/gmock.h>

#include "bondline/api/mission_request.hpp"
#include "bondline/api/router.hpp"
#include "support/fake_mission_service.hpp"

namespace bondline::api {
namespace {

using behaviors::MissionCommandKind;
using nlohmann::json;

class RecordingService final : public testing::FakeMissionService {
 public:
  ServiceReply command(const std::string& mission_id, const behaviors::MissionCommand& command) override {
    received.push_back({mission_id, command});
    return FakeMissionService::command(mission_id, command);
  }
  std::vector<std::pair<std::string, behaviors::MissionCommand>> received;
};

HttpRequest post(const std::string& target, const std::string& body = {}) {
  return {"POST", target, body.empty() ? "" : "application/json", "", std::nullopt, body};
}

TEST(RouterCommands, GivenThePauseResumeAndAbortRoutesThenTheServiceGetsTypedCommands) {
  RecordingService service;
  const Router router(service, RouterOptions{});
  const json mission = {{"site", "pier-wall"}, {"force_n", 5}, {"cure_s", 30}, {"worklife_s", 600}, {"sensor", "x"}};
  ASSERT_EQ(router.handle(post("/v1/missions", mission.dump())).status, 201);
  service.moveTo("m-1", behaviors::MissionState::cure_hold);

  EXPECT_EQ(router.handle(post("/v1/missions/m-1/pause")).status, 200);
  EXPECT_EQ(router.handle(post("/v1/missions/m-1/resume", "{}")).status, 200);
  EXPECT_EQ(router.handle(post("/v1/missions/m-1/resume")).status, 409);  // running: the service says no
  EXPECT_EQ(router.handle(post("/v1/missions/m-1/abort", json{{"reason", "rain"}}.dump())).status, 200);
  ASSERT_EQ(service.received.size(), 4u);
  EXPECT_EQ(service.received[0].first, "m-1");
  EXPECT_EQ(service.received[0].second.kind, MissionCommandKind::pause);
  EXPECT_EQ(service.received[1].second.kind, MissionCommandKind::resume);
  EXPECT_EQ(service.received[2].second.kind, MissionCommandKind::resume);
  EXPECT_EQ(service.received[3].second.kind, MissionCommandKind::abort);
  EXPECT_EQ(service.received[3].second.reason, "rain");

  ASSERT_EQ(router.handle(post("/v1/missions", mission.dump())).status, 201);
  EXPECT_EQ(router.handle(post("/v1/missions/m-2/abort")).status, 200);
  ASSERT_EQ(service.received.size(), 5u);
  EXPECT_EQ(service.received[4].second.reason, kDefaultAbortReason);
}

TEST(RouterCommands, GivenAnUnknownCommandOrABodyItDoesNotTakeThenNothingReachesTheService) {
  RecordingService service;
  const Router router(service, RouterOptions{});
  EXPECT_EQ(router.handle(post("/v1/missions/m-1/restart")).status, 404);
  EXPECT_EQ(router.handle(post("/v1/missions/m-1/Pause")).status, 404);
  EXPECT_EQ(router.handle(post("/v1/missions/m-1/pause", json{{"at", 3}}.dump())).status, 400);
  EXPECT_EQ(router.handle(post("/v1/missions/m-1/abort", json{{"reason", ""}}.dump())).status, 400);
  EXPECT_EQ(router.handle({"GET", "/v1/missions/m-1/pause", "", "", std::nullopt, ""}).status, 405);
  EXPECT_TRUE(service.received.empty());
}

}  // namespace
}  // namespace bondline::api
