// The mission's one declaration on a spec built in code and on its JSON form
// (journaled specs, snapshots): every broken rule named, a round trip exact.
#include "bondline/core/mission_spec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "support/pier_wall_mission_spec.hpp"

namespace bondline {
namespace {

bool hasError(const std::vector<FieldIssue>& errors, const std::string& field, const std::string& reason_part) {
  for (const FieldIssue& error : errors) {
    if (error.field == field && error.reason.find(reason_part) != std::string::npos) return true;
  }
  return false;
}

MissionSpec testSpec() { return testing::pierWallMissionSpec(); }

TEST(MissionSpec, GivenTheTestSpecThenItIsValidAndSurvivesAJsonRoundTrip) {
  MissionSpec spec = testSpec();
  spec.hints.detect_standoff_m = 2.5;
  spec.hints.approach_speed_mps = 0.3;
  EXPECT_TRUE(validateMissionSpec(spec).empty());
  MissionSpec parsed;
  const auto errors = missionSpecFromJson(nlohmann::json::parse(missionSpecToJson(spec).dump()), parsed);
  ASSERT_TRUE(errors.empty()) << joinFieldIssues(errors);
  EXPECT_EQ(missionSpecToJson(parsed), missionSpecToJson(spec));
  EXPECT_EQ(parsed.hints.detect_standoff_m, 2.5);
  EXPECT_FALSE(parsed.hints.spray_standoff_m.has_value());
}

TEST(MissionSpec, GivenBadValuesThenEveryFieldIsNamedWithTheRule) {
  MissionSpec spec = testSpec();
  spec.id = "has space";
  spec.target.x() = std::nan("");
  spec.normal = Vector3(0.0, 0.7, 0.0);
  spec.force_n = 0.0;
  spec.cure_s = 4000.0;
  spec.worklife_s = -1.0;
  spec.spray_duration_s = 0.0;
  spec.sensor_type.clear();
  spec.sprayer_id.clear();
  spec.hints.spray_standoff_m = 20.0;
  const std::vector<FieldIssue> errors = validateMissionSpec(spec);
  EXPECT_TRUE(hasError(errors, "id", "letters, digits"));
  EXPECT_TRUE(hasError(errors, "target", "finite"));
  EXPECT_TRUE(hasError(errors, "normal", "unit vector, got length 0.7"));
  EXPECT_TRUE(hasError(errors, "force_n", "[0.1, 50] N, got 0"));
  EXPECT_TRUE(hasError(errors, "cure_s", "[1, 3600] s, got 4000"));
  EXPECT_TRUE(hasError(errors, "worklife_s", "got -1"));
  EXPECT_TRUE(hasError(errors, "spray_duration_s", "got 0"));
  EXPECT_TRUE(hasError(errors, "sensor", "1 to 64"));
  EXPECT_TRUE(hasError(errors, "sprayer", "letters, digits"));
  EXPECT_TRUE(hasError(errors, "hints.spray_standoff_m", "[0.3, 10] m, got 20"));
  EXPECT_EQ(errors.size(), 10U);
}

TEST(MissionSpec, GivenJsonWithUnknownMissingAndMistypedFieldsThenAllAreReportedAndNothingIsWritten) {
  nlohmann::json json = missionSpecToJson(testSpec());
  json.erase("cure_s");
  json["force_n"] = "five";
  json["target"] = {1.0, 2.0};
  json["colour"] = "red";
  json["hints"]["speed"] = 1.0;
  MissionSpec spec;
  spec.id = "untouched";
  const std::vector<FieldIssue> errors = missionSpecFromJson(json, spec);
  EXPECT_TRUE(hasError(errors, "cure_s", "is required"));
  EXPECT_TRUE(hasError(errors, "force_n", "must be a number, got a string"));
  EXPECT_TRUE(hasError(errors, "target", "array of 3 numbers"));
  EXPECT_TRUE(hasError(errors, "colour", "unknown field"));
  EXPECT_TRUE(hasError(errors, "hints.speed", "unknown field"));
  EXPECT_EQ(errors.size(), 5U);
  EXPECT_EQ(spec.id, "untouched");
  EXPECT_FALSE(missionSpecFromJson(nlohmann::json::array(), spec).empty());
}

TEST(MissionSpec, GivenWellFormedJsonWithOutOfRangeValuesThenValidationErrorsComeBack) {
  nlohmann::json json = missionSpecToJson(testSpec());
  json["force_n"] = 80.0;
  MissionSpec spec;
  const std::vector<FieldIssue> errors = missionSpecFromJson(json, spec);
  ASSERT_EQ(errors.size(), 1U);
  EXPECT_EQ(errors[0].text(), "force_n: must be within [0.1, 50] N, got 80");
}

}  // namespace
}  // namespace bondline
