// The one reader of a mission: the same document as a scenario file's
// `missions:` entry (YAML) and as a mission's JSON form gives the same mission,
// and the same bad input gives the same issues, word for word.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "bondline/core/mission_spec.hpp"
#include "bondline/scenario/scenario_parameters.hpp"

namespace bondline {
namespace {

using nlohmann::json;

constexpr const char* kScenarioHead = R"(scenario: {name: reader}
world: {bridge: [{name: wall, center: [7.0, 0.0, 3.0], size: [2.0, 4.0, 6.0]}]}
vehicles:
  sprayer: {type: sprayer, start: {position: [0, -2, 0]}}
  manipulator: {type: manipulator, start: {position: [0, 2, 0]}}
missions:
)";

json validMission() {
  return {{"id", "m1"},        {"target", {6.0, 0.0, 3.0}},     {"normal", {-1.0, 0.0, 0.0}},
          {"force_n", 5.0},    {"cure_s", 300.0},               {"worklife_s", 600.0},
          {"sensor", "accelerometer"}, {"sprayer", "sprayer"}, {"manipulator", "manipulator"}};
}

struct Read {
  std::optional<MissionSpec> spec;  // when there was no issue
  std::vector<FieldIssue> issues;   // fields relative to the mission
};

// JSON is YAML's flow syntax: the same text is the scenario's entry, keyed by its id.
Read readAsYaml(json mission) {
  const std::string id = mission.value("id", "m1");
  mission.erase("id");
  const std::string text = std::string(kScenarioHead) + "  \"" + id + "\": " + mission.dump() + "\n";
  try {
    const ScenarioParameters scenario = loadScenarioText(text, "reader");
    EXPECT_EQ(scenario.missions.size(), 1u);
    return {scenario.missions.at(0).mission, {}};
  } catch (const ConfigError& error) {
    Read read;
    const std::string prefix = "missions." + id + ".";
    for (FieldIssue issue : error.errors().issues()) {
      EXPECT_EQ(issue.field.rfind(prefix, 0), 0u) << issue.text() << " is not the mission's";
      issue.field.erase(0, prefix.size());
      read.issues.push_back(issue);
    }
    return read;
  }
}

Read readAsJson(const json& mission) {
  MissionSpec spec;
  std::vector<FieldIssue> issues = missionSpecFromJson(mission, spec);
  if (issues.empty()) return {spec, {}};
  return {std::nullopt, issues};
}

std::vector<std::string> texts(const std::vector<FieldIssue>& issues) {
  std::vector<std::string> text;
  for (const FieldIssue& issue : issues) text.push_back(issue.text());
  return text;
}

TEST(MissionReader, GivenTheSameDocumentThenYamlAndJsonGiveTheSameMissionOrTheSameIssues) {
  struct Case {
    const char* what;
    json mission;
    std::vector<std::string> issues;  // empty: valid
  };
  const auto with = [](const char* key, json value) {
    json mission = validMission();
    mission[key] = std::move(value);
    return mission;
  };
  const auto without = [](const char* key) {
    json mission = validMission();
    mission.erase(key);
    return mission;
  };
  json several = validMission();
  several["force_n"] = "strong";
  several["cure_s"] = 0;
  several["colour"] = "red";
  several.erase("sensor");
  const std::vector<Case> cases{
      {"valid", validMission(), {}},
      {"valid with hints",
       with("hints", {{"detect_standoff_m", 2.5}, {"approach_speed_mps", 0.2}}),
       {}},
      {"number as text", with("force_n", "5"), {"force_n: must be a number, got a string"}},
      {"boolean for a number", with("cure_s", true), {"cure_s: must be a number, got a boolean"}},
      {"missing required", without("worklife_s"), {"worklife_s: is required"}},
      {"missing vehicle", without("sprayer"), {"sprayer: is required"}},
      {"out of range", with("force_n", 80), {"force_n: must be within [0.1, 50] N, got 80"}},
      {"spray time out of range", with("spray_duration_s", 200), {"spray_duration_s: must be within [0.1, 120] s, got 200"}},
      {"normal not unit", with("normal", {0.0, 0.0, 2.0}), {"normal: must be a unit vector, got length 2"}},
      {"short target", with("target", {1.0, 2.0}),
       {"target: must be an array of 3 numbers [x, y, z] in metres, world frame"}},
      {"text in the normal", with("normal", {0.0, "up", 1.0}),
       {"normal: must be an array of 3 numbers [x, y, z], a unit vector in the world frame"}},
      {"misspelt field", with("forse_n", 5), {"forse_n: unknown field (did you mean 'force_n'?)"}},
      {"unknown hint", with("hints", {{"speed", 1.0}}), {"hints.speed: unknown field"}},
      {"hint out of range", with("hints", {{"approach_speed_mps", 9.0}}),
       {"hints.approach_speed_mps: must be within [0, 2] m/s, got 9"}},
      {"hints not a mapping", with("hints", 3), {"hints: must be an object, got a number"}},
      {"empty sensor", with("sensor", ""), {"sensor: must be 1 to 64 characters, got 0"}},
      {"sensor with a line break", with("sensor", "a\nb"),
       {"sensor: must be 1 to 64 characters without control characters (NUL, tab, CR, LF, ESC, ...)"}},
      {"sensor of 65 characters", with("sensor", std::string(65, 'x')), {"sensor: must be 1 to 64 characters, got 65"}},
      {"bad id", with("id", "has space"),
       {"id: must be 1 to 64 characters of letters, digits, '_', '-' or '.', and not '.' or '..'"}},
      {"id '..'", with("id", ".."), {"id: must be 1 to 64 characters of letters, digits, '_', '-' or '.', and not '.' or '..'"}},
      {"worklife of a second", with("worklife_s", 1), {"worklife_s: must be within [30, 86400] s, got 1"}},
      {"worklife shorter than the spray and the way to contact", with("worklife_s", 33),
       {"worklife_s: must be at least spray_duration_s + 30 s = 34 s: it starts with the spray, and reaching contact "
        "after it takes longer"}},
      {"several", several,
       {"force_n: must be a number, got a string", "sensor: is required", "colour: unknown field",
        "cure_s: must be within [1, 3600] s, got 0"}},
  };
  for (const Case& given : cases) {
    SCOPED_TRACE(given.what);
    const Read yaml = readAsYaml(given.mission);
    const Read json = readAsJson(given.mission);
    EXPECT_EQ(texts(yaml.issues), given.issues);
    EXPECT_EQ(texts(json.issues), given.issues);
    if (given.issues.empty()) {
      ASSERT_TRUE(yaml.spec && json.spec);
      EXPECT_EQ(missionSpecToJson(*yaml.spec), missionSpecToJson(*json.spec));
      EXPECT_EQ(yaml.spec->spray_duration_s, kDefaultSprayDurationS);
    }
  }
}

// A scenario knows its world and its resin (world.bond: window 1-25 N, cure
// 300 s, worklife 600 s by default), so its missions are checked against
// them too: a mission the JSON reader alone accepts may not bond here.
TEST(MissionReader, GivenAScenarioMissionOffTheFaceOrBeyondTheResinThenTheFieldIsNamedWithTheLimit) {
  struct Case {
    const char* what;
    const char* key;
    json value;
    std::string issue;
  };
  const std::vector<Case> cases{
      {"target 3 m in front of the wall", "target", {3.0, 0.0, 3.0},
       "target: not on a bridge element's surface: 3.000 m from the nearest, 'wall' (tolerance 0.02 m)"},
      {"target 5 cm inside the wall", "target", {6.05, 0.0, 3.0},
       "target: not on a bridge element's surface: 0.050 m from the nearest, 'wall' (tolerance 0.02 m)"},
      {"normal 10 degrees off the face", "normal", {-0.984808, 0.173648, 0.0},
       "normal: 10.0 deg off the normal of the face it is on (-1.000, 0.000, 0.000, of 'wall'); at most 5 deg"},
      {"normal into the wall", "normal", {1.0, 0.0, 0.0},
       "normal: points into bridge element 'wall': it must point out of the surface"},
      {"force above the resin's window", "force_n", 30.0,
       "force_n: 30 N is outside the resin's curing window [1, 25] N (world.bond)"},
      {"force below it", "force_n", 0.5, "force_n: 0.5 N is outside the resin's curing window [1, 25] N (world.bond)"},
      {"cure shorter than the resin's", "cure_s", 100.0,
       "cure_s: 100 s is shorter than the resin needs under force, 300 s (world.bond.cure_s)"},
      {"worklife longer than the resin's", "worklife_s", 900.0,
       "worklife_s: 900 s is longer than the resin's worklife, 600 s (world.bond.worklife_s)"},
  };
  for (const Case& given : cases) {
    SCOPED_TRACE(given.what);
    json mission = validMission();
    mission[given.key] = given.value;
    EXPECT_EQ(texts(readAsYaml(mission).issues), std::vector<std::string>{given.issue});
  }
  // Inside the resin's window but beyond what the manipulator can hold on a
  // wall (agents/contact/reachable_force.hpp: here the tilt binds, at
  // m g tan(0.85 max_tilt) = 12.9 N for the 2.34 kg vehicle in still air).
  json strong = validMission();
  strong["force_n"] = 20.0;
  const std::vector<std::string> refused = texts(readAsYaml(strong).issues);
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_EQ(refused.front().rfind("force_n: 20.0 N is more than manipulator 'manipulator' can hold on this face: at "
                                  "most 12.9 N (limited by tilt",
                                  0),
            0u)
      << refused.front();
  json reachable = validMission();
  reachable["force_n"] = 12.0;
  EXPECT_TRUE(readAsYaml(reachable).issues.empty());
  // Within the tolerances: 1.5 cm off the face, 4 degrees off its normal.
  json near = validMission();
  near["target"] = {5.985, 0.0, 3.0};
  near["normal"] = {-0.997564, 0.069756, 0.0};
  EXPECT_TRUE(readAsYaml(near).issues.empty()) << texts(readAsYaml(near).issues).front();
}

TEST(MissionReader, GivenAMissionPolicySectionThenItsFiguresAreReadAndBadOnesNamed) {
  const ScenarioParameters scenario = loadScenarioText(
      std::string(kScenarioHead) + "mission_policy: {search_timeout_s: 12, lock_detections: 5, cure_margin_s: 0}\n", "p");
  EXPECT_EQ(scenario.mission_policy.search_timeout_s, 12.0);
  EXPECT_EQ(scenario.mission_policy.lock_detections, 5);
  EXPECT_EQ(scenario.mission_policy.cure_margin_s, 0.0);
  EXPECT_EQ(scenario.mission_policy.lock_timeout_s, behaviors::MissionPolicy{}.lock_timeout_s) << "defaults kept";
  try {
    loadScenarioText(std::string(kScenarioHead) + "mission_policy: {lock_timeout_s: 0, serch_timeout_s: 3}\n", "p");
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& error) {
    std::vector<std::string> issues;
    for (const FieldIssue& issue : error.errors().issues()) issues.push_back(issue.text());
    EXPECT_EQ(issues, (std::vector<std::string>{"mission_policy.lock_timeout_s: must be > 0, got 0",
                                                "mission_policy.serch_timeout_s: unknown key (did you mean 'search_timeout_s'?)"}));
  }
}

TEST(MissionReader, GivenAScenarioMissionThenItsScheduleAndVehicleRolesAreChecked) {
  json mission = validMission();
  mission.erase("id");
  mission["submit_at_s"] = 12.5;
  const ScenarioParameters scenario = loadScenarioText(std::string(kScenarioHead) + "  m1: " + mission.dump() + "\n", "x");
  ASSERT_EQ(scenario.missions.size(), 1u);
  EXPECT_EQ(scenario.missions[0].submit_at_s, 12.5);
  EXPECT_EQ(scenario.missions[0].mission.id, "m1");

  mission["submit_at_s"] = -1;
  mission["sprayer"] = "manipulator";
  try {
    loadScenarioText(std::string(kScenarioHead) + "  m1: " + mission.dump() + "\n", "x");
    FAIL() << "a negative submit time and a manipulator as the sprayer were accepted";
  } catch (const ConfigError& error) {
    EXPECT_EQ(texts(error.errors().issues()),
              (std::vector<std::string>{"missions.m1.submit_at_s: must be >= 0, got -1",
                                        "missions.m1.manipulator: must differ from the sprayer",
                                        "missions.m1.sprayer: vehicle 'manipulator' is a manipulator, not a sprayer"}));
  }
}

TEST(MissionReader, GivenARequestThenTheSiteAndTheServiceTeamFillTheMission) {
  const SiteCatalog sites({{"pier-wall", Vector3(6.0, 0.0, 3.0), -Vector3::UnitX(), ""}});
  MissionReadOptions options;
  options.place = MissionReadOptions::Place::site;
  options.sites = &sites;
  options.id = MissionReadOptions::Id::optional;
  options.default_sprayer_id = "s1";
  options.default_manipulator_id = "m1";
  const FieldValue request = fieldValueFromJson(
      {{"site", "pier-wall"}, {"force_n", 5.0}, {"cure_s", 30.0}, {"worklife_s", 600.0}, {"sensor", "strain"}});
  std::vector<FieldIssue> issues;
  FieldReader reader(request, "", issues);
  const MissionReading reading = readMission(reader, options);
  ASSERT_TRUE(reading.issues.empty()) << joinFieldIssues(reading.issues);
  EXPECT_EQ(reading.site_name, std::optional<std::string>("pier-wall"));
  EXPECT_TRUE(reading.spec.id.empty());
  EXPECT_EQ(reading.spec.target, Vector3(6.0, 0.0, 3.0));
  EXPECT_EQ(reading.spec.sprayer_id, "s1");
  EXPECT_EQ(reading.spec.manipulator_id, "m1");

  const FieldValue unknown = fieldValueFromJson({{"site", "deck"}, {"force_n", 80.0}, {"cure_s", 30.0},
                                                 {"worklife_s", 600.0}, {"sensor", "strain"}, {"target", {1, 2, 3}}});
  std::vector<FieldIssue> refused;
  FieldReader unknown_reader(unknown, "", refused);
  EXPECT_EQ(texts(readMission(unknown_reader, options).issues),
            (std::vector<std::string>{"site: unknown site 'deck' (known: pier-wall)", "target: unknown field",
                                      "force_n: must be within [0.1, 50] N, got 80"}));
}

TEST(MissionReader, GivenTheSchemaThenEveryMissionKeyIsDeclaredWithItsUnitAndRange) {
  const std::vector<SchemaEntry> entries = scenarioSchema();
  const auto find = [&](const std::string& path) -> const SchemaEntry* {
    for (const SchemaEntry& entry : entries) {
      if (entry.path == path) return &entry;
    }
    return nullptr;
  };
  const SchemaEntry* force = find("missions.<id>.force_n");
  ASSERT_NE(force, nullptr);
  EXPECT_EQ(force->unit, "N");
  EXPECT_EQ(force->default_text, "required");
  EXPECT_EQ(force->range_text, ">= 0.1 and <= 50");
  const SchemaEntry* spray = find("missions.<id>.spray_duration_s");
  ASSERT_NE(spray, nullptr);
  EXPECT_EQ(spray->default_text, "4");
  for (const char* key : {"missions.<id>.target", "missions.<id>.normal", "missions.<id>.sensor",
                          "missions.<id>.sprayer", "missions.<id>.manipulator", "missions.<id>.submit_at_s",
                          "missions.<id>.hints.detect_standoff_m"}) {
    EXPECT_NE(find(key), nullptr) << key;
  }
}

}  // namespace
}  // namespace bondline
