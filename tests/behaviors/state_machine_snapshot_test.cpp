#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "bondline/behaviors/state_machine.hpp"
#include "bondline/core/random.hpp"
#include "state_machine_test_support.hpp"

namespace bondline::behaviors {
namespace {

using testing::LoggedTable;

// The logged table with transitions, guards, history, timers that depend on the
// context and a context codec: everything a snapshot has to carry.
struct RichMachine {
  LoggedTable table;
  int counter = 0;

  explicit RichMachine(HistoryKind history = HistoryKind::deep) : table(history) {
    StateMachine& m = table.machine;
    m.addTransition(table.a11, "next", TransitionTarget::to(table.a12));
    m.addTransition(table.a12, "next", TransitionTarget::to(table.a2));
    m.addTransition(table.a2, "next", TransitionTarget::to(table.b));
    m.addTransition(table.b1, "next", TransitionTarget::to(table.b2));
    m.addTransition(table.b2, "next", TransitionTarget::to(table.c));
    m.addTransition(table.c, "next", TransitionTarget::to(table.a));
    m.addTransition(table.a, "pause", TransitionTarget::to(table.c));
    m.addTransition(table.b, "pause", TransitionTarget::to(table.c));
    m.addTransition(table.c, "resume", TransitionTarget::historyOf(table.a));
    m.addTransition(table.b, "jump", TransitionTarget::to(table.a12),
                    [this](const Event&) { return counter % 2 == 0; });
    m.addInternalTransition(m.root(), "tick", {}, [this](const Event& event) { counter += *event.payloadAs<int>(); });
    m.onEntry(table.a12, [this](const Event& cause) {
      table.log.push_back("enter a12 by " + cause.name);
      table.machine.startTimer("a12_timeout", table.machine.now() + 3.0 + counter % 5, table.a12);
    });
    m.addTransition(table.a12, "a12_timeout", TransitionTarget::to(table.b1));
    m.onEntry(table.b,
              [this](const Event&) { table.machine.startTimer("b_timer", table.machine.now() + 4.0, table.b); });
    m.addTransition(table.b, "b_timer", TransitionTarget::to(table.c));
    m.onEntry(table.c, [this](const Event&) {
      table.machine.startTimer("c_timer", table.machine.now() + 2.0, table.machine.root());
    });
    m.addInternalTransition(m.root(), "c_timer", {}, [this](const Event&) { counter += 100; });
    m.setContextCodec(ContextCodec{[this] {
                                     return nlohmann::json{{"counter", counter}};
                                   },
                                   [this](const nlohmann::json& context) {
                                     if (!context.is_object() || !context.contains("counter") ||
                                         !context["counter"].is_number_integer()) {
                                       return failure(BehaviorCode::invalid_input, "counter must be an integer");
                                     }
                                     counter = context["counter"].get<int>();
                                     return Status<BehaviorCode>::success();
                                   }});
  }
};

struct Step {
  double dt = 0.0;
  std::string event;
  int payload = 0;
};

std::vector<Step> randomSteps(RandomStream& random, int count) {
  const char* names[] = {"next", "next", "pause", "resume", "jump", "tick", "nothing"};
  std::vector<Step> steps;
  for (int i = 0; i < count; ++i) {
    const auto pick = static_cast<int>(random.uniform(0.0, 7.0));
    steps.push_back(
        Step{random.uniform(0.0, 2.5), names[std::min(pick, 6)], static_cast<int>(random.uniform(-3.0, 4.0))});
  }
  return steps;
}

void apply(RichMachine& rich, const Step& step) {
  ASSERT_TRUE(rich.table.machine.advance(rich.table.machine.now() + step.dt).ok());
  rich.table.machine.dispatch(Event(step.event, step.payload));
}

TEST(StateMachineSnapshotTest, GivenAMidRunSnapshotThenAFreshMachineRestoredFromItBehavesIdentically) {
  RandomStream random(2024, "state_machine_snapshot");
  int snapshots_with_timers_and_history = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const HistoryKind history = trial % 2 == 0 ? HistoryKind::deep : HistoryKind::shallow;
    RichMachine original(history);
    ASSERT_TRUE(original.table.machine.start(random.uniform(0.0, 10.0)).ok());
    const std::vector<Step> steps = randomSteps(random, 60);
    const auto split = static_cast<std::size_t>(random.uniform(1.0, 59.0));
    for (std::size_t i = 0; i < split; ++i) apply(original, steps[i]);

    // Through text, as a journal would store it.
    const std::string text = original.table.machine.snapshot().dump();
    const nlohmann::json parsed = nlohmann::json::parse(text);
    if (!parsed["timers"].empty() && !parsed["history"].empty()) ++snapshots_with_timers_and_history;
    RichMachine restored(history);
    const Status<BehaviorCode> status = restored.table.machine.restore(nlohmann::json::parse(text));
    ASSERT_TRUE(status.ok()) << status.message();
    EXPECT_TRUE(restored.table.log.empty()) << "restore must not run entry actions";
    EXPECT_EQ(restored.table.machine.activePath(), original.table.machine.activePath());
    EXPECT_EQ(restored.counter, original.counter);
    EXPECT_EQ(restored.table.machine.snapshot(), original.table.machine.snapshot());

    original.table.takeLog();
    for (std::size_t i = split; i < steps.size(); ++i) {
      apply(original, steps[i]);
      apply(restored, steps[i]);
      ASSERT_EQ(restored.table.log, original.table.log) << "trial " << trial << " step " << i;
      ASSERT_EQ(restored.table.machine.activePath(), original.table.machine.activePath());
    }
    EXPECT_EQ(restored.table.machine.snapshot(), original.table.machine.snapshot()) << "trial " << trial;
  }
  // The random runs must actually have carried timers and history across.
  EXPECT_GT(snapshots_with_timers_and_history, 10);
}

TEST(StateMachineSnapshotTest, GivenASnapshotThenItNamesTheLeafTheHistoryAndTheTimersWithDeadlines) {
  RichMachine rich;
  ASSERT_TRUE(rich.table.machine.start(1.0).ok());
  rich.table.machine.dispatch(Event("next"));   // a12, timer at 1 + 3
  rich.table.machine.dispatch(Event("pause"));  // c, history a12, c_timer at 1 + 2
  const nlohmann::json snapshot = rich.table.machine.snapshot();
  EXPECT_EQ(snapshot["active"], "top/c");
  EXPECT_EQ(snapshot["now_s"], 1.0);
  ASSERT_EQ(snapshot["history"].size(), 1U);
  EXPECT_EQ(snapshot["history"][0]["state"], "top/a");
  EXPECT_EQ(snapshot["history"][0]["recorded"], "top/a/a1/a12");
  ASSERT_EQ(snapshot["timers"].size(), 1U);  // a12_timeout was cancelled when a12 exited
  EXPECT_EQ(snapshot["timers"][0]["name"], "c_timer");
  EXPECT_EQ(snapshot["timers"][0]["deadline_s"], 3.0);
  EXPECT_EQ(snapshot["timers"][0]["owner"], "top");
  EXPECT_EQ(snapshot["context"]["counter"], 0);
}

class StateMachineRestoreErrorTest : public ::testing::TestWithParam<std::pair<std::string, std::string>> {};

TEST_P(StateMachineRestoreErrorTest, GivenABrokenSnapshotThenRestoreFailsNamingTheProblemAndChangesNothing) {
  RichMachine source;
  ASSERT_TRUE(source.table.machine.start(1.0).ok());
  source.table.machine.dispatch(Event("next"));
  source.table.machine.dispatch(Event("pause"));
  source.table.machine.dispatch(Event("tick", 5));
  nlohmann::json snapshot = source.table.machine.snapshot();
  const auto& [pointer_and_value, expected_text] = GetParam();
  const auto separator = pointer_and_value.find('=');
  const std::string pointer = pointer_and_value.substr(0, separator);
  const std::string value = pointer_and_value.substr(separator + 1);
  if (value == "<remove>") {
    const nlohmann::json::json_pointer path(pointer);
    snapshot[path.parent_pointer()].erase(path.back());
  } else {
    snapshot[nlohmann::json::json_pointer(pointer)] = nlohmann::json::parse(value);
  }

  RichMachine target;
  const Status<BehaviorCode> status = target.table.machine.restore(snapshot);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find(expected_text), std::string::npos) << status.message();
  EXPECT_FALSE(target.table.machine.running());
  EXPECT_EQ(target.counter, 0);
  // The refused machine can still start normally.
  EXPECT_TRUE(target.table.machine.start(0.0).ok());
}

INSTANTIATE_TEST_SUITE_P(
    Cases, StateMachineRestoreErrorTest,
    ::testing::Values(
        std::pair{"/format=\"other/1\"", "format"}, std::pair{"/format=3", "format"},
        std::pair{"/now_s=\"soon\"", "now_s"}, std::pair{"/active=\"top/zzz\"", "unknown state top/zzz"},
        std::pair{"/active=\"top/a/a1\"", "not a leaf"}, std::pair{"/active=<remove>", "active"},
        std::pair{"/history/0/state=\"top/b\"", "has no history"},
        std::pair{"/history/0/recorded=\"top/a/a9\"", "unknown state top/a/a9"},
        std::pair{"/history/0/recorded=\"top/b/b1\"", "not a leaf inside it"},
        std::pair{"/history/0/recorded=\"top/a/a1\"", "not a leaf inside it"}, std::pair{"/history=7", "history"},
        std::pair{"/timers/0/owner=\"top/b\"", "not active"}, std::pair{"/timers/0/owner=\"top/q\"", "unknown owner"},
        std::pair{"/timers/0/deadline_s=\"x\"", "deadline_s"}, std::pair{"/timers/0/sequence=-1", "sequence"},
        std::pair{"/timers/-={\"name\":\"c_timer\",\"deadline_s\":1.0,\"owner\":\"top\",\"sequence\":0}", "unique"},
        std::pair{"/next_timer_sequence=0", "next_timer_sequence"},
        std::pair{"/context/counter=\"five\"", "context: counter must be an integer"},
        std::pair{"/context=null", "context is missing"}));

TEST(StateMachineSnapshotTest, GivenAStartedMachineThenRestoreIsRefused) {
  RichMachine rich;
  ASSERT_TRUE(rich.table.machine.start(0.0).ok());
  const nlohmann::json snapshot = rich.table.machine.snapshot();
  EXPECT_FALSE(rich.table.machine.restore(snapshot).ok());
}

TEST(StateMachineSnapshotTest, GivenAShallowSnapshotThenARecordBelowTheDirectChildIsRefused) {
  RichMachine source(HistoryKind::shallow);
  ASSERT_TRUE(source.table.machine.start(0.0).ok());
  source.table.machine.dispatch(Event("pause"));
  nlohmann::json snapshot = source.table.machine.snapshot();
  ASSERT_EQ(snapshot["history"][0]["recorded"], "top/a/a1");
  snapshot["history"][0]["recorded"] = "top/a/a1/a11";
  RichMachine target(HistoryKind::shallow);
  const Status<BehaviorCode> status = target.table.machine.restore(snapshot);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("not a direct child"), std::string::npos);
}

TEST(StateMachineSnapshotTest, GivenAMachineWithoutCodecThenAContextInTheSnapshotIsRefused) {
  RichMachine source;
  ASSERT_TRUE(source.table.machine.start(0.0).ok());
  LoggedTable plain;
  const Status<BehaviorCode> status = plain.machine.restore(source.table.machine.snapshot());
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("no context codec"), std::string::npos);
}

}  // namespace
}  // namespace bondline::behaviors
