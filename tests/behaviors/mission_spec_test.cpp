#include "bondline/behaviors/mission_spec.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "mission_test_support.hpp"

namespace bondline::behaviors {
namespace {

bool hasError(const std::vector<FieldIssue>& errors, const std::string& field, const std::string& reason_part) {
  for (const FieldIssue& error : errors) {
    if (error.field == field && error.reason.find(reason_part) != std::string::npos) return true;
  }
  return false;
}

TEST(MissionSpecTest, GivenTheTestSpecThenItIsValidAndSurvivesAJsonRoundTrip) {
  MissionSpec spec = testing::testSpec();
  spec.hints.detect_standoff_m = 2.5;
  spec.hints.approach_speed_mps = 0.3;
  EXPECT_TRUE(validateMissionSpec(spec).empty());
  MissionSpec parsed;
  const auto errors = missionSpecFromJson(nlohmann::json::parse(toJson(spec).dump()), parsed);
  ASSERT_TRUE(errors.empty()) << joinFieldIssues(errors);
  EXPECT_EQ(toJson(parsed), toJson(spec));
  EXPECT_EQ(parsed.hints.detect_standoff_m, 2.5);
  EXPECT_FALSE(parsed.hints.spray_standoff_m.has_value());
}

TEST(MissionSpecTest, GivenBadValuesThenEveryFieldIsNamedWithTheRule) {
  MissionSpec spec = testing::testSpec();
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

TEST(MissionSpecTest, GivenJsonWithUnknownMissingAndMistypedFieldsThenAllAreReportedAndNothingIsWritten) {
  nlohmann::json json = toJson(testing::testSpec());
  json.erase("cure_s");
  json["force_n"] = "five";
  json["target"] = {1.0, 2.0};
  json["colour"] = "red";
  json["hints"]["speed"] = 1.0;
  MissionSpec spec;
  spec.id = "untouched";
  const std::vector<FieldIssue> errors = missionSpecFromJson(json, spec);
  EXPECT_TRUE(hasError(errors, "cure_s", "is required"));
  EXPECT_TRUE(hasError(errors, "force_n", "must be a finite number"));
  EXPECT_TRUE(hasError(errors, "target", "array of 3 numbers"));
  EXPECT_TRUE(hasError(errors, "colour", "unknown field"));
  EXPECT_TRUE(hasError(errors, "hints.speed", "unknown field"));
  EXPECT_EQ(errors.size(), 5U);
  EXPECT_EQ(spec.id, "untouched");
  EXPECT_FALSE(missionSpecFromJson(nlohmann::json::array(), spec).empty());
}

TEST(MissionSpecTest, GivenWellFormedJsonWithOutOfRangeValuesThenValidationErrorsComeBack) {
  nlohmann::json json = toJson(testing::testSpec());
  json["force_n"] = 80.0;
  MissionSpec spec;
  const std::vector<FieldIssue> errors = missionSpecFromJson(json, spec);
  ASSERT_EQ(errors.size(), 1U);
  EXPECT_EQ(errors[0].text(), "force_n: must be within [0.1, 50] N, got 80");
}

TEST(MissionPolicyTest, GivenThePolicyJsonThenItRoundTripsAndPartialJsonKeepsDefaults) {
  MissionPolicy policy;
  policy.search_timeout_s = 90.0;
  policy.max_recoveries = 5;
  MissionPolicy parsed;
  ASSERT_TRUE(missionPolicyFromJson(toJson(policy), parsed).empty());
  EXPECT_EQ(toJson(parsed), toJson(policy));
  MissionPolicy partial;
  ASSERT_TRUE(missionPolicyFromJson(nlohmann::json{{"cure_margin_s", 10.0}}, partial).empty());
  EXPECT_EQ(partial.cure_margin_s, 10.0);
  EXPECT_EQ(partial.search_timeout_s, MissionPolicy{}.search_timeout_s);
}

TEST(MissionPolicyTest, GivenBadPolicyValuesThenTheyAreNamedUnderPolicy) {
  MissionPolicy policy;
  const std::vector<FieldIssue> errors =
      missionPolicyFromJson(nlohmann::json{{"search_timeout_s", -5.0}, {"max_recoveries", 1.5}, {"nap_s", 1}}, policy);
  EXPECT_TRUE(hasError(errors, "policy.max_recoveries", "integer"));
  EXPECT_TRUE(hasError(errors, "policy.nap_s", "unknown field"));
  MissionPolicy negative;
  negative.search_timeout_s = -5.0;
  negative.battery_margin = -0.1;
  const std::vector<FieldIssue> invalid = validateMissionPolicy(negative);
  EXPECT_TRUE(hasError(invalid, "search_timeout_s", "must be > 0"));
  EXPECT_TRUE(hasError(invalid, "battery_margin", "must be >= 0"));
}

}  // namespace
}  // namespace bondline::behaviors
