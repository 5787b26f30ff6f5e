#include "bondline/behaviors/state_machine.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "state_machine_test_support.hpp"

namespace bondline::behaviors {
namespace {

using testing::LoggedTable;
using Log = std::vector<std::string>;

TEST(StateMachineTest, GivenANewMachineWhenStartedThenItEntersTheInitialChainOutermostFirst) {
  LoggedTable table;
  EXPECT_FALSE(table.machine.running());
  ASSERT_TRUE(table.machine.start(2.0).ok());
  EXPECT_EQ(table.takeLog(), (Log{"enter top", "enter a", "enter a1", "enter a11"}));
  EXPECT_EQ(table.machine.activePath(), "top/a/a1/a11");
  EXPECT_EQ(table.machine.activeLeaf(), table.a11);
  EXPECT_TRUE(table.machine.isActive(table.a));
  EXPECT_TRUE(table.machine.isActive(table.machine.root()));
  EXPECT_FALSE(table.machine.isActive(table.a2));
  EXPECT_FALSE(table.machine.isActive(table.b));
  EXPECT_EQ(table.machine.now(), 2.0);
}

TEST(StateMachineTest, GivenAnExplicitInitialChildThenStartEntersIt) {
  LoggedTable table;
  table.machine.setInitial(table.machine.root(), table.b);
  table.machine.setInitial(table.b, table.b2);
  ASSERT_TRUE(table.machine.start(0.0).ok());
  EXPECT_EQ(table.machine.activePath(), "top/b/b2");
}

TEST(StateMachineTest, GivenCousinsWhenTransitioningThenExitsInnermostFirstActionThenEntriesOutermostFirst) {
  LoggedTable table;
  table.machine.addTransition(table.a11, "go", TransitionTarget::to(table.b2), {}, table.logAction("action"));
  ASSERT_TRUE(table.machine.start(0.0).ok());
  table.takeLog();
  EXPECT_EQ(table.machine.dispatch(Event("go")), DispatchResult::handled);
  EXPECT_EQ(table.takeLog(), (Log{"exit a11", "exit a1", "exit a", "action", "enter b", "enter b2"}));
  EXPECT_EQ(table.machine.activePath(), "top/b/b2");
}

TEST(StateMachineTest, GivenATransitionOnACompositeThenItFiresFromADeepLeafAndExitsEverythingBelowTheScope) {
  LoggedTable table;
  table.machine.addTransition(table.a, "go", TransitionTarget::to(table.a2), {}, table.logAction("action"));
  ASSERT_TRUE(table.machine.start(0.0).ok());
  table.takeLog();
  ASSERT_EQ(table.machine.dispatch(Event("go")), DispatchResult::handled);
  // a contains a2: a is exited and re-entered (external transition).
  EXPECT_EQ(table.takeLog(), (Log{"exit a11", "exit a1", "exit a", "action", "enter a", "enter a2"}));
}

TEST(StateMachineTest, GivenASiblingTargetInsideTheSameCompositeThenOnlyTheBranchBelowItChanges) {
  LoggedTable table;
  table.machine.addTransition(table.a11, "go", TransitionTarget::to(table.a12));
  ASSERT_TRUE(table.machine.start(0.0).ok());
  table.takeLog();
  table.machine.dispatch(Event("go"));
  EXPECT_EQ(table.takeLog(), (Log{"exit a11", "enter a12"}));
}

TEST(StateMachineTest, GivenAnAncestorTargetThenItIsExitedReenteredAndItsInitialChildEntered) {
  LoggedTable table;
  table.machine.addTransition(table.a12, "up", TransitionTarget::to(table.a1));
  table.machine.addTransition(table.a11, "go", TransitionTarget::to(table.a12));
  ASSERT_TRUE(table.machine.start(0.0).ok());
  table.machine.dispatch(Event("go"));
  table.takeLog();
  table.machine.dispatch(Event("up"));
  EXPECT_EQ(table.takeLog(), (Log{"exit a12", "exit a1", "enter a1", "enter a11"}));
}

TEST(StateMachineTest, GivenASelfTransitionThenTheStateIsExitedAndReentered) {
  LoggedTable table;
  table.machine.addTransition(table.a11, "again", TransitionTarget::to(table.a11), {}, table.logAction("action"));
  ASSERT_TRUE(table.machine.start(0.0).ok());
  table.takeLog();
  table.machine.dispatch(Event("again"));
  EXPECT_EQ(table.takeLog(), (Log{"exit a11", "action", "enter a11"}));
}

TEST(StateMachineTest, GivenAnInternalTransitionThenOnlyItsActionRuns) {
  LoggedTable table;
  table.machine.addInternalTransition(table.a, "tick", {}, table.logAction("tick"));
  ASSERT_TRUE(table.machine.start(0.0).ok());
  table.takeLog();
  EXPECT_EQ(table.machine.dispatch(Event("tick")), DispatchResult::handled);
  EXPECT_EQ(table.takeLog(), (Log{"tick"}));
  EXPECT_EQ(table.machine.activePath(), "top/a/a1/a11");
}

TEST(StateMachineTest, GivenAnInternalTransitionThenTimersOfTheActiveStatesSurviveIt) {
  LoggedTable table;
  table.machine.addInternalTransition(table.a11, "tick", {}, {});
  table.machine.onEntry(table.a11, [&](const Event&) { table.machine.startTimer("t", 5.0, table.a11); });
  ASSERT_TRUE(table.machine.start(0.0).ok());
  table.machine.dispatch(Event("tick"));
  EXPECT_EQ(table.machine.timerDeadline("t"), 5.0);
}

TEST(StateMachineTest, GivenGuardsThenTheFirstTransitionWhoseGuardHoldsFires) {
  LoggedTable table;
  const auto payloadIs = [](int expected) {
    return [expected](const Event& event) {
      const int* value = event.payloadAs<int>();
      return value != nullptr && *value == expected;
    };
  };
  table.machine.addTransition(table.a11, "pick", TransitionTarget::to(table.b1), payloadIs(1));
  table.machine.addTransition(table.a11, "pick", TransitionTarget::to(table.b2), payloadIs(2));
  table.machine.addTransition(table.a11, "pick", TransitionTarget::to(table.c), payloadIs(2));
  ASSERT_TRUE(table.machine.start(0.0).ok());
  EXPECT_EQ(table.machine.dispatch(Event("pick", 3)), DispatchResult::unhandled);
  EXPECT_EQ(table.machine.activePath(), "top/a/a1/a11");
  EXPECT_EQ(table.machine.dispatch(Event("pick", 2)), DispatchResult::handled);
  EXPECT_EQ(table.machine.activePath(), "top/b/b2");
}

TEST(StateMachineTest, GivenAGuardThatFailsAtTheLeafThenTheEventBubblesToTheParent) {
  LoggedTable table;
  table.machine.addTransition(table.a11, "go", TransitionTarget::to(table.b1), [](const Event&) { return false; });
  table.machine.addTransition(table.a, "go", TransitionTarget::to(table.c));
  ASSERT_TRUE(table.machine.start(0.0).ok());
  table.machine.dispatch(Event("go"));
  EXPECT_EQ(table.machine.activePath(), "top/c");
}

TEST(StateMachineTest, GivenHandlersAtTwoLevelsThenTheInnermostWins) {
  LoggedTable table;
  table.machine.addTransition(table.a, "go", TransitionTarget::to(table.c));
  table.machine.addTransition(table.a11, "go", TransitionTarget::to(table.b1));
  ASSERT_TRUE(table.machine.start(0.0).ok());
  table.machine.dispatch(Event("go"));
  EXPECT_EQ(table.machine.activePath(), "top/b/b1");
}

TEST(StateMachineTest, GivenAnEventWithAPayloadThenGuardAndActionSeeIt) {
  LoggedTable table;
  std::string seen;
  table.machine.addTransition(
      table.a11, "named", TransitionTarget::to(table.c),
      [](const Event& event) { return event.payloadAs<std::string>() != nullptr; },
      [&](const Event& event) { seen = *event.payloadAs<std::string>(); });
  ASSERT_TRUE(table.machine.start(0.0).ok());
  EXPECT_EQ(table.machine.dispatch(Event("named", 7)), DispatchResult::unhandled);
  EXPECT_EQ(table.machine.dispatch(Event("named", std::string("payload"))), DispatchResult::handled);
  EXPECT_EQ(seen, "payload");
}

TEST(StateMachineTest, GivenAnEventDispatchedFromAnActionThenItRunsAfterTheCurrentTransitionCompletes) {
  LoggedTable table;
  table.machine.addTransition(table.a11, "first", TransitionTarget::to(table.b1), {}, [&](const Event&) {
    table.log.push_back("action first");
    EXPECT_EQ(table.machine.dispatch(Event("second")), DispatchResult::queued);
  });
  table.machine.addTransition(table.b1, "second", TransitionTarget::to(table.c), {}, table.logAction("action second"));
  ASSERT_TRUE(table.machine.start(0.0).ok());
  table.takeLog();
  table.machine.dispatch(Event("first"));
  EXPECT_EQ(table.takeLog(), (Log{"exit a11", "exit a1", "exit a", "action first", "enter b", "enter b1", "exit b1",
                                  "exit b", "action second", "enter c"}));
}

TEST(StateMachineTest, GivenAnEventPostedFromAnEntryActionAtStartThenItIsHandledBeforeStartReturns) {
  LoggedTable table;
  table.machine.onEntry(table.a11, [&](const Event& cause) {
    EXPECT_EQ(cause.name, kStartEventName);
    table.machine.dispatch(Event("go"));
  });
  table.machine.addTransition(table.a11, "go", TransitionTarget::to(table.c));
  ASSERT_TRUE(table.machine.start(0.0).ok());
  EXPECT_EQ(table.machine.activePath(), "top/c");
}

TEST(StateMachineTest, GivenEntryAndExitActionsThenTheySeeTheCausingEvent) {
  LoggedTable table;
  std::string exit_cause, entry_cause;
  table.machine.onExit(table.a11, [&](const Event& cause) { exit_cause = cause.name; });
  table.machine.onEntry(table.b1, [&](const Event& cause) { entry_cause = cause.name; });
  table.machine.addTransition(table.a, "leave", TransitionTarget::to(table.b));
  ASSERT_TRUE(table.machine.start(0.0).ok());
  table.machine.dispatch(Event("leave"));
  EXPECT_EQ(exit_cause, "leave");
  EXPECT_EQ(entry_cause, "leave");
}

TEST(StateMachineTest, GivenATransitionObserverThenItSeesExternalTransitionsOnly) {
  LoggedTable table;
  std::vector<TransitionRecord> records;
  table.machine.setTransitionObserver([&](const TransitionRecord& record) { records.push_back(record); });
  table.machine.addInternalTransition(table.a11, "tick", {}, {});
  table.machine.addTransition(table.a11, "go", TransitionTarget::to(table.b2));
  ASSERT_TRUE(table.machine.start(1.0).ok());
  ASSERT_TRUE(table.machine.advance(4.5).ok());
  table.machine.dispatch(Event("tick"));
  table.machine.dispatch(Event("go"));
  ASSERT_EQ(records.size(), 1U);
  EXPECT_EQ(records[0].event, "go");
  EXPECT_EQ(records[0].from, "top/a/a1/a11");
  EXPECT_EQ(records[0].to, "top/b/b2");
  EXPECT_EQ(records[0].time_s, 4.5);
}

TEST(StateMachineTest, GivenPathsThenFindStateResolvesThemAndRejectsUnknownOnes) {
  LoggedTable table;
  EXPECT_EQ(table.machine.findState("top"), table.machine.root());
  EXPECT_EQ(table.machine.findState("top/a/a1/a12"), table.a12);
  EXPECT_EQ(table.machine.pathOf(table.b2), "top/b/b2");
  EXPECT_FALSE(table.machine.findState("top/a/a12").has_value());
  EXPECT_FALSE(table.machine.findState("other/a").has_value());
  EXPECT_FALSE(table.machine.findState("top/").has_value());
  EXPECT_FALSE(table.machine.findState("").has_value());
}

TEST(StateMachineTest, GivenMisuseWhileBuildingThenLogicErrorsAreThrown) {
  LoggedTable table;
  EXPECT_THROW(table.machine.addState("a", table.machine.root()), std::logic_error);  // duplicate sibling
  EXPECT_THROW(table.machine.addState("x/y", table.machine.root()), std::logic_error);
  EXPECT_THROW(table.machine.addState("x", 99), std::logic_error);
  EXPECT_THROW(table.machine.setInitial(table.a, table.b1), std::logic_error);
  EXPECT_THROW(table.machine.addTransition(table.a, "go", TransitionTarget::to(table.machine.root())),
               std::logic_error);
  ASSERT_TRUE(table.machine.start(0.0).ok());
  EXPECT_THROW(table.machine.addState("late", table.machine.root()), std::logic_error);
  EXPECT_THROW(table.machine.startTimer("t", 1.0, table.b), std::logic_error);  // b is not active
  EXPECT_THROW(table.machine.startTimer("t", std::nan(""), table.a), std::logic_error);
}

TEST(StateMachineTest, GivenBadRunCallsThenTheyAreRefusedAsValues) {
  LoggedTable table;
  EXPECT_EQ(table.machine.dispatch(Event("go")), DispatchResult::not_running);
  EXPECT_FALSE(table.machine.advance(1.0).ok());
  EXPECT_FALSE(table.machine.start(std::nan("")).ok());
  EXPECT_FALSE(table.machine.running());
  ASSERT_TRUE(table.machine.start(3.0).ok());
  EXPECT_FALSE(table.machine.start(3.0).ok());
  const Status<BehaviorCode> backwards = table.machine.advance(2.0);
  EXPECT_FALSE(backwards.ok());
  EXPECT_NE(backwards.message().find("backwards"), std::string::npos);
  EXPECT_FALSE(table.machine.advance(std::nan("")).ok());
  EXPECT_FALSE(table.machine.advance(INFINITY).ok());
  EXPECT_EQ(table.machine.now(), 3.0);
}

TEST(StateMachineTest, GivenAHistoryTargetOnAStateWithoutHistoryThenStartFails) {
  LoggedTable table(HistoryKind::none);
  table.machine.addTransition(table.c, "back", TransitionTarget::historyOf(table.a));
  const Status<BehaviorCode> status = table.machine.start(0.0);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("history"), std::string::npos);
}

TEST(StateMachineTest, GivenAnActionThatThrowsThenTheMachineStillAcceptsLaterEvents) {
  LoggedTable table;
  table.machine.addInternalTransition(table.a11, "boom", {}, [](const Event&) { throw std::runtime_error("boom"); });
  table.machine.addTransition(table.a11, "go", TransitionTarget::to(table.c));
  ASSERT_TRUE(table.machine.start(0.0).ok());
  EXPECT_THROW(table.machine.dispatch(Event("boom")), std::runtime_error);
  EXPECT_EQ(table.machine.dispatch(Event("go")), DispatchResult::handled);
  EXPECT_TRUE(table.machine.advance(1.0).ok());
}

}  // namespace
}  // namespace bondline::behaviors
