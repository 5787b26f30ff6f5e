#include "bondline/behaviors/mission_policy.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>


namespace bondline::behaviors {
namespace {

bool hasError(const std::vector<FieldIssue>& errors, const std::string& field, const std::string& reason_part) {
  for (const FieldIssue& error : errors) {
    if (error.field == field && error.reason.find(reason_part) != std::string::npos) return true;
  }
  return false;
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
