// The mission's bond verdict from its agent's own sensing: the hold's count of
// the time outside the resin's window (at the agent's rate, not the mission's
// 10-20 Hz states) decides "the bond is spoiled", and a detach that found the
// glued face off the blob fails the mission instead of completing it.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "bondline/behaviors/sensor_mount_mission.hpp"
#include "mission_test_support.hpp"

namespace bondline::behaviors {
namespace {

using testing::MissionHarness;
using testing::testPolicy;
using testing::testSpec;

std::vector<SkillGoal> goalsOfKind(const MissionHarness& harness, SkillKind kind) {
  std::vector<SkillGoal> found;
  for (const SkillGoal& goal : harness.dispatcher.goals) {
    if (goal.kind == kind && !goal.cancel) found.push_back(goal);
  }
  return found;
}

// The resin: 3-25 N, 5 s of interruption in all, half the glued face over the film.
MissionPolicy withResin() {
  MissionPolicy policy = testPolicy();
  policy.resin = {3.0, 25.0, 5.0, 0.5};
  return policy;
}

// GIVEN the resin's window WHEN the hold and the detach are sent THEN they
// carry the window (hold) and the locked blob with its radius (both).
TEST(MissionBondVerdictTest, GivenAResinThenTheHoldCarriesItsWindowAndTheHoldAndDetachTheLockedBlob) {
  MissionHarness harness(testSpec(), withResin());
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::completed) << harness.mission->reason();
  const MissionReport report = harness.mission->report();
  ASSERT_TRUE(report.results.blob_radius_m);
  EXPECT_DOUBLE_EQ(*report.results.blob_radius_m, 0.05) << "the fleet's detections: 0.05 m";
  const std::vector<SkillGoal> holds = goalsOfKind(harness, SkillKind::hold);
  ASSERT_EQ(holds.size(), 1U);
  EXPECT_EQ(holds[0].window_min_n, 3.0);
  EXPECT_EQ(holds[0].window_max_n, 25.0);
  EXPECT_EQ(holds[0].blob_radius_m, 0.05);
  EXPECT_EQ(holds[0].required_overlap, 0.5);
  EXPECT_EQ(holds[0].target, *report.results.blob_position);
  const std::vector<SkillGoal> detaches = goalsOfKind(harness, SkillKind::detach);
  ASSERT_EQ(detaches.size(), 1U);
  EXPECT_FALSE(detaches[0].keep_payload);
  EXPECT_EQ(detaches[0].blob_radius_m, 0.05);
  EXPECT_EQ(detaches[0].required_overlap, 0.5);
  EXPECT_EQ(detaches[0].window_max_n, 0.0) << "the window is the hold's";
  ASSERT_TRUE(report.results.release_face_overlap);
  EXPECT_NEAR(*report.results.release_face_overlap, 0.79, 1e-12);
}

// GIVEN states that show the press inside the window (the mission's own
// samples) WHEN the agent's hold reads a sag the states missed (below 3 N
// from 4 s into the hold) THEN the agent's figure spoils the cure: one step
// past the 5 s allowance, all of it counted by the agent.
TEST(MissionBondVerdictTest, GivenASagOnlyTheAgentSawThenTheAgentsCountSpoilsTheCure) {
  MissionHarness harness(testSpec(), withResin());
  ASSERT_TRUE(harness.runUntilState(MissionState::cure_hold));
  const double sag_from = harness.now + 4.0;
  harness.fleet.pressing_n = [](double) { return 5.0; };
  harness.fleet.agent_pressing_n = [sag_from](double now) { return now >= sag_from ? 2.0 : 5.0; };
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::failed);
  EXPECT_NE(harness.mission->reason().find("the bond is spoiled"), std::string::npos) << harness.mission->reason();
  const MissionReport report = harness.mission->report();
  EXPECT_NEAR(report.cure.outside_resin_window_s, 5.1, 1e-6);
  EXPECT_NEAR(report.cure.outside_resin_window_agent_s, 5.1, 1e-6);
  const std::vector<SkillGoal> detaches = goalsOfKind(harness, SkillKind::detach);
  ASSERT_EQ(detaches.size(), 1U);
  EXPECT_TRUE(detaches[0].keep_payload) << "a spoiled bond keeps the sensor";
}

// GIVEN the reverse (the states show a sag the agent's hold did not read)
// THEN the mission trusts the agent's count during the hold: it completes.
TEST(MissionBondVerdictTest, GivenStatesThatSagWhileTheAgentReadsTheWindowThenTheHoldsCountDecides) {
  MissionHarness harness(testSpec(), withResin());
  ASSERT_TRUE(harness.runUntilState(MissionState::cure_hold));
  const double sag_from = harness.now + 4.0;
  harness.fleet.pressing_n = [sag_from](double now) { return now >= sag_from && now < sag_from + 8.0 ? 2.0 : 5.0; };
  harness.fleet.agent_pressing_n = [](double) { return 5.0; };
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::completed) << harness.mission->reason();
  EXPECT_EQ(harness.mission->report().cure.outside_resin_window_agent_s, 0.0);
}

// GIVEN a cure that completed WHEN the agent's detach finds the glued face
// 30 % over the blob (it needs 50 %) THEN it keeps the sensor and the mission
// fails saying so, instead of completing on a sensor released off the resin.
TEST(MissionBondVerdictTest, GivenADetachThatFindsTheFaceOffTheBlobThenTheMissionFailsNotCompletes) {
  MissionHarness harness(testSpec(), withResin());
  harness.fleet.detach_face_overlap = 0.3;
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::failed);
  EXPECT_NE(harness.mission->reason().find("detach"), std::string::npos) << harness.mission->reason();
  EXPECT_NE(harness.mission->reason().find("not released, the sensor kept"), std::string::npos)
      << harness.mission->reason();
  const MissionReport report = harness.mission->report();
  ASSERT_TRUE(report.results.release_face_overlap);
  EXPECT_NEAR(*report.results.release_face_overlap, 0.3, 1e-12);
}

// GIVEN a mission restored from its snapshot in the middle of an agent-seen
// sag THEN the restored one spoils the cure at the same time as the original.
TEST(MissionBondVerdictTest, GivenARestoreMidSagThenTheAgentsCountCarriesOver) {
  MissionHarness original(testSpec(), withResin());
  ASSERT_TRUE(original.runUntilState(MissionState::cure_hold));
  const double sag_from = original.now + 2.0;
  original.fleet.pressing_n = [](double) { return 5.0; };
  original.fleet.agent_pressing_n = [sag_from](double now) { return now >= sag_from ? 2.0 : 5.0; };
  original.runUntil([&] { return original.now >= sag_from + 3.0; });
  const std::unique_ptr<MissionHarness> restored = MissionHarness::restoredFrom(original);
  EXPECT_NEAR(restored->mission->report().cure.outside_resin_window_s,
              original.mission->report().cure.outside_resin_window_s, 1e-9);
  ASSERT_TRUE(original.runToEnd());
  ASSERT_TRUE(restored->runToEnd());
  EXPECT_EQ(restored->mission->outcome(), MissionOutcome::failed);
  EXPECT_EQ(restored->mission->reason(), original.mission->reason());
  EXPECT_NEAR(restored->mission->report().phases.back().end_s.value_or(-1.0),
              original.mission->report().phases.back().end_s.value_or(-2.0), 1e-9);
}

// GIVEN a hold that counted 2 s of sag and then 0.5 s of nothing read (the
// contact gone) WHEN the mission sees the loss first (its debounce) and
// sends the recovery's contact, and the replaced hold's last word arrives
// after that with 3 s THEN its whole count stays in the cure: 2.5 s folded in
// at the replacement, the 0.5 s more from its late final status.
TEST(MissionBondVerdictTest, GivenAHoldReplacedByTheRecoveryThenItsCountAndItsLateFinalWordStayInTheCure) {
  MissionHarness harness(testSpec(), withResin());
  harness.fleet.hold_fails_on_contact_loss = false;
  ASSERT_TRUE(harness.runUntilState(MissionState::cure_hold));
  const double sag_from = harness.now + 1.0;
  harness.fleet.pressing_n = [](double) { return 5.0; };
  harness.fleet.agent_pressing_n = [sag_from](double now) { return now >= sag_from && now < sag_from + 2.0 ? 2.0 : 5.0; };
  harness.fleet.contact_gaps = {{sag_from + 3.0, sag_from + 3.5}};
  harness.runUntil([&] { return harness.now >= sag_from + 2.95; });
  const std::uint64_t hold_id = goalsOfKind(harness, SkillKind::hold).back().goal_id;
  ASSERT_TRUE(harness.runUntilState(MissionState::cure_recover, 10.0));
  EXPECT_NEAR(harness.mission->report().cure.outside_resin_window_agent_s, 2.5, 1e-6);
  SkillStatus late;
  late.vehicle_id = harness.fleet.manipulator.id;
  late.goal_id = hold_id;
  late.kind = SkillKind::hold;
  late.state = SkillState::cancelled;
  late.failure = SkillFailure::preempted;
  late.outside_window_s = 3.0;
  harness.mission->onSkillStatus(late);
  EXPECT_NEAR(harness.mission->report().cure.outside_resin_window_agent_s, 3.0, 1e-6);
  EXPECT_EQ(harness.mission->statePath(), MissionState::cure_recover) << "for the steps it is a stale word";
}

}  // namespace
}  // namespace bondline::behaviors
