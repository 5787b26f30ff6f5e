// The POST /v1/missions body on its own: sites, defaults, the normalised form,
// the command bodies, and the router's answers without sockets.
#include <gmock/gmock.h>

#include "bondline/api/mission_request.hpp"
#include "bondline/api/router.hpp"
#include "support/fake_mission_service.hpp"

namespace bondline::api {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

SiteCatalog sites() { return SiteCatalog({{"pier-wall", Vector3(6.0, 0.0, 3.0), -Vector3::UnitX(), ""}}); }

// A service configured with a team: requests that name no vehicle get these.
MissionRequestContext withTeam() { return {sites(), "sprayer", "manipulator", {}, {}, std::nullopt}; }

json body() {
  return {{"site", "pier-wall"}, {"force_n", 5.0}, {"cure_s", 300.0}, {"worklife_s", 600.0}, {"sensor", "strain"}};
}

TEST(MissionRequest, NamedSiteAndDefaultsMakeTheSpec) {
  const ParsedMissionRequest parsed = readMissionRequest(body(), withTeam());
  ASSERT_TRUE(parsed.errors.empty()) << joinFieldIssues(parsed.errors);
  EXPECT_EQ(parsed.spec.id, "");  // the service names it
  EXPECT_EQ(parsed.spec.target, Vector3(6.0, 0.0, 3.0));
  EXPECT_EQ(parsed.spec.normal, -Vector3::UnitX());
  EXPECT_EQ(parsed.spec.sprayer_id, "sprayer");
  EXPECT_EQ(parsed.spec.manipulator_id, "manipulator");
  EXPECT_EQ(parsed.spec.spray_duration_s, 4.0);
  EXPECT_EQ(parsed.site_name, std::optional<std::string>("pier-wall"));
  const json shown = missionRequestJson(parsed.spec, parsed.site_name);
  EXPECT_EQ(shown["site"]["name"], "pier-wall");
  EXPECT_EQ(shown["site"]["point"], json::array({6.0, 0.0, 3.0}));
  EXPECT_EQ(shown["hints"], json::object());
}

TEST(MissionRequest, CoordinatesIdHintsAndVehiclesAreTakenAsGiven) {
  json given = body();
  given["site"] = {{"point", {1.0, 2.0, 3.0}}, {"normal", {0.0, 0.0, -1.0}}};
  given["id"] = "deck-3";
  given["sprayer"] = "s2";
  given["manipulator"] = "m2";
  given["hints"] = {{"approach_speed_mps", 0.2}};
  const ParsedMissionRequest parsed = readMissionRequest(given, withTeam());
  ASSERT_TRUE(parsed.errors.empty()) << joinFieldIssues(parsed.errors);
  EXPECT_EQ(parsed.spec.id, "deck-3");
  EXPECT_EQ(parsed.spec.normal, Vector3(0.0, 0.0, -1.0));
  EXPECT_EQ(parsed.spec.hints.approach_speed_mps, 0.2);
  EXPECT_FALSE(parsed.site_name);
  const json shown = missionRequestJson(parsed.spec, parsed.site_name);
  EXPECT_TRUE(shown["site"]["name"].is_null());
  EXPECT_EQ(shown["sprayer"], "s2");
  EXPECT_EQ(shown["id"], "deck-3");
}

TEST(MissionRequest, VehiclesAreRequiredWhenTheServiceHasNoDefault) {
  const ParsedMissionRequest parsed = readMissionRequest(body(), MissionRequestContext{sites(), "", "", {}, {}, std::nullopt});
  ASSERT_EQ(parsed.errors.size(), 2u);
  EXPECT_EQ(parsed.errors[0].text(), "sprayer: is required");
  EXPECT_EQ(parsed.errors[1].text(), "manipulator: is required");
}

// A service with a sensor catalog: "sensor" names an entry; an unknown name
// is refused with the names it knows, and a known one goes through as given.
TEST(MissionRequest, GivenASensorCatalogThenAnUnknownSensorIsRefusedNamingTheKnownOnes) {
  MissionRequestContext context = withTeam();
  context.sensors = SensorCatalog();
  json given = body();
  given["sensor"] = "thermometer";
  const ParsedMissionRequest unknown = readMissionRequest(given, context);
  ASSERT_EQ(unknown.errors.size(), 1u) << joinFieldIssues(unknown.errors);
  EXPECT_EQ(unknown.errors[0].text(),
            "sensor: unknown sensor 'thermometer' (known: accelerometer, strain_gauge, tilt_meter)");
  given["sensor"] = "tilt_meter";
  const ParsedMissionRequest known = readMissionRequest(given, context);
  ASSERT_TRUE(known.errors.empty()) << joinFieldIssues(known.errors);
  EXPECT_EQ(known.spec.sensor_type, "tilt_meter");
  // Without a catalog (a service with no fleet) the sensor is only a label.
  given["sensor"] = "thermometer";
  EXPECT_TRUE(readMissionRequest(given, withTeam()).errors.empty());
}

TEST(MissionRequest, CommandBodies) {
  std::string reason;
  EXPECT_TRUE(parseAbortCommand(nullptr, reason).empty());
  EXPECT_EQ(reason, kDefaultAbortReason);
  EXPECT_TRUE(parseAbortCommand({{"reason", "rain"}}, reason).empty());
  EXPECT_EQ(reason, "rain");
  EXPECT_EQ(parseAbortCommand({{"why", "rain"}}, reason).at(0).text(), "why: unknown field");
  EXPECT_EQ(parseAbortCommand("rain", reason).at(0).field, "body");
  EXPECT_TRUE(parseEmptyCommand(json::object()).empty());
  EXPECT_EQ(parseEmptyCommand({{"at", 3}}).at(0).text(), "at: unknown field");
}

TEST(MissionRequest, SiteCatalogIsChecked) {
  const SiteCatalog bad({{"a", Vector3(0, 0, 0), Vector3(0, 0, 2), ""}, {"a", Vector3(0, 0, 0), Vector3::UnitZ(), ""}});
  const auto errors = bad.validate();
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0].field, "sites[0].normal");
  EXPECT_EQ(errors[1].field, "sites[1].name");
}

TEST(Router, DecodesPathsAndNamesTheCreatedMission) {
  testing::FakeMissionService service;
  const Router router(service, RouterOptions{});
  HttpRequest post{"POST", "/v1/missions", "application/json", "", std::nullopt, body().dump()};
  post.body = json{{"site", "pier-wall"}, {"force_n", 5}, {"cure_s", 30}, {"worklife_s", 600}, {"sensor", "x"},
                   {"id", "a.b-c"}}.dump();
  const HttpResponse created = router.handle(post);
  ASSERT_EQ(created.status, 201) << created.body;
  ASSERT_EQ(created.headers.size(), 1u);
  EXPECT_EQ(created.headers[0], (std::pair<std::string, std::string>{"Location", "/v1/missions/a.b-c"}));
  EXPECT_EQ(router.handle({"GET", "/v1/missions/a%2Eb-c", "", "", std::nullopt, ""}).status, 200);
  EXPECT_EQ(router.handle({"GET", "/v1/missions/a%2", "", "", std::nullopt, ""}).status, 404);
  const HttpResponse stream = router.handle({"GET", "/v1/missions/a.b-c/events", "", "", std::string(" 2 "), ""});
  ASSERT_TRUE(stream.stream);
  EXPECT_EQ(stream.stream->after_id, 2u);
  EXPECT_EQ(stream.content_type, "text/event-stream");
}

// A service that fails inside every call: the router must still answer.
class ThrowingService final : public testing::FakeMissionService {
 public:
  ServiceReply get(const std::string&) override { throw std::runtime_error("disk on fire"); }
};

TEST(Router, FailureInsideTheServiceIsA500WithAJsonBody) {
  ThrowingService service;
  const Router router(service, RouterOptions{});
  const HttpResponse answer = router.handle({"GET", "/v1/missions/m-1", "", "", std::nullopt, ""});
  EXPECT_EQ(answer.status, 500);
  const json body = json::parse(answer.body);
  EXPECT_EQ(body["error"], "internal");
  EXPECT_THAT(body["message"].get<std::string>(), HasSubstr("disk on fire"));
}

TEST(Router, ServerSentEventFraming) {
  const MissionEvent event{12, "m-1", "mission.state", 3.5, {{"to", "cure/hold"}}};
  EXPECT_EQ(serverSentEvent(event),
            "id: 12\nevent: mission.state\ndata: {\"data\":{\"to\":\"cure/hold\"},\"id\":12,\"mission_id\":\"m-1\","
            "\"time_s\":3.5,\"type\":\"mission.state\"}\n\n");
}

}  // namespace
}  // namespace bondline::api
