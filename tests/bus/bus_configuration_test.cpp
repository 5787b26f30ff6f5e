// The pinned configuration: what it says, that Cyclone really uses it (its
// own trace of the interfaces it selected), that CYCLONEDDS_URI is ignored,
// and that a user-named file which would let Cyclone fall back to its
// defaults is refused before any domain exists.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "bondline/bus/bus_configuration.hpp"
#include "bondline/bus/bus_participant.hpp"
#include "bondline/bus/bus_writer.hpp"
#include "bus/bus_test_support.hpp"
#include "support/scratch_directory.hpp"

namespace {

using namespace bondline::bus;
using bondline::bus::testing::pollUntil;
using bondline::bus::testing::testDomainId;
using ::testing::HasSubstr;
using ::testing::Not;

std::string readText(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

// This process's scratch directory (removed at exit): one subfolder per name.
std::filesystem::path scratchDirectory(const std::string& name) {
  static const bondline::testing::ScratchDirectory scratch;
  const auto directory = scratch / name;
  std::filesystem::remove_all(directory);
  std::filesystem::create_directories(directory);
  return directory;
}

std::filesystem::path writeFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

// Replaces the first `from` in `text` (which must contain it).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(BusConfigurationTest, GivenTheEmbeddedConfigurationThenItIsTheLoopbackFileAndPinsEverything) {
  const BusConfiguration configuration = BusConfiguration::loopback();
  EXPECT_TRUE(configuration.isEmbeddedLoopback());
  EXPECT_EQ(configuration.xml(), readText(std::string(BONDLINE_SOURCE_DIR) + "/configs/dds/loopback.xml"));
  const std::string& xml = configuration.xml();
  EXPECT_THAT(xml, HasSubstr("<Domain Id=\"any\">"));
  EXPECT_THAT(xml, HasSubstr("<Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"));
  EXPECT_THAT(xml, HasSubstr("<AllowMulticast>false</AllowMulticast>"));
  EXPECT_THAT(xml, HasSubstr("<ParticipantIndex>auto</ParticipantIndex>"));
  EXPECT_THAT(xml, HasSubstr("<Peers><Peer address=\"127.0.0.1\"/></Peers>"));
  std::smatch match;
  ASSERT_TRUE(std::regex_search(xml, match, std::regex("<MaxAutoParticipantIndex>(\\d+)</MaxAutoParticipantIndex>")));
  EXPECT_GE(std::stoi(match[1]), 30);
  EXPECT_EQ(configuration.domainConfigurationText(), xml);
  for (const std::uint32_t id : {0u, 42u, 229u, kMaxDomainId}) EXPECT_FALSE(configuration.problemFor(id)) << id;
}

TEST(BusConfigurationTest, GivenADomainThenCycloneSelectsOnlyTheLoopbackInterfaceWithoutMulticast) {
  const auto trace = scratchDirectory("trace") / "cyclone.log";
  {
    BusDomain domain(testDomainId(), BusConfiguration::loopback().withTraceFile(trace));
    BusParticipant participant(domain);
    SkillGoalWriter writer(participant);
  }
  const std::string log = readText(trace);
  ASSERT_FALSE(log.empty()) << "Cyclone wrote no trace to " << trace;
  std::smatch selected;
  ASSERT_TRUE(std::regex_search(log, selected, std::regex("selected interfaces: ([^\\n]*)")));
  EXPECT_TRUE(std::regex_match(selected[1].str(), std::regex("lo \\([^()]*\\)")))
      << "selected: " << selected[1];
  EXPECT_THAT(log, HasSubstr("Domain/General/AllowMulticast/#text: false"));
  EXPECT_THAT(log, HasSubstr("Domain/Discovery/Peers/Peer[@Address]: 127.0.0.1"));
  EXPECT_THAT(log, HasSubstr("ownip: udp/127.0.0.1"));
}

TEST(BusConfigurationTest, GivenCycloneDdsUriSetThenItIsIgnored) {
  // Were it read, Cyclone would fail on the missing file and create nothing.
  const char* previous = std::getenv("CYCLONEDDS_URI");
  const std::string saved = previous ? previous : "";
  setenv("CYCLONEDDS_URI", "file:///nonexistent/bondline-must-not-be-read.xml", 1);
  const auto trace = scratchDirectory("uri") / "cyclone.log";
  {
    BusDomain domain(testDomainId(), BusConfiguration::loopback().withTraceFile(trace));
    BusParticipant participant(domain);
  }
  if (previous) {
    setenv("CYCLONEDDS_URI", saved.c_str(), 1);
  } else {
    unsetenv("CYCLONEDDS_URI");
  }
  const std::string log = readText(trace);
  EXPECT_THAT(log, HasSubstr("selected interfaces: lo ("));
  EXPECT_THAT(log, Not(HasSubstr("bondline-must-not-be-read")));
}

TEST(BusConfigurationTest, GivenAUserFileForThisDomainThenItIsUsed) {
  const std::uint32_t id = testDomainId();
  const std::string xml = replaced(BusConfiguration::loopback().xml(), "Id=\"any\"", "Id=\"" + std::to_string(id) + "\"");
  const auto path = writeFile(scratchDirectory("user") / "site.xml", xml);
  const BusConfiguration configuration = BusConfiguration::fromFile(path);
  EXPECT_FALSE(configuration.isEmbeddedLoopback());
  EXPECT_EQ(configuration.source(), path.string());
  EXPECT_FALSE(configuration.problemFor(id));
  BusDomain domain(id, configuration);
  BusParticipant participant(domain);
  SkillGoalWriter writer(participant);
  EXPECT_EQ(writer.matchedReaderCount(), 0);
}

TEST(BusConfigurationTest, GivenAUserFileForAnotherDomainThenRefusedBeforeAnyDomainExists) {
  const std::uint32_t id = testDomainId();
  const std::string other = std::to_string(id + 1);
  const std::string xml = replaced(BusConfiguration::loopback().xml(), "Id=\"any\"", "Id=\"" + other + "\"");
  const BusConfiguration configuration = BusConfiguration::fromFile(writeFile(scratchDirectory("other") / "o.xml", xml));
  ASSERT_TRUE(configuration.problemFor(id));
  EXPECT_THAT(*configuration.problemFor(id), HasSubstr("would use its defaults"));
  try {
    BusDomain domain(id, configuration);
    ADD_FAILURE() << "domain created with a configuration that does not apply to it";
  } catch (const BusError& error) {
    EXPECT_THAT(error.what(), HasSubstr("no <Domain> element for domain " + std::to_string(id)));
  }
  // Nothing was created: the same id is still free for the pinned configuration.
  BusDomain domain(id);
  BusParticipant participant(domain);
}

TEST(BusConfigurationTest, GivenUnsafeOrUnreadableFilesThenEachIsRefusedWithTheReason) {
  const auto directory = scratchDirectory("unsafe");
  const std::string loopback = BusConfiguration::loopback().xml();
  const auto expectRefused = [](const std::filesystem::path& path, const std::string& reason) {
    try {
      (void)BusConfiguration::fromFile(path);
      ADD_FAILURE() << path << " accepted";
    } catch (const BusError& error) {
      EXPECT_THAT(error.what(), HasSubstr(reason)) << path;
    }
  };
  expectRefused(directory / "missing.xml", "cannot read");
  expectRefused(writeFile(directory / "yaml.xml", "vehicles: {}\n"), "is not a <CycloneDDS> configuration");
  expectRefused(writeFile(directory / "no_interface.xml",
                          replaced(loopback, "<Interfaces><NetworkInterface name=\"lo\"/></Interfaces>", "")),
                "names no network interface");
  expectRefused(writeFile(directory / "bad_id.xml", replaced(loopback, "Id=\"any\"", "Id=\"seven\"")),
                "neither \"any\" nor a number");
  // An interface named only inside a comment names none.
  expectRefused(writeFile(directory / "commented.xml",
                          replaced(loopback, "<Interfaces><NetworkInterface name=\"lo\"/></Interfaces>",
                                   "<!-- <NetworkInterface name=\"lo\"/> -->")),
                "names no network interface");
  // A legacy <Domain><Id>N</Id> for another domain does not apply either.
  const BusConfiguration legacy = BusConfiguration::fromFile(
      writeFile(directory / "legacy.xml", replaced(loopback, "<Domain Id=\"any\">", "<Domain><Id>7</Id>")));
  EXPECT_TRUE(legacy.problemFor(8));
  EXPECT_FALSE(legacy.problemFor(7));
}

TEST(BusConfigurationTest, GivenATracePathThatXmlOrCycloneWouldMisreadThenRefused) {
  for (const std::string path : {"", "/tmp/a,b.log", "/tmp/<x>.log", "/tmp/a&b.log"}) {
    EXPECT_THROW((void)BusConfiguration::loopback().withTraceFile(path), BusError) << path;
  }
}

}  // namespace
