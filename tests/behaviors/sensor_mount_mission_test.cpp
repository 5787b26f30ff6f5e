#include "bondline/behaviors/sensor_mount_mission.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "mission_test_support.hpp"

namespace bondline::behaviors {
namespace {

using testing::MissionHarness;
using Strings = std::vector<std::string>;
using States = std::vector<MissionStatePath>;

const SkillGoal* lastGoalOf(const MissionHarness& harness, const std::string& vehicle, SkillKind kind) {
  for (auto goal = harness.dispatcher.goals.rbegin(); goal != harness.dispatcher.goals.rend(); ++goal) {
    if (goal->vehicle_id == vehicle && goal->kind == kind && !goal->cancel) return &*goal;
  }
  return nullptr;
}

TEST(SensorMountMissionTest, GivenWillingAgentsThenEveryPhaseRunsInOrderWithTheExactGoals) {
  MissionHarness harness;
  EXPECT_EQ(harness.mission->statePath(), MissionState::preflight);
  ASSERT_TRUE(harness.runToEnd(400.0));
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::completed) << harness.mission->reason();
  EXPECT_EQ(harness.mission->statePath(), MissionState::completed);
  EXPECT_EQ(harness.visited,
            (States{MissionState::spray_transit, MissionState::spray_spraying, MissionState::spray_clear,
                    MissionState::detect_transit, MissionState::detect_search, MissionState::detect_lock,
                    MissionState::approach, MissionState::contact, MissionState::cure_hold, MissionState::detach,
                    MissionState::completed}));
  ASSERT_TRUE(harness.runUntilVehiclesHome());
  // The sprayer is sent home as soon as it has cleared the site, while the
  // manipulator starts; the manipulator goes home once it has let go.
  EXPECT_EQ(harness.goalsSince(0),
            (Strings{"sprayer take_off", "sprayer go_to", "sprayer spray", "sprayer go_to", "sprayer go_to",
                     "manipulator take_off", "manipulator go_to", "sprayer land", "manipulator survey",
                     "manipulator approach", "manipulator contact", "manipulator hold", "manipulator detach",
                     "manipulator go_to", "manipulator land"}));
  EXPECT_EQ(harness.duty(VehicleType::sprayer), DutyStage::landed);
  EXPECT_EQ(harness.duty(VehicleType::manipulator), DutyStage::landed);
  EXPECT_FALSE(harness.mission->holdsVehicle("sprayer"));
  EXPECT_FALSE(harness.mission->holdsVehicle("manipulator"));

  const auto& goals = harness.dispatcher.goals;
  const MissionSpec& spec = harness.mission->spec();
  EXPECT_TRUE(goals[1].target.isApprox(Vector3(4.5, 0.0, 3.0)));  // spray standoff 1.5 m off the wall
  EXPECT_NEAR(goals[1].yaw, 0.0, 1e-12);                          // facing +x, the wall
  EXPECT_EQ(goals[2].duration_s, spec.spray_duration_s);
  EXPECT_TRUE(goals[2].target.isApprox(spec.target));
  EXPECT_TRUE(goals[3].target.isApprox(Vector3(1.5, 0.0, 3.0)));   // cleared 3 m further back
  EXPECT_TRUE(goals[4].target.isApprox(Vector3(0.0, -2.0, 3.0)));  // home hover above its take-off spot
  EXPECT_TRUE(goals[6].target.isApprox(Vector3(4.0, 0.0, 3.0)));   // detect standoff 2 m off the wall
  const SkillGoal* hold = lastGoalOf(harness, "manipulator", SkillKind::hold);
  ASSERT_NE(hold, nullptr);
  EXPECT_EQ(hold->duration_s, spec.cure_s);
  EXPECT_EQ(hold->force_n, spec.force_n);
  const SkillGoal* contact = lastGoalOf(harness, "manipulator", SkillKind::contact);
  EXPECT_EQ(contact->force_n, spec.force_n);
  // From the approach on, the goals aim at the blob that was found, not the site.
  for (const SkillKind kind : {SkillKind::approach, SkillKind::contact, SkillKind::hold, SkillKind::detach}) {
    const SkillGoal* goal = lastGoalOf(harness, "manipulator", kind);
    EXPECT_LT((goal->target - harness.fleet.blob_position).norm(), 0.005) << skillKindName(kind);
    EXPECT_GT(goal->normal.dot(spec.normal), 0.9999);
  }
  // Ids strictly increase.
  for (std::size_t i = 1; i < goals.size(); ++i) EXPECT_GT(goals[i].goal_id, goals[i - 1].goal_id);

  const MissionReport report = harness.mission->report();
  std::vector<MissionPhase> phases;
  for (const PhaseRecord& phase : report.phases) phases.push_back(phase.phase);
  EXPECT_EQ(phases, std::vector<MissionPhase>(kMissionPhases.begin(), kMissionPhases.end()));
  for (std::size_t i = 0; i < report.phases.size(); ++i) {
    ASSERT_TRUE(report.phases[i].end_s.has_value());
    EXPECT_LE(report.phases[i].start_s, *report.phases[i].end_s);
    if (i > 0) {
      EXPECT_EQ(report.phases[i].start_s, *report.phases[i - 1].end_s) << "phases are contiguous";
    }
  }
  ASSERT_TRUE(report.results.spray_start_s && report.results.contact_start_s && report.results.blob_position);
  EXPECT_LT(*report.results.contact_start_s, *report.results.worklife_deadline_s);
  EXPECT_EQ(*report.results.worklife_deadline_s, *report.results.spray_start_s + spec.worklife_s);
  EXPECT_LT((*report.results.blob_position - harness.fleet.blob_position).norm(), 0.005);
  EXPECT_EQ(report.cure.remaining_s, 0.0);
  EXPECT_EQ(report.cure.contact_lost_count, 0);
  ASSERT_TRUE(report.cure.start_s && report.cure.end_s);
  // The agent timed 30 s; the machine sees it one status late at most.
  EXPECT_NEAR(*report.cure.end_s - *report.cure.start_s, spec.cure_s, 0.25);
  EXPECT_TRUE(report.warnings.empty());
  // One stale status: the survey's "running" sent right after the detection
  // that completed the lock, when the approach had already replaced it.
  EXPECT_EQ(report.ignored_messages, 1);
  EXPECT_TRUE(harness.mission->report().reason.empty());
}

// Under a deck 4.5 m up, backing the sprayer off 3 m along the downward
// normal from its 1.5 m standoff would put it in the ground (z = 0): the clear
// point stops at min_altitude_m, straight below the site.
TEST(SensorMountMissionTest, GivenALowFaceLookingDownThenTheSprayerClearsNoLowerThanTheMinimumAltitude) {
  MissionSpec spec = testing::testSpec();
  spec.target = Vector3(6.0, 0.0, 4.5);
  spec.normal = Vector3(0.0, 0.0, -1.0);
  MissionHarness harness(spec);
  ASSERT_TRUE(harness.runToEnd(400.0));
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::completed) << harness.mission->reason();
  const auto& goals = harness.dispatcher.goals;
  ASSERT_GE(goals.size(), 4u);
  EXPECT_TRUE(goals[1].target.isApprox(Vector3(6.0, 0.0, 3.0)));  // spray standoff 1.5 m below
  EXPECT_TRUE(goals[3].target.isApprox(Vector3(6.0, 0.0, 1.0))) << goals[3].target.transpose();
  EXPECT_EQ(harness.mission->policy().min_altitude_m, 1.0);
}

TEST(SensorMountMissionTest, GivenTheMissionRunsThenItHoldsEachVehicleUntilThatVehicleHasLanded) {
  MissionHarness harness;
  EXPECT_TRUE(harness.mission->holdsVehicle("sprayer"));
  EXPECT_TRUE(harness.mission->holdsVehicle("manipulator"));
  EXPECT_FALSE(harness.mission->holdsVehicle("someone_else"));
  // The sprayer is free for another site while the manipulator cures.
  ASSERT_TRUE(harness.runUntilState(MissionState::cure_hold));
  EXPECT_FALSE(harness.mission->holdsVehicle("sprayer"));
  EXPECT_TRUE(harness.mission->holdsVehicle("manipulator"));
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_TRUE(harness.mission->holdsVehicle("manipulator")) << "finished, but still flying home";
  ASSERT_TRUE(harness.runUntilVehiclesHome());
  EXPECT_FALSE(harness.mission->holdsVehicle("manipulator"));
}

TEST(SensorMountMissionTest, GivenNoBlobIsEverSeenThenTheSearchTimesOutAndTheMissionFailsSayingSo) {
  MissionHarness harness;
  harness.fleet.detections = false;
  ASSERT_TRUE(harness.runUntilState(MissionState::detect_search));
  const double search_started = harness.now;
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::failed);
  EXPECT_NE(harness.mission->reason().find("no usable paint blob locked within 60 s"), std::string::npos)
      << harness.mission->reason();
  EXPECT_NEAR(harness.now, search_started + harness.mission->policy().search_timeout_s, 1e-9);
  // A pass lasts 20 s; each ended pass was followed by another one.
  int surveys = 0;
  for (const SkillGoal& goal : harness.dispatcher.goals) surveys += goal.kind == SkillKind::survey;
  EXPECT_EQ(surveys, 3);
  EXPECT_EQ(harness.dispatcher.goals.back().kind, SkillKind::go_to);  // the manipulator heads home
  ASSERT_TRUE(harness.runUntilVehiclesHome());
}

TEST(SensorMountMissionTest, GivenDetectionsFarFromTheSiteThenTheyAreNotTakenForTheBlob) {
  MissionHarness harness;
  harness.fleet.blob_position = harness.mission->spec().target + Vector3(0.0, 2.5, 0.0);
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::failed);
  EXPECT_NE(harness.mission->reason().find("no usable paint blob"), std::string::npos);
}

TEST(SensorMountMissionTest, GivenAnApproachSlowerThanTheWorklifeThenTheMissionFailsWhenTheResinExpires) {
  MissionSpec spec = testing::testSpec();
  spec.worklife_s = 120.0;
  MissionPolicy policy = testing::testPolicy();
  policy.approach_timeout_s = 500.0;
  MissionHarness harness(spec, policy);
  harness.fleet.durations[SkillKind::approach] = 200.0;
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::failed);
  const MissionReport report = harness.mission->report();
  EXPECT_NE(report.reason.find("worklife expired: no contact within 120 s"), std::string::npos) << report.reason;
  EXPECT_NEAR(harness.now, *report.results.spray_start_s + 120.0, 1e-9);
  EXPECT_EQ(report.phases.back().phase, MissionPhase::approach);
  EXPECT_FALSE(report.results.contact_start_s.has_value());
}

TEST(SensorMountMissionTest, GivenContactBeginsInTimeThenTheWorklifeDeadlineIsCancelled) {
  MissionSpec spec = testing::testSpec();
  spec.worklife_s = 110.0;
  spec.cure_s = 100.0;
  MissionHarness harness(spec);
  ASSERT_TRUE(harness.runUntilState(MissionState::cure_hold));
  const double worklife_deadline = *harness.mission->report().results.worklife_deadline_s;
  ASSERT_LT(harness.now, worklife_deadline);
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_GT(harness.now, worklife_deadline) << "the cure runs past the worklife deadline";
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::completed) << harness.mission->reason();
}

TEST(SensorMountMissionTest, GivenASkillFailureThenTheMissionFailsWithTheAgentsReason) {
  MissionHarness harness;
  harness.fleet.failures[SkillKind::approach] = "planner: no feasible trajectory";
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::failed);
  EXPECT_EQ(harness.mission->reason(), "approach: approach on manipulator failed: planner: no feasible trajectory");
}

// Issue 14, item 3: no contact where the blob was is not the end. The
// manipulator backs off to the detect standoff, locks the blob again,
// re-plans and presses again, contact_retries times (2) while the worklife
// lasts; each retry's reason is in the results. (Off by default.)
TEST(SensorMountMissionTest, GivenNoContactWhereTheBlobWasThenTheManipulatorReDetectsAndTriesAgain) {
  MissionPolicy policy = testing::testPolicy();
  policy.contact_retries = 2;
  MissionHarness harness(testing::testSpec(), policy);
  harness.fleet.transient_failures[SkillKind::contact] = {SkillFailure::no_contact,
                                                          "no contact within 0.15 m of the standoff", 2};
  ASSERT_TRUE(harness.runToEnd(600.0));
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::completed) << harness.mission->reason();
  const MissionReport report = harness.mission->report();
  ASSERT_EQ(report.results.retries.size(), 2u);
  EXPECT_EQ(report.results.retries[0], "contact: contact on manipulator failed: no contact within 0.15 m of the standoff");
  int surveys = 0, contacts = 0;
  for (const SkillGoal& goal : harness.dispatcher.goals) {
    if (goal.vehicle_id != "manipulator" || goal.cancel) continue;
    surveys += goal.kind == SkillKind::survey;
    contacts += goal.kind == SkillKind::contact;
  }
  EXPECT_EQ(contacts, 3);
  EXPECT_GE(surveys, 3) << "the blob is found again before each retry";
  int detect_phases = 0;
  for (const PhaseRecord& phase : report.phases) detect_phases += phase.phase == MissionPhase::detect;
  EXPECT_EQ(detect_phases, 3);
}

TEST(SensorMountMissionTest, GivenContactFailingMoreOftenThanTheRetriesThenTheMissionFailsWithTheLastReason) {
  MissionPolicy policy = testing::testPolicy();
  policy.contact_retries = 1;
  MissionHarness harness(testing::testSpec(), policy);
  harness.fleet.transient_failures[SkillKind::contact] = {SkillFailure::no_contact, "pressed 0.25 m past the contact point", 5};
  ASSERT_TRUE(harness.runToEnd(600.0));
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::failed);
  EXPECT_EQ(harness.mission->reason(), "contact: contact on manipulator failed: pressed 0.25 m past the contact point");
  EXPECT_EQ(harness.mission->report().results.retries.size(), 1u);
}

TEST(SensorMountMissionTest, GivenTheDefaultPolicyThenAFailedContactFailsTheMissionAtOnce) {
  MissionHarness harness;
  harness.fleet.transient_failures[SkillKind::contact] = {SkillFailure::no_contact, "no contact within 0.15 m of the standoff", 1};
  ASSERT_TRUE(harness.runToEnd(600.0));
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::failed);
  EXPECT_TRUE(harness.mission->report().results.retries.empty());
}

TEST(SensorMountMissionTest, GivenASkillThatNeverFinishesThenItsDeadlineFailsTheMission) {
  MissionHarness harness;
  harness.fleet.stuck.insert(SkillKind::go_to);
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::failed);
  EXPECT_NE(harness.mission->reason().find("spray/transit: go_to on sprayer did not finish"), std::string::npos)
      << harness.mission->reason();
}

TEST(SensorMountMissionTest, GivenTheManipulatorIsLostWhileSearchingThenTheMissionFailsAndOnlyTheSprayerIsCommanded) {
  MissionHarness harness;
  ASSERT_TRUE(harness.runUntilState(MissionState::detect_search));
  const std::size_t before = harness.dispatcher.goals.size();
  harness.mission->onVehicleLost("manipulator");
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::failed);
  EXPECT_EQ(harness.mission->reason(), "vehicle manipulator lost");
  EXPECT_EQ(harness.duty(VehicleType::manipulator), DutyStage::lost);
  harness.runUntil([] { return false; }, 30.0);
  for (const std::string& goal : harness.goalsSince(before)) EXPECT_EQ(goal.rfind("sprayer", 0), 0U) << goal;
}

TEST(SensorMountMissionTest, GivenTheSprayerIsLostWhileSprayingThenTheMissionFails) {
  MissionHarness harness;
  ASSERT_TRUE(harness.runUntilState(MissionState::spray_spraying));
  harness.mission->onVehicleLost("sprayer");
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::failed);
  EXPECT_EQ(harness.mission->reason(), "vehicle sprayer lost");
  EXPECT_EQ(harness.duty(VehicleType::manipulator), DutyStage::idle);  // it never took off: nothing to send
}

TEST(SensorMountMissionTest, GivenTheReleasedSprayerIsLostOnItsWayHomeThenTheMissionGoesOnWithAWarning) {
  MissionHarness harness;
  ASSERT_TRUE(harness.runUntilState(MissionState::detect_transit));
  harness.mission->onVehicleLost("sprayer");
  EXPECT_FALSE(harness.mission->finished());
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::completed);
  EXPECT_EQ(harness.mission->report().warnings, (Strings{"vehicle sprayer lost while returning"}));
}

TEST(SensorMountMissionTest, GivenStaleAndForeignMessagesThenTheyAreIgnoredAndCounted) {
  MissionHarness harness;
  ASSERT_TRUE(harness.runUntilState(MissionState::approach));
  const SkillGoal* survey = lastGoalOf(harness, "manipulator", SkillKind::survey);
  ASSERT_NE(survey, nullptr);
  const int ignored_before = harness.mission->report().ignored_messages;
  SkillStatus stale;
  stale.vehicle_id = "manipulator";
  stale.goal_id = survey->goal_id;
  stale.kind = SkillKind::approach;
  stale.state = SkillState::succeeded;
  harness.mission->onSkillStatus(stale);
  stale.state = SkillState::failed;
  harness.mission->onSkillStatus(stale);
  SkillStatus foreign = stale;
  foreign.vehicle_id = "someone_else";
  foreign.goal_id = harness.dispatcher.goals.back().goal_id;
  harness.mission->onSkillStatus(foreign);
  SkillStatus not_finite;
  not_finite.vehicle_id = "manipulator";
  not_finite.goal_id = harness.dispatcher.goals.back().goal_id;
  not_finite.state = SkillState::running;
  not_finite.remaining_s = std::nan("");
  harness.mission->onSkillStatus(not_finite);
  VehicleStateMessage bad_state;
  bad_state.vehicle_id = "manipulator";
  bad_state.pose.position = Vector3(std::nan(""), 0.0, 0.0);
  harness.mission->onVehicleState(bad_state);
  DetectionMessage sprayer_detection;
  sprayer_detection.vehicle_id = "sprayer";
  harness.mission->onDetection(sprayer_detection);
  harness.mission->onVehicleLost("someone_else");
  EXPECT_EQ(harness.mission->statePath(), MissionState::approach);
  EXPECT_EQ(harness.mission->report().ignored_messages - ignored_before, 7);
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::completed);
}

TEST(SensorMountMissionTest, GivenASecondTerminalStatusForTheSameGoalThenItIsIgnored) {
  MissionHarness harness;
  ASSERT_TRUE(harness.runUntilState(MissionState::approach));
  ASSERT_TRUE(harness.mission->command(MissionCommand::pause()).ok());
  harness.step();  // the agent reports the approach cancelled
  const SkillGoal* approach = lastGoalOf(harness, "manipulator", SkillKind::approach);
  const int ignored_before = harness.mission->report().ignored_messages;
  SkillStatus late_failure;
  late_failure.vehicle_id = "manipulator";
  late_failure.goal_id = approach->goal_id;
  late_failure.state = SkillState::failed;
  late_failure.reason = "late";
  harness.mission->onSkillStatus(late_failure);
  EXPECT_EQ(harness.mission->report().ignored_messages - ignored_before, 1);
  ASSERT_TRUE(harness.mission->command(MissionCommand::resume()).ok());
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::completed) << harness.mission->reason();
}

TEST(SensorMountMissionTest, GivenTooLittleBatteryThenPreflightFailsNamingTheVehicleAndTheFigures) {
  MissionHarness harness;
  harness.fleet.manipulator.remaining_flight_time_s = 100.0;
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::failed);
  const std::string reason = harness.mission->reason();
  EXPECT_EQ(reason.rfind("preflight: manipulator manipulator has 100 s of flight left, needs ", 0), 0U) << reason;
  EXPECT_NE(reason.find("+ 25 %"), std::string::npos);
  EXPECT_TRUE(harness.dispatcher.goals.empty());
  EXPECT_EQ(harness.duty(VehicleType::sprayer), DutyStage::idle);
}

TEST(SensorMountMissionTest, GivenAWorklifeShorterThanTheWayFromSprayToContactThenPreflightRefuses) {
  MissionSpec spec = testing::testSpec();
  spec.worklife_s = 60.0;
  MissionHarness harness(spec);
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::failed);
  EXPECT_EQ(harness.mission->reason().rfind("preflight: worklife 60 s is shorter than the ", 0), 0U)
      << harness.mission->reason();
}

TEST(SensorMountMissionTest, GivenNoVehicleStatesThenPreflightTimesOutNamingBothVehicles) {
  MissionHarness harness;
  harness.fleet.send_states = false;
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->reason(), "preflight: no fresh state from sprayer, manipulator within 10 s");
  EXPECT_NEAR(harness.now, 10.0, 1e-9);
}

TEST(SensorMountMissionTest, GivenIllegalOperatorCommandsThenTheyAreRefusedWithAReason) {
  MissionHarness not_started(testing::testSpec(), testing::testPolicy(), false);
  EXPECT_FALSE(not_started.mission->command(MissionCommand::pause()).ok());
  EXPECT_FALSE(not_started.mission->command(MissionCommand::abort("x")).ok());
  EXPECT_EQ(not_started.mission->statePath(), MissionStatePath());

  MissionHarness harness;
  EXPECT_EQ(harness.mission->command(MissionCommand::resume()).message(), "mission is not paused");
  ASSERT_TRUE(harness.mission->command(MissionCommand::pause()).ok());
  EXPECT_EQ(harness.mission->command(MissionCommand::pause()).message(), "mission is already paused");
  ASSERT_TRUE(harness.mission->command(MissionCommand::resume()).ok());
  ASSERT_TRUE(harness.runToEnd());
  EXPECT_EQ(harness.mission->command(MissionCommand::abort("late")).message(), "mission already completed");
  EXPECT_EQ(harness.mission->command(MissionCommand::pause()).message(), "mission already completed");
  EXPECT_EQ(harness.mission->outcome(), MissionOutcome::completed);
}

TEST(SensorMountMissionTest, GivenAnInvalidSpecOrPolicyThenCreateNamesEveryBadField) {
  testing::RecordingDispatcher dispatcher;
  MissionSpec spec = testing::testSpec();
  spec.force_n = 80.0;
  spec.manipulator_id = spec.sprayer_id;
  MissionPolicy policy;
  policy.lock_detections = 0;
  const auto created = SensorMountMission::create(spec, policy, dispatcher);
  ASSERT_FALSE(created.ok());
  EXPECT_NE(created.message().find("force_n: must be within [0.1, 50] N, got 80"), std::string::npos);
  EXPECT_NE(created.message().find("manipulator: must differ from the sprayer"), std::string::npos);
  EXPECT_NE(created.message().find("policy.lock_detections: must be >= 1"), std::string::npos);
}

TEST(SensorMountMissionTest, GivenAReportThenItsJsonCarriesStatePhasesCureAndResults) {
  MissionHarness harness;
  ASSERT_TRUE(harness.runUntilState(MissionState::cure_hold));
  harness.runUntil([] { return false; }, 5.0);
  const nlohmann::json json = toJson(harness.mission->report());
  EXPECT_EQ(json["id"], "pier-1");
  EXPECT_EQ(json["state_path"], "cure/hold");
  EXPECT_EQ(json["outcome"], "in_progress");
  EXPECT_EQ(json["phases"].back()["name"], "cure");
  EXPECT_TRUE(json["phases"].back()["end_s"].is_null());
  EXPECT_GT(json["cure"]["remaining_s"].get<double>(), 20.0);
  EXPECT_LT(json["cure"]["remaining_s"].get<double>(), 30.0);
  EXPECT_EQ(json["results"]["blob_position"].size(), 3U);
  EXPECT_EQ(json["vehicles"][0]["stage"], "landed");
  EXPECT_EQ(json["vehicles"][1]["stage"], "in_mission");
  EXPECT_EQ(harness.mission->enginePath(), "mission/active/cure/hold");
}

}  // namespace
}  // namespace bondline::behaviors
