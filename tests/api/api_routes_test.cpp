// The routes over real HTTP on 127.0.0.1 against the in-memory fake: every
// class of bad input is answered with its status and a JSON body naming each
// offending field, and leaves the service exactly as it was.
#include <gmock/gmock.h>

#include "support/api_test_support.hpp"

namespace bondline::testing {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;
using ::testing::SizeIs;
using nlohmann::json;

// What must hold after a refused request: nothing moved.
struct Unchanged {
  explicit Unchanged(ServedFake& fake)
      : fake(fake), mutations(fake.service.mutations()), missions(fake.service.missionCount()),
        last_event(fake.service.lastEventId()) {}
  void check() const {
    EXPECT_EQ(fake.service.mutations(), mutations);
    EXPECT_EQ(fake.service.missionCount(), missions);
    EXPECT_EQ(fake.service.lastEventId(), last_event);
  }
  ServedFake& fake;
  int mutations;
  std::size_t missions;
  std::uint64_t last_event;
};

bool hasField(const api::ClientResponse& response, const std::string& field, const std::string& reason_part = {}) {
  for (const std::string& entry : fieldErrors(response)) {
    if (entry.rfind(field + ": ", 0) == 0 && entry.find(reason_part) != std::string::npos) return true;
  }
  return false;
}

TEST(ApiRoutes, SubmittedMissionIsCreatedAndCanBeRead) {
  ServedFake fake;
  const api::ClientResponse created = fake.post("/v1/missions", validMissionRequest());
  ASSERT_EQ(created.status, 201) << created.body;
  EXPECT_EQ(created.content_type, "application/json");
  const json mission = bodyOf(created);
  EXPECT_EQ(mission["id"], "m-1");
  EXPECT_EQ(created.header("Location"), "/v1/missions/m-1");
  EXPECT_EQ(mission["state"], "preflight");
  EXPECT_EQ(mission["request"]["site"]["name"], "pier-wall");
  EXPECT_EQ(mission["request"]["site"]["point"], json::array({6.0, 0.0, 3.0}));
  EXPECT_EQ(mission["progress"]["cure_remaining_s"], 30.0);

  const api::ClientResponse read = fake.get("/v1/missions/m-1");
  ASSERT_EQ(read.status, 200);
  EXPECT_EQ(bodyOf(read)["request"], mission["request"]);
  const json list = bodyOf(fake.get("/v1/missions"));
  ASSERT_THAT(list["missions"], SizeIs(1));
  EXPECT_EQ(list["missions"][0]["site"], "pier-wall");
}

TEST(ApiRoutes, EveryBadFieldIsListedAndNothingChanges) {
  ServedFake fake;
  ASSERT_EQ(fake.post("/v1/missions", validMissionRequest()).status, 201);
  const Unchanged before(fake);
  struct Case {
    const char* what;
    json body;
    std::string field;
    std::string reason;
  };
  const auto with = [](const char* key, json value) {
    json body = validMissionRequest();
    body[key] = std::move(value);
    return body;
  };
  json missing = validMissionRequest();
  missing.erase("cure_s");
  const std::vector<Case> cases{
      {"unknown field", with("forse_n", 5), "forse_n", "unknown field (did you mean 'force_n'?)"},
      {"wrong type", with("force_n", "5"), "force_n", "must be a number, got a string"},
      {"boolean for a number", with("cure_s", true), "cure_s", "must be a number, got a boolean"},
      {"missing required", missing, "cure_s", "is required"},
      {"force too small", with("force_n", 0.05), "force_n", "must be within [0.1, 50] N"},
      {"force too large", with("force_n", 80), "force_n", "must be within [0.1, 50] N, got 80"},
      {"cure too short", with("cure_s", 0.5), "cure_s", "must be within [1, 3600] s"},
      {"cure too long", with("cure_s", 4000), "cure_s", "must be within [1, 3600] s"},
      {"cure beyond the battery", with("cure_s", 1500), "cure_s", "manipulator 'manipulator' has 1500 s left"},
      {"unknown site", with("site", "bridge-7"), "site", "unknown site 'bridge-7' (known: pier-wall, girder-underside)"},
      {"site of the wrong type", with("site", 7), "site", "must be a site name or"},
      {"site normal not unit", with("site", {{"point", {1, 2, 3}}, {"normal", {0, 0, 2}}}), "site.normal",
       "must be a unit vector"},
      {"site point missing", with("site", {{"normal", {0, 0, 1}}}), "site.point", "is required"},
      {"site point short", with("site", {{"point", {1, 2}}, {"normal", {0, 0, 1}}}), "site.point",
       "array of 3 numbers"},
      {"unknown hint", with("hints", {{"speed", 1}}), "hints.speed", "unknown field"},
      {"hint out of range", with("hints", {{"approach_speed_mps", 9}}), "hints.approach_speed_mps", "within [0, 2]"},
      {"bad id", with("id", "no spaces please"), "id", "letters, digits"},
      {"empty sensor", with("sensor", ""), "sensor", "1 to 64 characters"},
      {"same vehicle twice", with("sprayer", "manipulator"), "manipulator", "must differ from the sprayer"},
      {"not an object", json::array({1, 2}), "body", "must be a JSON object, got an array"},
  };
  for (const Case& given : cases) {
    SCOPED_TRACE(given.what);
    const api::ClientResponse answer = fake.post("/v1/missions", given.body);
    EXPECT_EQ(answer.status, 400) << answer.body;
    EXPECT_EQ(bodyOf(answer)["error"], "invalid_request");
    EXPECT_TRUE(hasField(answer, given.field, given.reason)) << answer.body;
  }
  before.check();
}

TEST(ApiRoutes, SeveralBadFieldsAreAllReportedInOneAnswer) {
  ServedFake fake;
  json body = validMissionRequest();
  body["force_n"] = "strong";
  body["cure_s"] = 0;
  body["colour"] = "red";
  body.erase("sensor");
  const api::ClientResponse answer = fake.post("/v1/missions", body);
  ASSERT_EQ(answer.status, 400);
  EXPECT_THAT(fieldErrors(answer), SizeIs(4)) << answer.body;
  EXPECT_TRUE(hasField(answer, "force_n", "must be a number"));
  EXPECT_TRUE(hasField(answer, "cure_s", "within [1, 3600]"));
  EXPECT_TRUE(hasField(answer, "colour", "unknown field"));
  EXPECT_TRUE(hasField(answer, "sensor", "is required"));
  EXPECT_EQ(fake.service.missionCount(), 0u);
}

TEST(ApiRoutes, BodiesThatAreNotJsonAreRefused) {
  ServedFake fake;
  const Unchanged before(fake);
  const api::HttpClient client = fake.client();
  for (const std::string& text : {std::string("{\"site\": "), std::string("not json"), std::string(),
                                  std::string(40, '[') + std::string(40, ']')}) {
    const api::ClientResponse answer = client.request("POST", "/v1/missions", text);
    EXPECT_EQ(answer.status, 400) << text << " -> " << answer.body;
    EXPECT_TRUE(hasField(answer, "body")) << answer.body;
  }
  before.check();
}

TEST(ApiRoutes, UnknownIdsAndPathsAre404) {
  ServedFake fake;
  for (const char* target : {"/v1/missions/nope", "/v1/missions/nope/events", "/v1/fleet/nope",
                                    "/v1/nothing", "/index.htm", "/v2/missions", "/v1/missions/a/b/c", "/v1/missions/"}) {
    EXPECT_EQ(fake.get(target).status, 404) << target;
  }
  for (const char* command : {"pause", "resume", "abort"}) {
    EXPECT_EQ(fake.post(std::string("/v1/missions/nope/") + command, nullptr).status, 404) << command;
  }
  EXPECT_EQ(bodyOf(fake.get("/v1/missions/nope"))["error"], "not_found");
}

TEST(ApiRoutes, WrongMethodsAre405WithTheAllowedOnes) {
  ServedFake fake;
  const Unchanged before(fake);
  const api::HttpClient client = fake.client();
  struct Case {
    const char* method;
    const char* target;
    const char* allowed;
  };
  for (const Case& given : {Case{"DELETE", "/v1/missions", "GET, HEAD, POST"}, Case{"PUT", "/v1/missions/m-1", "GET, HEAD"},
                            Case{"GET", "/v1/missions/m-1/pause", "POST"}, Case{"POST", "/v1/health", "GET, HEAD"},
                            Case{"POST", "/v1/events", "GET, HEAD"}, Case{"PATCH", "/v1/fleet", "GET, HEAD"}}) {
    const api::ClientResponse answer = client.request(given.method, given.target, "{}");
    EXPECT_EQ(answer.status, 405) << given.method << " " << given.target;
    EXPECT_EQ(answer.header("Allow"), given.allowed);
  }
  before.check();
}

TEST(ApiRoutes, IllegalTransitionsAre409AndChangeNothing) {
  ServedFake fake;
  ASSERT_EQ(fake.post("/v1/missions", validMissionRequest()).status, 201);
  ASSERT_EQ(fake.post("/v1/missions", validMissionRequest()).status, 201);  // m-2 queued behind m-1
  fake.service.moveTo("m-1", behaviors::MissionState::cure_hold);
  const Unchanged running(fake);
  const api::ClientResponse resume = fake.post("/v1/missions/m-1/resume", nullptr);
  EXPECT_EQ(resume.status, 409);
  EXPECT_THAT(bodyOf(resume)["message"].get<std::string>(), HasSubstr("not paused"));
  EXPECT_EQ(fake.post("/v1/missions/m-2/pause", nullptr).status, 409);
  json duplicate = validMissionRequest();
  duplicate["id"] = "m-1";
  EXPECT_EQ(fake.post("/v1/missions", duplicate).status, 409);
  running.check();
  EXPECT_EQ(bodyOf(fake.get("/v1/missions/m-1"))["state"], "cure/hold");

  fake.service.finish("m-1", behaviors::MissionOutcome::completed);
  const Unchanged completed(fake);
  const api::ClientResponse abort = fake.post("/v1/missions/m-1/abort", {{"reason", "too late"}});
  EXPECT_EQ(abort.status, 409);
  EXPECT_THAT(bodyOf(abort)["message"].get<std::string>(), HasSubstr("ended"));
  completed.check();
  EXPECT_EQ(bodyOf(fake.get("/v1/missions/m-1"))["outcome"], "completed");
}

TEST(ApiRoutes, PauseResumeAndAbortAnswerWithTheMission) {
  ServedFake fake;
  ASSERT_EQ(fake.post("/v1/missions", validMissionRequest()).status, 201);
  fake.service.moveTo("m-1", behaviors::MissionState::cure_hold);
  const api::ClientResponse paused = fake.post("/v1/missions/m-1/pause", nullptr);
  ASSERT_EQ(paused.status, 200) << paused.body;
  EXPECT_EQ(bodyOf(paused)["state"], "paused");
  EXPECT_EQ(bodyOf(paused)["paused_in"], "cure/hold");
  EXPECT_EQ(bodyOf(fake.post("/v1/missions/m-1/resume", json::object()))["state"], "cure/hold");
  EXPECT_EQ(fake.post("/v1/missions/m-1/pause", {{"now", true}}).status, 400);
  EXPECT_EQ(fake.post("/v1/missions/m-1/abort", {{"reason", 5}}).status, 400);
  EXPECT_EQ(fake.post("/v1/missions/m-1/abort", {{"reason", std::string(201, 'x')}}).status, 400);
  const api::ClientResponse aborted = fake.post("/v1/missions/m-1/abort", {{"reason", "wind picked up"}});
  ASSERT_EQ(aborted.status, 200);
  EXPECT_EQ(bodyOf(aborted)["outcome"], "aborted");
  EXPECT_EQ(bodyOf(aborted)["reason"], "wind picked up");
}

TEST(ApiRoutes, ContentTypeOtherThanJsonIs415) {
  ServedFake fake;
  const Unchanged before(fake);
  const api::HttpClient client = fake.client();
  const std::string body = validMissionRequest().dump();
  for (const char* type : {"text/plain", "application/x-www-form-urlencoded", "application/jsonx", ""}) {
    EXPECT_EQ(client.request("POST", "/v1/missions", body, type).status, 415) << "'" << type << "'";
  }
  EXPECT_EQ(client.request("POST", "/v1/missions/m-1/abort", "{}", "text/plain").status, 415);
  before.check();
  EXPECT_EQ(client.request("POST", "/v1/missions", body, "Application/JSON; charset=utf-8").status, 201);
}

TEST(ApiRoutes, BodyOver64KibIs413AndHeadersOverTheLimitAre431) {
  ServedFake fake;
  const Unchanged before(fake);
  const std::string big(70 * 1024, ' ');
  const std::string declared = "POST /v1/missions HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                               "Content-Length: " + std::to_string(big.size()) + "\r\n\r\n" + big;
  const std::string reply = exchangeRaw(fake.port, declared);
  EXPECT_EQ(statusOf(reply), 413) << reply.substr(0, 200);
  EXPECT_THAT(reply, HasSubstr("payload_too_large"));
  // Chunked: the size is only known while reading.
  std::string chunked = "POST /v1/missions HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                        "Transfer-Encoding: chunked\r\n\r\n";
  for (int i = 0; i < 20; ++i) chunked += "1000\r\n" + std::string(4096, ' ') + "\r\n";
  chunked += "0\r\n\r\n";
  EXPECT_EQ(statusOf(exchangeRaw(fake.port, chunked)), 413);
  // Through the client as well (it reads the early answer).
  EXPECT_EQ(fake.client().request("POST", "/v1/missions", big).status, 413);

  const std::string headers = "GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Filler: " + std::string(9000, 'a') + "\r\n\r\n";
  EXPECT_EQ(statusOf(exchangeRaw(fake.port, headers)), 431);
  const std::string long_target = "GET /v1/missions/" + std::string(9000, 'b') + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  EXPECT_EQ(statusOf(exchangeRaw(fake.port, long_target)), 431);
  before.check();
  EXPECT_EQ(fake.get("/v1/health").status, 200);
}

TEST(ApiRoutes, MalformedHttpIs400) {
  ServedFake fake;
  EXPECT_EQ(statusOf(exchangeRaw(fake.port, "BLAH\r\n\r\n")), 400);
  EXPECT_EQ(statusOf(exchangeRaw(fake.port, "GET /v1/health HTTP/9.9\r\n\r\n")), 400);
  EXPECT_EQ(statusOf(exchangeRaw(fake.port, "GET /v1/health HTTP/1.1\r\nContent-Length: -4\r\n\r\n")), 400);
  EXPECT_EQ(fake.get("/v1/health").status, 200);
}

TEST(ApiRoutes, MutatingEndpointsNeedTheBearerTokenWhenOneIsConfigured) {
  api::ServerOptions options = testServerOptions();
  options.bearer_token = "s3cret-token";
  ServedFake fake(options);
  const Unchanged before(fake);
  const api::ClientResponse anonymous = fake.post("/v1/missions", validMissionRequest());
  EXPECT_EQ(anonymous.status, 401);
  EXPECT_EQ(anonymous.header("WWW-Authenticate"), "Bearer realm=\"bondline\"");
  EXPECT_EQ(fake.post("/v1/missions", validMissionRequest(), "wrong").status, 401);
  EXPECT_EQ(fake.post("/v1/missions", validMissionRequest(), "s3cret-toke").status, 401);
  EXPECT_EQ(fake.post("/v1/missions/m-1/abort", nullptr).status, 401);
  before.check();
  EXPECT_EQ(fake.get("/v1/missions").status, 200);  // reading needs no token
  EXPECT_EQ(fake.post("/v1/missions", validMissionRequest(), "s3cret-token").status, 201);
}

TEST(ApiRoutes, QueriesAreChecked) {
  ServedFake fake;
  ASSERT_EQ(fake.post("/v1/missions", validMissionRequest()).status, 201);
  ASSERT_EQ(fake.post("/v1/missions", validMissionRequest()).status, 201);
  fake.service.moveTo("m-1", behaviors::MissionState::cure_hold);
  EXPECT_THAT(bodyOf(fake.get("/v1/missions?state=queued"))["missions"], SizeIs(1));
  EXPECT_EQ(bodyOf(fake.get("/v1/missions?state=cure"))["missions"][0]["id"], "m-1");
  EXPECT_THAT(bodyOf(fake.get("/v1/missions?state=running"))["missions"], SizeIs(1));
  EXPECT_THAT(bodyOf(fake.get("/v1/missions?state=completed"))["missions"], SizeIs(0));
  const api::ClientResponse unknown = fake.get("/v1/missions?state=flying");
  EXPECT_EQ(unknown.status, 400);
  EXPECT_TRUE(hasField(unknown, "query.state", "unknown state 'flying'"));
  EXPECT_TRUE(hasField(fake.get("/v1/missions?colour=red"), "query.colour", "unknown query parameter"));
  EXPECT_EQ(fake.get("/v1/missions?state=queued&state=paused").status, 400);
  EXPECT_EQ(fake.get("/v1/health?x=1").status, 400);
  EXPECT_EQ(fake.get("/v1/missions?state=%zz").status, 400);
}

TEST(ApiRoutes, FleetHealthAndOpenApiAreServed) {
  ServedFake fake;
  const json fleet = bodyOf(fake.get("/v1/fleet"));
  ASSERT_THAT(fleet["vehicles"], SizeIs(2));
  const json manipulator = bodyOf(fake.get("/v1/fleet/manipulator"));
  EXPECT_EQ(manipulator["health"], "alive");
  EXPECT_EQ(manipulator["state"]["battery"]["remaining_flight_time_s"], 1500.0);
  EXPECT_EQ(bodyOf(fake.get("/v1/health"))["status"], "ok");
  const api::ClientResponse document = fake.get("/v1/openapi.json");
  ASSERT_EQ(document.status, 200);
  const json openapi = bodyOf(document);
  ASSERT_TRUE(openapi.is_object()) << document.body.substr(0, 200);
  EXPECT_EQ(openapi["openapi"].get<std::string>().substr(0, 2), "3.");
  for (const char* path : {"/v1/missions", "/v1/missions/{id}", "/v1/missions/{id}/pause", "/v1/missions/{id}/resume",
                           "/v1/missions/{id}/abort", "/v1/missions/{id}/requeue", "/v1/missions/{id}/events", "/v1/events", "/v1/fleet",
                           "/v1/fleet/{vehicle}", "/v1/world", "/v1/health", "/v1/openapi.json", "/metrics", "/",
                           "/dashboard/{file}"}) {
    EXPECT_TRUE(openapi["paths"].contains(path)) << path;
  }
}

}  // namespace
}  // namespace bondline::testing
