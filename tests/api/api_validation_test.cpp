// The mission request's rules of issue 15, through real sockets against the
// fake service (the real request reader and its team): names with control
// characters, ids "." and "..", a vehicle in the wrong role, a worklife too
// short, lengths counted in characters. Each gets a 400 naming the field and
// the reason, and nothing changes. (A point off the structure is the world's
// check, over the real service: orchestrator_mission_service_test.cpp.)
#include <gmock/gmock.h>

#include "support/api_test_support.hpp"

namespace bondline::testing {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

bool hasField(const api::ClientResponse& response, const std::string& field, const std::string& reason_part) {
  for (const std::string& entry : fieldErrors(response)) {
    if (entry.rfind(field + ": ", 0) == 0 && entry.find(reason_part) != std::string::npos) return true;
  }
  return false;
}

json with(const char* key, json value) {
  json body = validMissionRequest();
  body[key] = std::move(value);
  return body;
}

std::string repeated(const std::string& character, std::size_t count) {
  std::string text;
  for (std::size_t i = 0; i < count; ++i) text += character;
  return text;
}

struct Case {
  const char* what;
  json body;
  std::string field;
  std::string reason;
};

void expectAllRefused(const ServedFake& fake, const std::vector<Case>& cases) {
  for (const Case& given : cases) {
    SCOPED_TRACE(given.what);
    const api::ClientResponse answer = fake.post("/v1/missions", given.body);
    EXPECT_EQ(answer.status, 400) << answer.body;
    EXPECT_TRUE(hasField(answer, given.field, given.reason)) << answer.body;
  }
  EXPECT_EQ(fake.service.missionCount(), 0u);
  EXPECT_EQ(fake.service.mutations(), 0);
}

TEST(ApiValidation, IdsAndNamesKeepTheirCharacterSets) {
  ServedFake fake;
  expectAllRefused(fake, {
      {"NUL in the sensor", with("sensor", std::string("accel\0erometer", 14)), "sensor", "without control characters"},
      {"escape sequence", with("sensor", "\x1b[31mred"), "sensor", "without control characters"},
      {"CR LF", with("sensor", "a\r\nSet-Cookie: x"), "sensor", "without control characters"},
      {"tab", with("sensor", "a\tb"), "sensor", "without control characters"},
      {"C1 control", with("sensor", "a\xc2\x85" "b"), "sensor", "without control characters"},
      {"id '.'", with("id", "."), "id", "not '.' or '..'"},
      {"id '..'", with("id", ".."), "id", "not '.' or '..'"},
      {"id with a slash", with("id", "a/b"), "id", "letters, digits"},
      {"vehicle id with a space", with("sprayer", "my sprayer"), "sprayer", "letters, digits"},
  });
  EXPECT_EQ(fake.post("/v1/missions", with("id", "a.b")).status, 201);
  EXPECT_EQ(fake.post("/v1/missions", with("sensor", "strain gauge (Ø 12 mm)")).status, 201);
}

TEST(ApiValidation, VehicleRolesAreChecked) {
  ServedFake fake;
  json swapped = validMissionRequest();
  swapped["sprayer"] = "manipulator";
  swapped["manipulator"] = "sprayer";
  expectAllRefused(fake, {
      {"the manipulator as sprayer", with("sprayer", "manipulator"), "sprayer",
       "vehicle 'manipulator' is a manipulator, not a sprayer"},
      {"the sprayer as manipulator", with("manipulator", "sprayer"), "manipulator",
       "vehicle 'sprayer' is a sprayer, not a manipulator"},
      {"both swapped", swapped, "sprayer", "is a manipulator, not a sprayer"},
  });
}

TEST(ApiValidation, TheWorklifeHasAMinimumWithItsReason) {
  ServedFake fake;
  json short_after_spray = with("worklife_s", 40);
  short_after_spray["spray_duration_s"] = 20;
  expectAllRefused(fake, {
      {"one second", with("worklife_s", 1), "worklife_s", "must be within [30, 86400] s, got 1"},
      {"shorter than spray + 30 s", short_after_spray, "worklife_s",
       "must be at least spray_duration_s + 30 s = 50 s: it starts with the spray"},
  });
  EXPECT_EQ(fake.post("/v1/missions", with("worklife_s", 34)).status, 201);  // the default spray of 4 s + 30 s
}

TEST(ApiValidation, StringLimitsCountCharactersNotBytes) {
  ServedFake fake;
  const std::string sixty_four = repeated("é", 64);  // 128 bytes
  ASSERT_EQ(sixty_four.size(), 128u);
  const api::ClientResponse fits = fake.post("/v1/missions", with("sensor", sixty_four));
  ASSERT_EQ(fits.status, 201) << fits.body;
  EXPECT_EQ(bodyOf(fits)["request"]["sensor"], sixty_four);
  const api::ClientResponse too_long = fake.post("/v1/missions", with("sensor", repeated("é", 65)));
  EXPECT_EQ(too_long.status, 400);
  EXPECT_TRUE(hasField(too_long, "sensor", "must be 1 to 64 characters, got 65")) << too_long.body;
  // The abort's reason: 200 characters.
  fake.service.moveTo("m-1", behaviors::MissionState::cure_hold);
  EXPECT_EQ(fake.post("/v1/missions/m-1/abort", {{"reason", repeated("€", 201)}}).status, 400);
  EXPECT_EQ(fake.post("/v1/missions/m-1/abort", {{"reason", "a\nb"}}).status, 400);
  const api::ClientResponse aborted = fake.post("/v1/missions/m-1/abort", {{"reason", repeated("€", 200)}});
  EXPECT_EQ(aborted.status, 200) << aborted.body;
}

}  // namespace
}  // namespace bondline::testing
