// The bondline executable as a user runs it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/child_process.hpp"
#include "support/scratch_directory.hpp"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>

namespace {

using ::testing::HasSubstr;

using bondline::testing::CommandResult;
using bondline::testing::runBondline;
using bondline::testing::ScratchDirectory;

TEST(CliTest, EverySubcommandExplainsItself) {
  for (const std::string subcommand :
       {"", "run", "config", "config check", "config schema", "config show", "arm", "arm optimal"}) {
    const CommandResult result = runBondline(subcommand + " --help");
    EXPECT_EQ(result.exit_code, 0) << subcommand;
    EXPECT_THAT(result.output, HasSubstr("Usage")) << subcommand;
  }
}

TEST(CliTest, GivenInvalidScenarioThenExitTwoNamingTheKeyAndNothingRuns) {
  const ScratchDirectory directory;
  const std::string path = (directory / "bad.yaml").string();
  std::ofstream(path) << "scenario: {name: bad}\nvehicles:\n  manipulator: {type: manipulator, airframe: {mass: -2}}\n";
  const CommandResult check = runBondline("config check " + path);
  EXPECT_EQ(check.exit_code, 2);
  EXPECT_THAT(check.output, HasSubstr("vehicles.manipulator.airframe.mass: must be > 0, got -2"));
  const CommandResult run = runBondline("run " + path + " --out " + (directory / "run").string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.output, HasSubstr("nothing was started"));
  EXPECT_FALSE(std::filesystem::exists(directory / "run"));
}

TEST(CliTest, GivenAMissionOutOfRangeThenConfigCheckAndRunExitTwoNamingTheMissionField) {
  const ScratchDirectory directory;
  std::ifstream original(BONDLINE_SOURCE_DIR "/configs/scenarios/bridge_mission.yaml");
  std::stringstream text;
  text << original.rdbuf();
  std::string yaml = text.str();
  const std::string force = "force_n: 5.0";
  const std::size_t at = yaml.find(force);
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, force.size(), "force_n: 80.0");  // the mission spec allows 0.1..50 N
  const std::string path = (directory / "bad_mission.yaml").string();
  std::ofstream(path) << yaml;

  const CommandResult check = runBondline("config check " + path);
  EXPECT_EQ(check.exit_code, 2) << check.output;
  EXPECT_THAT(check.output, HasSubstr("missions.pier_wall.force_n: must be within [0.1, 50] N, got 80"));
  const CommandResult run = runBondline("run " + path + " --quiet --out " + (directory / "run").string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.output, HasSubstr("nothing was started"));
  EXPECT_FALSE(std::filesystem::exists(directory / "run"));
}

TEST(CliTest, GivenTheMissionScenariosThenConfigCheckAcceptsThem) {
  for (const std::string name : {"bridge_mission.yaml", "bridge_mission_incline.yaml"}) {
    const CommandResult check = runBondline("config check " BONDLINE_SOURCE_DIR "/configs/scenarios/" + name);
    EXPECT_EQ(check.exit_code, 0) << name << ": " << check.output;
    EXPECT_THAT(check.output, HasSubstr("valid scenario")) << name;
  }
}

TEST(CliTest, GivenBadFlagsThenClearErrors) {
  EXPECT_NE(runBondline("run --rtf -1").exit_code, 0);
  const CommandResult missing = runBondline("run /no/such/scenario.yaml");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.output, HasSubstr("no such file, and not an embedded scenario"));
}

TEST(CliTest, GivenEmbeddedFlyScenarioWhenRunThenReportHasTheContractFields) {
  const ScratchDirectory directory;
  const std::string report = (directory / "r.json").string();
  const CommandResult run =
      runBondline("run " BONDLINE_SOURCE_DIR "/configs/scenarios/fly.yaml --quiet --no-plots --out " +
                  (directory / "run").string() + " --report " + report);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::ifstream file(report);
  const auto json = nlohmann::json::parse(file);
  EXPECT_EQ(json["scenario"], "fly");
  EXPECT_EQ(json["outcome"], "completed");
  EXPECT_GT(json["real_time_factor"].get<double>(), 1.0);
  ASSERT_EQ(json["vehicles"].size(), 2u);
  for (const auto& vehicle : json["vehicles"]) {
    EXPECT_EQ(vehicle["collisions"], 0);
    EXPECT_LT(vehicle["tracking_rms_m"].get<double>(), 0.1);
  }
  EXPECT_TRUE(std::filesystem::exists(directory / "run" / "telemetry_sprayer.csv"));
  EXPECT_TRUE(std::filesystem::exists(directory / "run" / "run.json"));
  // The folder's front page, printed, linking every file the run wrote.
  const std::filesystem::path index = directory / "run" / "index.html";
  EXPECT_THAT(run.output, HasSubstr("run report: " + index.string()));
  std::ifstream page_file(index);
  const std::string page((std::istreambuf_iterator<char>(page_file)), std::istreambuf_iterator<char>());
  EXPECT_THAT(page, HasSubstr("<h1>fly: <span class=\"completed\">completed</span></h1>"));
  ASSERT_FALSE(json["files"].empty());
  for (const auto& written : json["files"]) {
    EXPECT_THAT(page, HasSubstr("<a href=\"" + written.get<std::string>() + "\">")) << written;
  }
}

// A sweep's run folder gets its front page too (issue 17, item 7): printed,
// a row per point linking the point's own page, which exists.
TEST(CliTest, GivenASweepWhenRunThenItsFolderHasAnIndexLinkingEveryPointsReport) {
  const ScratchDirectory directory;
  std::ifstream source(BONDLINE_SOURCE_DIR "/configs/scenarios/beta_sweep.yaml");
  std::string text((std::istreambuf_iterator<char>(source)), std::istreambuf_iterator<char>());
  const auto replace = [&text](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("beta_sweep: [0.0, 0.25, 0.5, 0.75, 1.0]", "beta_sweep: [0.0, 1.0]");
  replace("hold_s: 20", "hold_s: 2");
  std::ofstream(directory / "short_sweep.yaml") << text;
  const std::filesystem::path folder = directory / "run";
  const CommandResult run =
      runBondline("run " + (directory / "short_sweep.yaml").string() + " --quiet --no-plots --out " + folder.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::filesystem::path index = folder / "index.html";
  EXPECT_THAT(run.output, HasSubstr("run report: " + index.string()));
  std::ifstream page_file(index);
  const std::string page((std::istreambuf_iterator<char>(page_file)), std::istreambuf_iterator<char>());
  EXPECT_THAT(page, HasSubstr("<h1>beta_sweep: <span class=\"completed\">completed</span></h1>"));
  EXPECT_THAT(page, HasSubstr("<a href=\"sweep.json\">"));
  for (const char* point : {"beta_0.00", "beta_1.00"}) {
    const std::string name = point;
    EXPECT_THAT(page, HasSubstr("<a href=\"" + name + "/index.html\">report</a>")) << name;
    EXPECT_TRUE(std::filesystem::exists(folder / name / "index.html")) << name;
    EXPECT_TRUE(std::filesystem::exists(folder / name / "telemetry_manipulator.csv")) << name;
  }
}

TEST(CliTest, ArmOptimalPrintsTheOptimalPoseAndItsMeasures) {
  const CommandResult result = runBondline("arm optimal --delta-deg 0");
  EXPECT_EQ(result.exit_code, 0);
  // delta = 0 has two mirror-image optima of equal value; the stated tie-break
  // (ArmKinematics::optimalPose: the larger q2) picks this one, q2 = +0.953
  // (ArmKinematicsTest.GivenZeroApproachAngleThenTheMirrorImageTieGoes...).
  EXPECT_THAT(result.output, HasSubstr("q* = [-0.1505"));
  EXPECT_THAT(result.output, HasSubstr("dexterity"));
  EXPECT_THAT(result.output, HasSubstr("reach"));
  EXPECT_THAT(result.output, HasSubstr("limits"));
  EXPECT_NE(runBondline("arm optimal --delta-deg 500").exit_code, 0);
}

TEST(CliTest, SchemaListsKeysWithUnits) {
  const CommandResult schema = runBondline("config schema");
  EXPECT_EQ(schema.exit_code, 0);
  EXPECT_THAT(schema.output, HasSubstr("| vehicles.<id>.airframe.mass | number | kg | 2.083 | > 0 |"));
}

// docs/CONFIGURATION.md's table of every key is the schema's output, line for
// line: a parameter added, moved or re-ranged without the docs fails here.
TEST(CliTest, GivenTheConfigurationDocThenItsTableOfEveryKeyIsTheSchema) {
  const CommandResult schema = runBondline("config schema", false);
  ASSERT_EQ(schema.exit_code, 0);
  std::ifstream document(std::string(BONDLINE_SOURCE_DIR) + "/docs/CONFIGURATION.md");
  ASSERT_TRUE(document) << "docs/CONFIGURATION.md";
  std::string table;
  bool inside = false;
  for (std::string line; std::getline(document, line);) {
    if (line.rfind("| key | type |", 0) == 0) inside = true;
    if (inside && line.rfind("|", 0) != 0) break;
    if (inside) table += line + "\n";
  }
  EXPECT_EQ(table, schema.output) << "regenerate the table with `bondline config schema`";
}

}  // namespace
