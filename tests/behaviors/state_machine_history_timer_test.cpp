#include <gtest/gtest.h>

#include "bondline/behaviors/state_machine.hpp"
#include "state_machine_test_support.hpp"

namespace bondline::behaviors {
namespace {

using testing::LoggedTable;
using Log = std::vector<std::string>;

// a11 -> a12 on "next"; a -> c on "pause"; c -> history(a) on "resume"; c -> a on "restart".
void addPauseResume(LoggedTable& table) {
  table.machine.addTransition(table.a11, "next", TransitionTarget::to(table.a12));
  table.machine.addTransition(table.a, "pause", TransitionTarget::to(table.c));
  table.machine.addTransition(table.c, "resume", TransitionTarget::historyOf(table.a));
  table.machine.addTransition(table.c, "restart", TransitionTarget::to(table.a));
}

TEST(StateMachineHistoryTest, GivenDeepHistoryWhenResumedThenTheExactLeafIsReenteredWithItsAncestors) {
  LoggedTable table(HistoryKind::deep);
  addPauseResume(table);
  ASSERT_TRUE(table.machine.start(0.0).ok());
  table.machine.dispatch(Event("next"));
  table.machine.dispatch(Event("pause"));
  EXPECT_EQ(table.machine.historyRecord(table.a), table.a12);
  table.takeLog();
  table.machine.dispatch(Event("resume"));
  EXPECT_EQ(table.takeLog(), (Log{"exit c", "enter a", "enter a1", "enter a12"}));
  EXPECT_EQ(table.machine.activePath(), "top/a/a1/a12");
}

TEST(StateMachineHistoryTest, GivenShallowHistoryWhenResumedThenTheChildIsReenteredAndItsInitialLeaf) {
  LoggedTable table(HistoryKind::shallow);
  addPauseResume(table);
  ASSERT_TRUE(table.machine.start(0.0).ok());
  table.machine.dispatch(Event("next"));
  table.machine.dispatch(Event("pause"));
  EXPECT_EQ(table.machine.historyRecord(table.a), table.a1);
  table.takeLog();
  table.machine.dispatch(Event("resume"));
  // Shallow: a1 is remembered, a1's default a11 is entered, not a12.
  EXPECT_EQ(table.takeLog(), (Log{"exit c", "enter a", "enter a1", "enter a11"}));
}

TEST(StateMachineHistoryTest, GivenShallowHistoryOnASecondLevelChildThenThatChildIsRestored) {
  LoggedTable table(HistoryKind::shallow);
  table.machine.addTransition(table.a1, "side", TransitionTarget::to(table.a2));
  addPauseResume(table);
  ASSERT_TRUE(table.machine.start(0.0).ok());
  table.machine.dispatch(Event("side"));
  table.machine.dispatch(Event("pause"));
  table.machine.dispatch(Event("resume"));
  EXPECT_EQ(table.machine.activePath(), "top/a/a2");
}

TEST(StateMachineHistoryTest, GivenNoRecordYetThenAHistoryTargetEntersTheDefaultChain) {
  LoggedTable table(HistoryKind::deep);
  addPauseResume(table);
  table.machine.setInitial(table.machine.root(), table.c);
  ASSERT_TRUE(table.machine.start(0.0).ok());
  EXPECT_FALSE(table.machine.historyRecord(table.a).has_value());
  table.machine.dispatch(Event("resume"));
  EXPECT_EQ(table.machine.activePath(), "top/a/a1/a11");
}

TEST(StateMachineHistoryTest, GivenARecordThenAPlainTargetStillEntersTheDefaultChain) {
  LoggedTable table(HistoryKind::deep);
  addPauseResume(table);
  ASSERT_TRUE(table.machine.start(0.0).ok());
  table.machine.dispatch(Event("next"));
  table.machine.dispatch(Event("pause"));
  table.machine.dispatch(Event("restart"));
  EXPECT_EQ(table.machine.activePath(), "top/a/a1/a11");
}

TEST(StateMachineHistoryTest, GivenRepeatedPausesThenEachResumeReturnsToTheLatestLeaf) {
  LoggedTable table(HistoryKind::deep);
  addPauseResume(table);
  table.machine.addTransition(table.a12, "next", TransitionTarget::to(table.a2));
  ASSERT_TRUE(table.machine.start(0.0).ok());
  for (const char* expected : {"top/a/a1/a11", "top/a/a1/a12", "top/a/a2"}) {
    table.machine.dispatch(Event("pause"));
    EXPECT_EQ(table.machine.activePath(), "top/c");
    table.machine.dispatch(Event("resume"));
    EXPECT_EQ(table.machine.activePath(), expected);
    table.machine.dispatch(Event("next"));
  }
}

TEST(StateMachineTimerTest, GivenATimerThenItFiresAtItsDeadlineWithMissionTimeAtTheDeadline) {
  LoggedTable table;
  double fired_at = -1.0;
  std::string fired_name;
  table.machine.onEntry(table.a11, [&](const Event&) { table.machine.startTimer("timeout", 10.0, table.a11); });
  table.machine.addTransition(table.a11, "timeout", TransitionTarget::to(table.b1), {}, [&](const Event& event) {
    fired_at = table.machine.now();
    fired_name = event.payloadAs<TimerExpired>()->timer;
  });
  ASSERT_TRUE(table.machine.start(0.0).ok());
  ASSERT_TRUE(table.machine.advance(9.999).ok());
  EXPECT_EQ(table.machine.activePath(), "top/a/a1/a11");
  EXPECT_EQ(fired_at, -1.0);
  ASSERT_TRUE(table.machine.advance(30.0).ok());
  EXPECT_EQ(table.machine.activePath(), "top/b/b1");
  EXPECT_EQ(fired_at, 10.0);
  EXPECT_EQ(fired_name, "timeout");
  EXPECT_EQ(table.machine.now(), 30.0);
  EXPECT_TRUE(table.machine.pendingTimers().empty());
}

TEST(StateMachineTimerTest, GivenATimerAtExactlyNowThenItFires) {
  LoggedTable table;
  table.machine.addTransition(table.a11, "t", TransitionTarget::to(table.c));
  ASSERT_TRUE(table.machine.start(0.0).ok());
  table.machine.startTimer("t", 5.0, table.a11);
  ASSERT_TRUE(table.machine.advance(5.0).ok());
  EXPECT_EQ(table.machine.activePath(), "top/c");
}

TEST(StateMachineTimerTest, GivenSeveralDueTimersThenTheyFireInDeadlineOrderThenStartOrder) {
  LoggedTable table;
  Log fired;
  for (const char* name : {"late", "early", "tie_first", "tie_second"}) {
    table.machine.addInternalTransition(table.machine.root(), name, {}, [&, name](const Event&) {
      fired.push_back(std::string(name) + "@" + std::to_string(static_cast<int>(table.machine.now())));
    });
  }
  ASSERT_TRUE(table.machine.start(0.0).ok());
  table.machine.startTimer("late", 8.0, table.machine.root());
  table.machine.startTimer("early", 2.0, table.machine.root());
  table.machine.startTimer("tie_first", 5.0, table.machine.root());
  table.machine.startTimer("tie_second", 5.0, table.machine.root());
  ASSERT_TRUE(table.machine.advance(100.0).ok());
  EXPECT_EQ(fired, (Log{"early@2", "tie_first@5", "tie_second@5", "late@8"}));
}

TEST(StateMachineTimerTest, GivenATimerOwnedByAStateThatExitsThenItIsCancelledAndNeverFires) {
  LoggedTable table;
  int fired = 0;
  table.machine.addTransition(table.a11, "next", TransitionTarget::to(table.a12));
  table.machine.addInternalTransition(table.machine.root(), "t_leaf", {}, [&](const Event&) { ++fired; });
  table.machine.addInternalTransition(table.machine.root(), "t_parent", {}, [&](const Event&) { ++fired; });
  ASSERT_TRUE(table.machine.start(0.0).ok());
  table.machine.startTimer("t_leaf", 5.0, table.a11);
  table.machine.startTimer("t_parent", 6.0, table.a1);
  table.machine.dispatch(Event("next"));
  // Exiting a11 cancels its timer; a1 is still active, so its timer stays.
  ASSERT_EQ(table.machine.pendingTimers().size(), 1U);
  EXPECT_EQ(table.machine.pendingTimers()[0].name, "t_parent");
  ASSERT_TRUE(table.machine.advance(10.0).ok());
  EXPECT_EQ(fired, 1);
}

TEST(StateMachineTimerTest, GivenATimerRestartedUnderTheSameNameThenOnlyTheNewDeadlineCounts) {
  LoggedTable table;
  std::vector<double> fired;
  table.machine.addInternalTransition(table.machine.root(), "t", {},
                                      [&](const Event&) { fired.push_back(table.machine.now()); });
  ASSERT_TRUE(table.machine.start(0.0).ok());
  table.machine.startTimer("t", 5.0, table.a);
  table.machine.startTimer("t", 7.0, table.a);
  EXPECT_EQ(table.machine.timerDeadline("t"), 7.0);
  ASSERT_TRUE(table.machine.advance(20.0).ok());
  EXPECT_EQ(fired, (std::vector<double>{7.0}));
  EXPECT_FALSE(table.machine.cancelTimer("t"));
}

TEST(StateMachineTimerTest, GivenATimerStartedByATimerActionThatIsAlreadyDueThenItFiresInTheSameAdvance) {
  LoggedTable table;
  std::vector<double> fired;
  table.machine.addInternalTransition(table.machine.root(), "first", {}, [&](const Event&) {
    fired.push_back(table.machine.now());
    table.machine.startTimer("second", table.machine.now() + 1.0, table.machine.root());
  });
  table.machine.addInternalTransition(table.machine.root(), "second", {},
                                      [&](const Event&) { fired.push_back(table.machine.now()); });
  ASSERT_TRUE(table.machine.start(0.0).ok());
  table.machine.startTimer("first", 2.0, table.machine.root());
  ASSERT_TRUE(table.machine.advance(10.0).ok());
  EXPECT_EQ(fired, (std::vector<double>{2.0, 3.0}));
}

TEST(StateMachineTimerTest, GivenACancelledTimerThenItDoesNotFire) {
  LoggedTable table;
  table.machine.addTransition(table.a11, "t", TransitionTarget::to(table.c));
  ASSERT_TRUE(table.machine.start(0.0).ok());
  table.machine.startTimer("t", 1.0, table.a11);
  EXPECT_TRUE(table.machine.cancelTimer("t"));
  ASSERT_TRUE(table.machine.advance(5.0).ok());
  EXPECT_EQ(table.machine.activePath(), "top/a/a1/a11");
}

TEST(StateMachineTimerTest, GivenATimerThatRearmsAtTheCurrentTimeThenAdvanceReportsItInsteadOfSpinning) {
  LoggedTable table;
  table.machine.addInternalTransition(table.machine.root(), "spin", {}, [&](const Event&) {
    table.machine.startTimer("spin", table.machine.now(), table.machine.root());
  });
  ASSERT_TRUE(table.machine.start(0.0).ok());
  table.machine.startTimer("spin", 1.0, table.machine.root());
  const Status<BehaviorCode> status = table.machine.advance(2.0);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("spin"), std::string::npos);
}

TEST(StateMachineTimerTest, GivenATimerFromAnUnhandledNameThenItIsDroppedQuietly) {
  LoggedTable table;
  ASSERT_TRUE(table.machine.start(0.0).ok());
  table.machine.startTimer("nobody_listens", 1.0, table.machine.root());
  ASSERT_TRUE(table.machine.advance(2.0).ok());
  EXPECT_TRUE(table.machine.pendingTimers().empty());
  EXPECT_EQ(table.machine.activePath(), "top/a/a1/a11");
}

}  // namespace
}  // namespace bondline::behaviors
