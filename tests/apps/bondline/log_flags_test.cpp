// --log-level, --log-format and --log-file as a user gives them: a real
// `bondline run` whose stderr under --log-format json is one JSON object per
// line, the level filtering what is written, bad values refused with exit 2
// and the flag named, and the flags accepted by every subcommand.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "support/child_process.hpp"
#include "support/scratch_directory.hpp"

namespace bondline::testing {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

const std::set<std::string> kLevels{"trace", "debug", "info", "warn", "error"};
const std::set<std::string> kComponents{"sim", "agents", "behaviors", "orchestrator", "bus",
                                        "api", "runner", "service",   "cli"};

std::vector<std::string> linesOf(const std::string& path) {
  std::ifstream file(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(file, line);) lines.push_back(line);
  return lines;
}

// Every line is an object with the required fields, of a known level and
// component, its time ISO-8601 UTC; returns the parsed lines.
std::vector<json> expectJsonLines(const std::vector<std::string>& lines) {
  const std::regex iso_utc(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z)");
  std::vector<json> parsed;
  for (const std::string& text : lines) {
    const json line = json::parse(text, nullptr, false);
    EXPECT_TRUE(line.is_object()) << "not a JSON object: " << text;
    if (!line.is_object()) continue;
    for (const char* field : {"time", "level", "component", "message"}) {
      EXPECT_TRUE(line.contains(field) && line[field].is_string()) << field << " missing in " << text;
    }
    if (!line.contains("time") || !line.contains("level") || !line.contains("component")) continue;
    EXPECT_TRUE(std::regex_match(line["time"].get<std::string>(), iso_utc)) << text;
    EXPECT_TRUE(kLevels.contains(line["level"].get<std::string>())) << text;
    EXPECT_TRUE(kComponents.contains(line["component"].get<std::string>())) << text;
    for (const char* optional_field : {"mission", "vehicle"}) {
      if (line.contains(optional_field)) {
        EXPECT_TRUE(line[optional_field].is_string()) << text;
      }
    }
    parsed.push_back(line);
  }
  return parsed;
}

CommandResult runFly(const ScratchDirectory& directory, const std::string& log_flags, const std::string& stderr_path) {
  return runCommand("exec " BONDLINE_BINARY " run " BONDLINE_SOURCE_DIR "/configs/scenarios/fly.yaml --quiet --no-plots"
                    " --out " + directory.path("run") + " " + log_flags + " 2>" + stderr_path,
                    /*with_stderr=*/false);
}

TEST(LogFlagsTest, GivenJsonFormatThenEveryStderrLineOfARunIsAJsonObjectWithTheFields) {
  const ScratchDirectory directory;
  const std::string stderr_path = directory.path("stderr.txt");
  const CommandResult run = runFly(directory, "--log-format json --log-level debug", stderr_path);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("fly: completed")) << "the summary for people stays on stdout";
  const std::vector<std::string> lines = linesOf(stderr_path);
  ASSERT_FALSE(lines.empty()) << "debug lines expected from the world and the agents";
  const std::vector<json> parsed = expectJsonLines(lines);
  ASSERT_EQ(parsed.size(), lines.size());
  std::set<std::string> components;
  std::set<std::string> vehicles;
  for (const json& line : parsed) {
    components.insert(line["component"].get<std::string>());
    if (line.contains("vehicle")) vehicles.insert(line["vehicle"].get<std::string>());
  }
  EXPECT_TRUE(components.contains("sim")) << "the world's vehicles, at debug";
  EXPECT_TRUE(components.contains("agents")) << "the agents' goals, at debug";
  EXPECT_TRUE(components.contains("cli"));
  EXPECT_EQ(vehicles, (std::set<std::string>{"manipulator", "sprayer"})) << "the vehicle where the line knows it";
}

TEST(LogFlagsTest, GivenALevelThenNothingBelowItIsWritten) {
  const ScratchDirectory directory;
  const std::string debug_path = directory.path("debug.txt");
  ASSERT_EQ(runFly(directory, "--log-format json --log-level debug", debug_path).exit_code, 0);
  std::size_t debug_lines = 0;
  for (const json& line : expectJsonLines(linesOf(debug_path))) debug_lines += line["level"] == "debug";
  EXPECT_GT(debug_lines, 0u);

  const std::string warn_path = directory.path("warn.txt");
  ASSERT_EQ(runFly(directory, "--log-format json --log-level warn", warn_path).exit_code, 0);
  for (const json& line : expectJsonLines(linesOf(warn_path))) {
    EXPECT_TRUE(line["level"] == "warn" || line["level"] == "error") << line.dump();
  }

  const std::string off_path = directory.path("off.txt");
  ASSERT_EQ(runFly(directory, "--log-level off", off_path).exit_code, 0);
  EXPECT_TRUE(linesOf(off_path).empty()) << "off writes nothing";

  // The default is warn, as the commands were before: a clean run logs nothing.
  const std::string default_path = directory.path("default.txt");
  ASSERT_EQ(runFly(directory, "", default_path).exit_code, 0);
  EXPECT_TRUE(linesOf(default_path).empty()) << linesOf(default_path).front();
}

TEST(LogFlagsTest, GivenALogFileThenTheLinesGoThereAndStderrStaysClean) {
  const ScratchDirectory directory;
  const std::string log_path = directory.path("bondline.log");
  const std::string stderr_path = directory.path("stderr.txt");
  ASSERT_EQ(runFly(directory, "--log-format json --log-level debug --log-file " + log_path, stderr_path).exit_code, 0);
  EXPECT_TRUE(linesOf(stderr_path).empty());
  const std::vector<std::string> lines = linesOf(log_path);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(expectJsonLines(lines).size(), lines.size());
}

TEST(LogFlagsTest, GivenBadValuesThenExitTwoNamesTheFlagAndListsTheChoices) {
  const ScratchDirectory directory;
  const CommandResult level = runBondline("run fly --log-level loud --out " + directory.path("run"));
  EXPECT_EQ(level.exit_code, 2);
  EXPECT_THAT(level.output, HasSubstr("--log-level 'loud': must be one of trace, debug, info, warn, error, off"));
  EXPECT_FALSE(std::filesystem::exists(directory.path("run"))) << "nothing was started";

  const CommandResult format = runBondline("config schema --log-format xml");
  EXPECT_EQ(format.exit_code, 2);
  EXPECT_THAT(format.output, HasSubstr("--log-format 'xml': must be one of text, json"));

  const std::string journal = directory.path("journal.sqlite");
  const CommandResult file =
      runBondline("serve --listen 127.0.0.1:0 --journal " + journal + " --log-file " + directory.path("no/dir/x.log"));
  EXPECT_EQ(file.exit_code, 2);
  EXPECT_THAT(file.output, HasSubstr("--log-file " + directory.path("no/dir/x.log") + ": cannot open"));
  EXPECT_FALSE(std::filesystem::exists(journal)) << "nothing was started";

  const CommandResult missing = runBondline("config schema --log-level");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_THAT(missing.output, HasSubstr("--log-level"));
}

TEST(LogFlagsTest, EverySubcommandTakesTheFlags) {
  for (const std::string subcommand : {"run", "config check", "config schema", "config show", "arm optimal", "plan",
                                       "detect", "mission submit", "mission list", "serve", "sim"}) {
    const CommandResult help = runBondline(subcommand + " --help");
    EXPECT_EQ(help.exit_code, 0) << subcommand;
    EXPECT_THAT(help.output, HasSubstr("--log-level")) << subcommand;
    EXPECT_THAT(help.output, HasSubstr("--log-format")) << subcommand;
  }
  EXPECT_EQ(runBondline("config schema --log-level off --log-format json").exit_code, 0);
  EXPECT_EQ(runBondline("--log-level debug config schema").exit_code, 0) << "before the subcommand too";
  const CommandResult arm = runBondline("arm optimal --delta-deg 0 --log-level trace --log-format json", false);
  EXPECT_EQ(arm.exit_code, 0);
  EXPECT_THAT(arm.output, HasSubstr("q* = [")) << "the command's own output is unchanged";
}

}  // namespace
}  // namespace bondline::testing
