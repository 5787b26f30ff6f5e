#pragma once
// A small hierarchical state machine (UML statechart semantics, run to
// completion) whose whole runtime state is plain data: the active leaf, the
// history records and the pending timers. That is what makes a snapshot and a
// restore into a fresh machine exact, and why Boost.Statechart (states are live
// objects, history is private) and Boost.MSM (compile-time tables, no names at
// run time) were not used.
//
// Building: states form a tree under a root; each composite state enters an
// initial child (the first child added unless set). Transitions are declared on
// a state for an event name, with an optional guard and action:
//   - external: exit from the active leaf up to the least common ancestor of the
//     declaring state and the target (innermost first), run the action, enter
//     from there down to the target (outermost first), then the initial
//     children, or the history record when the target is `historyOf(state)`.
//     A target that contains the declaring state (or is it) is exited and
//     re-entered.
//   - internal: run the action only; no state is exited or entered.
// An event goes to the active leaf first and bubbles up to its ancestors; at
// each state the first transition whose guard holds fires. Events dispatched
// from inside an action are queued and handled after the current one.
//
// History: a composite declared with shallow history records, when it exits, its
// active direct child (re-entry then descends by initial children); with deep
// history it records the active leaf (re-entry restores it exactly).
//
// Time is an argument: advance(now) fires every timer whose deadline has come,
// earliest first (ties in the order they were started), each as an event named
// after the timer with a TimerExpired payload, with now() equal to the deadline
// while it is handled. A timer belongs to an active state and is cancelled when
// that state exits. The machine never reads a clock.
#include <cstdint>
#include <deque>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bondline/behaviors/behavior_result.hpp"
#include "bondline/behaviors/event.hpp"

namespace bondline::behaviors {

using StateId = int;
inline constexpr StateId kNoState = -1;

enum class HistoryKind { none, shallow, deep };

struct TransitionTarget {
  StateId state = kNoState;
  bool via_history = false;
  static TransitionTarget to(StateId target) { return {target, false}; }
  static TransitionTarget historyOf(StateId composite) { return {composite, true}; }
};

// Entry and exit actions see the event that caused the change (a "start" event
// when the machine starts), so that, for example, a state can tell a resume
// from a first entry.
using StateAction = std::function<void(const Event& cause)>;
using TransitionAction = std::function<void(const Event& event)>;
using Guard = std::function<bool(const Event& event)>;

enum class DispatchResult { handled, unhandled, queued, not_running };

struct TransitionRecord {
  double time_s = 0.0;
  std::string event;
  std::string from;  // active leaf path before
  std::string to;    // active leaf path after
};

struct TimerInfo {
  std::string name;
  double deadline_s = 0.0;
  StateId owner = kNoState;
};

// How the user's own data rides along in a snapshot. `load` must either
// accept the whole context or leave it unchanged.
struct ContextCodec {
  std::function<nlohmann::json()> save;
  std::function<Status<BehaviorCode>(const nlohmann::json&)> load;
};

class StateMachine {
 public:
  explicit StateMachine(std::string root_name);
  StateMachine(const StateMachine&) = delete;
  StateMachine& operator=(const StateMachine&) = delete;

  // --- Building (before start or restore) ---
  StateId root() const { return 0; }
  StateId addState(std::string name, StateId parent);
  void setInitial(StateId composite, StateId child);
  void setHistory(StateId composite, HistoryKind kind);
  void onEntry(StateId state, StateAction action);
  void onExit(StateId state, StateAction action);
  void addTransition(StateId source, std::string event, TransitionTarget target, Guard guard = {},
                     TransitionAction action = {});
  void addInternalTransition(StateId source, std::string event, Guard guard, TransitionAction action);
  void setContextCodec(ContextCodec codec);
  // Called after every external transition (not for internal ones).
  void setTransitionObserver(std::function<void(const TransitionRecord&)> observer);

  // --- Running ---
  // Enters the root and its initial children at mission time `now_s`. Fails on
  // a non-finite time, a second start, or a table that cannot run (a history
  // target on a state without history).
  Status<BehaviorCode> start(double now_s);
  // Fires the due timers, then sets now() = now_s. Time must be finite and must
  // not go backwards; not callable from inside an action.
  Status<BehaviorCode> advance(double now_s);
  DispatchResult dispatch(Event event);

  // Starting a timer under a name already pending replaces it. The owner must be
  // active (the leaf or one of its ancestors); otherwise std::logic_error.
  void startTimer(std::string name, double deadline_s, StateId owner);
  bool cancelTimer(std::string_view name);
  std::optional<double> timerDeadline(std::string_view name) const;
  std::vector<TimerInfo> pendingTimers() const;  // earliest first

  // --- Introspection ---
  bool running() const { return leaf_ != kNoState; }
  double now() const { return now_; }
  StateId activeLeaf() const { return leaf_; }
  bool isActive(StateId state) const;  // the leaf or one of its ancestors
  std::string activePath() const;      // e.g. "mission/cure/hold"
  std::string pathOf(StateId state) const;
  const std::string& nameOf(StateId state) const;
  StateId parentOf(StateId state) const;
  std::optional<StateId> findState(std::string_view path) const;
  // The recorded state of a composite with history, if it has exited before.
  std::optional<StateId> historyRecord(StateId composite) const;
  std::size_t stateCount() const { return states_.size(); }

  // --- Snapshot ---
  nlohmann::json snapshot() const;
  // Into a machine with the same table that has not started. Checks everything
  // (format, every state path, history kinds, timer owners active, finite
  // times, the context) before changing anything; no entry action runs.
  Status<BehaviorCode> restore(const nlohmann::json& snapshot);

 private:
  struct Transition {
    std::string event;
    TransitionTarget target;
    bool internal = false;
    Guard guard;
    TransitionAction action;
  };
  struct Node {
    std::string name;
    StateId parent = kNoState;
    int depth = 0;
    std::vector<StateId> children;
    StateId initial = kNoState;
    HistoryKind history = HistoryKind::none;
    StateAction entry;
    StateAction exit;
    std::vector<Transition> transitions;
  };
  struct Timer {
    std::string name;
    double deadline_s = 0.0;
    StateId owner = kNoState;
    std::uint64_t sequence = 0;
  };

  void checkState(StateId state, const char* what) const;
  void requireBuilding(const char* what) const;
  bool isAncestorOrSelf(StateId ancestor, StateId state) const;
  StateId transitionScope(StateId source, StateId target) const;
  DispatchResult process(const Event& event);
  void fire(const Transition& transition, StateId source, const Event& event);
  void exitUpTo(StateId scope, const Event& cause);
  void enterDownTo(StateId scope, StateId target, const Event& cause);
  void descend(StateId state, bool via_history, const Event& cause);
  void enter(StateId state, const Event& cause);
  void drainQueue();
  std::vector<Timer>::iterator earliestTimer();

  std::vector<Node> states_;
  std::vector<StateId> history_records_;  // per state; kNoState when none
  std::vector<Timer> timers_;
  std::uint64_t next_timer_sequence_ = 0;
  StateId leaf_ = kNoState;
  double now_ = 0.0;
  bool busy_ = false;  // inside start, dispatch or advance
  std::deque<Event> queue_;
  ContextCodec codec_;
  std::function<void(const TransitionRecord&)> observer_;
};

}  // namespace bondline::behaviors
