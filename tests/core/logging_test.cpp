// The logging path: the JSON line (escaping, fields, time), the text line,
// levels and their filtering, and a file sink read back line by line.
#include "bondline/core/logging.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <tuple>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "support/scratch_directory.hpp"

namespace bondline::logging {
namespace {

using nlohmann::json;

// 2025-12-25T05:30:00.123Z as nanoseconds since the epoch (date -u -d ... +%s: 1766640600).
constexpr long long kChristmasMorning_ns = 1'766'640'600'123'456'789LL;

std::vector<std::string> linesOf(const std::string& path) {
  std::ifstream file(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(file, line);) lines.push_back(line);
  return lines;
}

// Every test leaves the loggers as a program starts with them.
class LoggingTest : public ::testing::Test {
 protected:
  ~LoggingTest() override { std::ignore = configure(Settings{}); }
};

TEST_F(LoggingTest, JsonLineHasTheFieldsAndTheTimeInIsoUtcWithMilliseconds) {
  const json line = json::parse(jsonLine(kChristmasMorning_ns, Level::warn, "bus", {"m-1", "sprayer"}, "goal lost"));
  EXPECT_EQ(line["time"], "2025-12-25T05:30:00.123Z");
  EXPECT_EQ(line["level"], "warn");
  EXPECT_EQ(line["component"], "bus");
  EXPECT_EQ(line["mission"], "m-1");
  EXPECT_EQ(line["vehicle"], "sprayer");
  EXPECT_EQ(line["message"], "goal lost");
  EXPECT_EQ(json::parse(jsonLine(0, Level::info, "api", {}, "x"))["time"], "1970-01-01T00:00:00.000Z");
}

TEST_F(LoggingTest, JsonLineLeavesOutTheMissionAndVehicleItDoesNotKnow) {
  const json line = json::parse(jsonLine(kChristmasMorning_ns, Level::info, "api", {}, "listening"));
  EXPECT_FALSE(line.contains("mission"));
  EXPECT_FALSE(line.contains("vehicle"));
  const json vehicle_only = json::parse(jsonLine(kChristmasMorning_ns, Level::info, "bus", {{}, "manipulator"}, "alive"));
  EXPECT_FALSE(vehicle_only.contains("mission"));
  EXPECT_EQ(vehicle_only["vehicle"], "manipulator");
}

TEST_F(LoggingTest, JsonLineEscapesQuotesBackslashesControlCharactersAndBadUtf8) {
  const std::string nasty = "say \"hi\"\\ then\nnew line\ttab \x01 bell\x07 end";
  const std::string text = jsonLine(kChristmasMorning_ns, Level::error, "api", {"m\"1", "v\\1"}, nasty);
  EXPECT_EQ(text.find('\n'), std::string::npos) << "one line per record";
  const json line = json::parse(text);
  EXPECT_EQ(line["message"], nasty) << "the message survives the round trip exactly";
  EXPECT_EQ(line["mission"], "m\"1");
  EXPECT_EQ(line["vehicle"], "v\\1");
  EXPECT_NE(text.find("\\u0001"), std::string::npos) << text;

  // Bytes that are not UTF-8 (a path, a peer's garbage) become U+FFFD, never a broken line.
  const std::string invalid = "bad \xff\xfe bytes";
  const json replaced = json::parse(jsonLine(kChristmasMorning_ns, Level::warn, "bus", {}, invalid));
  EXPECT_EQ(replaced["message"], "bad \xEF\xBF\xBD\xEF\xBF\xBD bytes");
  const std::string accented = "pont d'Avignon \xC3\xA9t\xC3\xA9";
  EXPECT_EQ(json::parse(jsonLine(0, Level::info, "sim", {}, accented))["message"], accented);
}

TEST_F(LoggingTest, TextLineReadsAsTimeLevelComponentMessageAndContext) {
  EXPECT_EQ(textLine(kChristmasMorning_ns, Level::warn, "bus", {"m-1", "sprayer"}, "goal lost"),
            "2025-12-25T05:30:00.123Z warn  bus: goal lost (mission m-1, vehicle sprayer)");
  EXPECT_EQ(textLine(kChristmasMorning_ns, Level::error, "api", {}, "x"), "2025-12-25T05:30:00.123Z error api: x");
}

TEST_F(LoggingTest, NumbersInMessagesHaveTheDecimalsAsked) {
  EXPECT_EQ(fixed(61.2), "61.20");
  EXPECT_EQ(fixed(-0.004), "-0.00");
  EXPECT_EQ(fixed(0.12345, 3), "0.123");
  EXPECT_EQ(fixed(1957.06, 0), "1957");
}

TEST_F(LoggingTest, LevelAndFormatNamesReadBackAndUnknownNamesAreRefused) {
  for (const Level level : {Level::trace, Level::debug, Level::info, Level::warn, Level::error, Level::off}) {
    EXPECT_EQ(levelFromName(levelName(level)), level);
  }
  EXPECT_EQ(levelNames(), "trace, debug, info, warn, error, off");
  EXPECT_EQ(formatFromName("json"), Format::json);
  EXPECT_EQ(formatFromName("text"), Format::text);
  EXPECT_FALSE(levelFromName("warning"));
  EXPECT_FALSE(levelFromName("INFO"));
  EXPECT_FALSE(formatFromName("xml"));
}

TEST_F(LoggingTest, ConfiguredLevelFiltersEveryComponentAndTheFileGetsOneJsonObjectPerLine) {
  const testing::ScratchDirectory directory;
  const std::string path = directory.path("log.jsonl");
  ASSERT_TRUE(configure({Level::info, Format::json, path}).ok());
  const Logger bus = logger(Component::bus);
  const Logger orchestrator = logger(Component::orchestrator);
  EXPECT_FALSE(bus.enabled(Level::debug));
  EXPECT_TRUE(bus.enabled(Level::info));
  bus.debug("not written");
  bus.info("alive", {{}, "sprayer"});
  orchestrator.trace("not written either");
  orchestrator.warn("preflight -> spray/transit", {"m-7", {}});
  logger(Component::api).error("quote \" and newline \n inside");
  flush();

  const std::vector<std::string> lines = linesOf(path);
  ASSERT_EQ(lines.size(), 3u);
  const std::regex iso_utc(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z)");
  for (const std::string& text : lines) {
    const json line = json::parse(text);
    for (const char* field : {"time", "level", "component", "message"}) EXPECT_TRUE(line.contains(field)) << text;
    EXPECT_TRUE(std::regex_match(line["time"].get<std::string>(), iso_utc)) << text;
  }
  EXPECT_EQ(json::parse(lines[0])["component"], "bus");
  EXPECT_EQ(json::parse(lines[0])["vehicle"], "sprayer");
  EXPECT_EQ(json::parse(lines[1])["level"], "warn");
  EXPECT_EQ(json::parse(lines[1])["mission"], "m-7");
  EXPECT_EQ(json::parse(lines[2])["message"], "quote \" and newline \n inside");

  ASSERT_TRUE(configure({Level::off, Format::json, path}).ok());
  logger(Component::api).error("off means nothing at all");
  flush();
  EXPECT_EQ(linesOf(path).size(), 3u) << "appended to, and nothing written at off";
}

TEST_F(LoggingTest, GivenAFileThatCannotBeOpenedThenConfigureFailsAndKeepsTheLoggersAsTheyWere) {
  const testing::ScratchDirectory directory;
  const std::string path = directory.path("kept.jsonl");
  ASSERT_TRUE(configure({Level::debug, Format::json, path}).ok());
  const auto refused = configure({Level::error, Format::text, directory.path("no/such/dir/log.txt")});
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.code(), LoggingCode::cannot_open);
  EXPECT_NE(refused.message().find("no/such/dir/log.txt"), std::string::npos) << refused.message();
  logger(Component::sim).debug("still debug, still json, still this file");
  flush();
  const std::vector<std::string> lines = linesOf(path);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(json::parse(lines[0])["level"], "debug");
}

}  // namespace
}  // namespace bondline::logging
