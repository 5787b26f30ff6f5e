// The typed state path: every state has one text and reads back from it, the
// phases and steps are the machine's, and any other text is refused.
#include "bondline/behaviors/mission_state.hpp"

#include <gtest/gtest.h>

#include <set>

namespace bondline::behaviors {
namespace {

constexpr MissionState kEveryState[] = {
    MissionState::queued,         MissionState::preflight,      MissionState::spray_transit,
    MissionState::spray_spraying, MissionState::spray_clear,    MissionState::detect_transit,
    MissionState::detect_search,  MissionState::detect_lock,    MissionState::approach,
    MissionState::contact,        MissionState::cure_hold,      MissionState::cure_recover,
    MissionState::detach,         MissionState::paused,         MissionState::completed,
    MissionState::aborted,        MissionState::failed,         MissionState::interrupted};

TEST(MissionStatePath, GivenEveryStateThenItsTextIsUniqueAndReadsBackToIt) {
  std::set<std::string> texts;
  for (const MissionState state : kEveryState) {
    const MissionStatePath path(state);
    const std::string text = path.text();
    EXPECT_FALSE(text.empty());
    EXPECT_TRUE(texts.insert(text).second) << text << " names two states";
    const auto read = MissionStatePath::fromText(text);
    ASSERT_TRUE(read) << text;
    EXPECT_EQ(*read, path) << text;
  }
  EXPECT_EQ(MissionStatePath(MissionState::cure_hold).text(), "cure/hold");
  EXPECT_EQ(MissionStatePath(MissionState::spray_spraying).text(), "spray/spraying");
}

TEST(MissionStatePath, GivenAnyOtherTextThenItIsRefused) {
  for (const char* text : {"", "cure", "cure/", "Cure/Hold", "cure/hold ", "mission/active/cure/hold", "hold", "spray/hold",
                           "in_progress", "queued/x"}) {
    EXPECT_FALSE(MissionStatePath::fromText(text)) << "'" << text << "'";
  }
  EXPECT_EQ(MissionStatePath().text(), "") << "a machine not started has no text";
}

TEST(MissionStatePath, GivenAStateThenItsPhaseAndStepAreTheMachinesOwn) {
  const MissionStatePath hold(MissionState::cure_hold);
  EXPECT_EQ(hold.phase(), MissionPhase::cure);
  EXPECT_TRUE(hold.in(MissionPhase::cure));
  EXPECT_FALSE(hold.in(MissionPhase::contact));
  EXPECT_EQ(hold.step(), "hold");
  EXPECT_EQ(MissionStatePath(MissionState::approach).phase(), MissionPhase::approach);
  EXPECT_EQ(MissionStatePath(MissionState::approach).step(), "");
  for (const MissionState outside : {MissionState::queued, MissionState::paused, MissionState::completed,
                                     MissionState::interrupted, MissionState::not_started}) {
    EXPECT_FALSE(MissionStatePath(outside).phase()) << MissionStatePath(outside).text();
  }
  EXPECT_TRUE(MissionStatePath(MissionState::interrupted).ended());
  EXPECT_FALSE(MissionStatePath(MissionState::paused).ended());
  for (const MissionPhase phase : kMissionPhases) {
    EXPECT_EQ(missionPhaseFromName(missionPhaseName(phase)), phase);
  }
  EXPECT_FALSE(missionPhaseFromName("cure/hold"));
}

}  // namespace
}  // namespace bondline::behaviors
