#include "bondline/behaviors/state_machine.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace bondline::behaviors {
namespace {

// A timer that keeps re-arming itself at or before the current time would spin
// advance() forever; this many firings in one call is taken as that bug.
constexpr int kMaxTimerFiringsPerAdvance = 100000;

// Leaves `flag` false and the queue empty however the scope ends, so that an
// action that throws does not leave the machine refusing every later call.
class BusyScope {
 public:
  BusyScope(bool& flag, std::deque<Event>& queue) : flag_(flag), queue_(queue) { flag_ = true; }
  ~BusyScope() {
    flag_ = false;
    queue_.clear();
  }
  BusyScope(const BusyScope&) = delete;
  BusyScope& operator=(const BusyScope&) = delete;

 private:
  bool& flag_;
  std::deque<Event>& queue_;
};

}  // namespace

StateMachine::StateMachine(std::string root_name) {
  if (root_name.empty() || root_name.find('/') != std::string::npos) {
    throw std::logic_error("state machine: the root needs a name without '/'");
  }
  Node root;
  root.name = std::move(root_name);
  states_.push_back(std::move(root));
  history_records_.push_back(kNoState);
}

void StateMachine::checkState(StateId state, const char* what) const {
  if (state < 0 || state >= static_cast<StateId>(states_.size())) {
    throw std::logic_error(std::string("state machine: ") + what + ": no state " + std::to_string(state));
  }
}

void StateMachine::requireBuilding(const char* what) const {
  if (running()) throw std::logic_error(std::string("state machine: ") + what + " after the machine started");
}

StateId StateMachine::addState(std::string name, StateId parent) {
  requireBuilding("addState");
  checkState(parent, "addState parent");
  if (name.empty() || name.find('/') != std::string::npos) {
    throw std::logic_error("state machine: a state needs a name without '/'");
  }
  for (const StateId sibling : states_[parent].children) {
    if (states_[sibling].name == name) {
      throw std::logic_error("state machine: " + pathOf(parent) + " already has a child " + name);
    }
  }
  const auto id = static_cast<StateId>(states_.size());
  Node node;
  node.name = std::move(name);
  node.parent = parent;
  node.depth = states_[parent].depth + 1;
  states_.push_back(std::move(node));
  history_records_.push_back(kNoState);
  states_[parent].children.push_back(id);
  if (states_[parent].initial == kNoState) states_[parent].initial = id;
  return id;
}

void StateMachine::setInitial(StateId composite, StateId child) {
  requireBuilding("setInitial");
  checkState(composite, "setInitial");
  checkState(child, "setInitial child");
  if (states_[child].parent != composite) {
    throw std::logic_error("state machine: " + pathOf(child) + " is not a child of " + pathOf(composite));
  }
  states_[composite].initial = child;
}

void StateMachine::setHistory(StateId composite, HistoryKind kind) {
  requireBuilding("setHistory");
  checkState(composite, "setHistory");
  states_[composite].history = kind;
}

void StateMachine::onEntry(StateId state, StateAction action) {
  requireBuilding("onEntry");
  checkState(state, "onEntry");
  states_[state].entry = std::move(action);
}

void StateMachine::onExit(StateId state, StateAction action) {
  requireBuilding("onExit");
  checkState(state, "onExit");
  states_[state].exit = std::move(action);
}

void StateMachine::addTransition(StateId source, std::string event, TransitionTarget target, Guard guard,
                                 TransitionAction action) {
  requireBuilding("addTransition");
  checkState(source, "addTransition source");
  checkState(target.state, "addTransition target");
  if (target.state == root()) throw std::logic_error("state machine: the root cannot be a transition target");
  states_[source].transitions.push_back(
      Transition{std::move(event), target, false, std::move(guard), std::move(action)});
}

void StateMachine::addInternalTransition(StateId source, std::string event, Guard guard, TransitionAction action) {
  requireBuilding("addInternalTransition");
  checkState(source, "addInternalTransition");
  states_[source].transitions.push_back(
      Transition{std::move(event), TransitionTarget{}, true, std::move(guard), std::move(action)});
}

void StateMachine::setContextCodec(ContextCodec codec) {
  requireBuilding("setContextCodec");
  codec_ = std::move(codec);
}

void StateMachine::setTransitionObserver(std::function<void(const TransitionRecord&)> observer) {
  observer_ = std::move(observer);
}

Status<BehaviorCode> StateMachine::start(double now_s) {
  if (running()) return failure(BehaviorCode::wrong_state, "state machine: already started");
  if (!std::isfinite(now_s)) return failure(BehaviorCode::invalid_input, "state machine: start time is not finite");
  for (const Node& node : states_) {
    for (const Transition& transition : node.transitions) {
      if (transition.target.via_history && states_[transition.target.state].history == HistoryKind::none) {
        return failure(BehaviorCode::invalid_table, "state machine: " + node.name + " on " + transition.event +
                                                    " targets the history of " + pathOf(transition.target.state) +
                                                    ", which has none");
      }
    }
  }
  BusyScope busy(busy_, queue_);
  now_ = now_s;
  const Event cause(kStartEventName);
  enterDownTo(kNoState, root(), cause);
  descend(root(), false, cause);
  drainQueue();
  return {};
}

Status<BehaviorCode> StateMachine::advance(double now_s) {
  if (!running()) return failure(BehaviorCode::wrong_state, "state machine: advance before start");
  if (busy_) return failure(BehaviorCode::wrong_state, "state machine: advance from inside an action");
  if (!std::isfinite(now_s)) return failure(BehaviorCode::invalid_input, "state machine: time is not finite");
  if (now_s < now_) {
    return failure(BehaviorCode::invalid_input, "state machine: time went backwards (" + std::to_string(now_s) +
                                                " s < " + std::to_string(now_) + " s)");
  }
  BusyScope busy(busy_, queue_);
  for (int firings = 0;; ++firings) {
    const auto due = earliestTimer();
    if (due == timers_.end() || due->deadline_s > now_s) break;
    if (firings == kMaxTimerFiringsPerAdvance) {
      return failure(BehaviorCode::invalid_table,
                     "state machine: timer " + due->name + " keeps re-arming at the current time");
    }
    const Timer timer = *due;
    timers_.erase(due);
    now_ = std::max(now_, timer.deadline_s);
    process(Event(timer.name, TimerExpired{timer.name, timer.deadline_s}));
    drainQueue();
  }
  now_ = now_s;
  return {};
}

DispatchResult StateMachine::dispatch(Event event) {
  if (!running()) return DispatchResult::not_running;
  if (busy_) {
    queue_.push_back(std::move(event));
    return DispatchResult::queued;
  }
  BusyScope busy(busy_, queue_);
  const DispatchResult result = process(event);
  drainQueue();
  return result;
}

void StateMachine::drainQueue() {
  while (!queue_.empty()) {
    const Event next = std::move(queue_.front());
    queue_.pop_front();
    process(next);
  }
}

DispatchResult StateMachine::process(const Event& event) {
  for (StateId state = leaf_; state != kNoState; state = states_[state].parent) {
    for (const Transition& transition : states_[state].transitions) {
      if (transition.event != event.name) continue;
      if (transition.guard && !transition.guard(event)) continue;
      fire(transition, state, event);
      return DispatchResult::handled;
    }
  }
  return DispatchResult::unhandled;
}

void StateMachine::fire(const Transition& transition, StateId source, const Event& event) {
  if (transition.internal) {
    if (transition.action) transition.action(event);
    return;
  }
  const std::string from = observer_ ? activePath() : std::string();
  const StateId target = transition.target.state;
  const StateId scope = transitionScope(source, target);
  exitUpTo(scope, event);
  if (transition.action) transition.action(event);
  enterDownTo(scope, target, event);
  descend(target, transition.target.via_history, event);
  if (observer_) observer_(TransitionRecord{now_, event.name, from, activePath()});
}

bool StateMachine::isAncestorOrSelf(StateId ancestor, StateId state) const {
  for (StateId walk = state; walk != kNoState; walk = states_[walk].parent) {
    if (walk == ancestor) return true;
  }
  return false;
}

// The state that stays active through the transition: the deepest common
// ancestor, moved one up when source and target are nested in each other so
// that the outer one is exited and re-entered (never above the root).
StateId StateMachine::transitionScope(StateId source, StateId target) const {
  StateId common = source;
  while (!isAncestorOrSelf(common, target)) common = states_[common].parent;
  if ((common == source || common == target) && common != root()) common = states_[common].parent;
  return common;
}

void StateMachine::exitUpTo(StateId scope, const Event& cause) {
  const StateId old_leaf = leaf_;
  StateId exited_child = kNoState;
  while (leaf_ != scope) {
    const StateId state = leaf_;
    Node& node = states_[state];
    if (node.exit) node.exit(cause);
    std::erase_if(timers_, [state](const Timer& timer) { return timer.owner == state; });
    if (node.history == HistoryKind::deep && state != old_leaf) history_records_[state] = old_leaf;
    if (node.history == HistoryKind::shallow && exited_child != kNoState) history_records_[state] = exited_child;
    exited_child = state;
    leaf_ = node.parent;
  }
}

void StateMachine::enterDownTo(StateId scope, StateId target, const Event& cause) {
  std::vector<StateId> path;
  for (StateId walk = target; walk != scope; walk = states_[walk].parent) path.push_back(walk);
  for (auto state = path.rbegin(); state != path.rend(); ++state) enter(*state, cause);
}

void StateMachine::enter(StateId state, const Event& cause) {
  leaf_ = state;
  if (states_[state].entry) states_[state].entry(cause);
}

void StateMachine::descend(StateId state, bool via_history, const Event& cause) {
  StateId current = state;
  const StateId record = history_records_[state];
  if (via_history && record != kNoState) {
    if (states_[state].history == HistoryKind::deep) {
      enterDownTo(state, record, cause);
    } else {
      enter(record, cause);
    }
    current = record;
  }
  while (!states_[current].children.empty()) {
    current = states_[current].initial;
    enter(current, cause);
  }
}

std::vector<StateMachine::Timer>::iterator StateMachine::earliestTimer() {
  return std::min_element(timers_.begin(), timers_.end(), [](const Timer& a, const Timer& b) {
    return a.deadline_s != b.deadline_s ? a.deadline_s < b.deadline_s : a.sequence < b.sequence;
  });
}

void StateMachine::startTimer(std::string name, double deadline_s, StateId owner) {
  checkState(owner, "startTimer owner");
  if (name.empty()) throw std::logic_error("state machine: a timer needs a name");
  if (!std::isfinite(deadline_s)) throw std::logic_error("state machine: timer " + name + " deadline is not finite");
  if (!isActive(owner)) {
    throw std::logic_error("state machine: timer " + name + " owner " + pathOf(owner) + " is not active");
  }
  cancelTimer(name);
  timers_.push_back(Timer{std::move(name), deadline_s, owner, next_timer_sequence_++});
}

bool StateMachine::cancelTimer(std::string_view name) {
  return std::erase_if(timers_, [name](const Timer& timer) { return timer.name == name; }) > 0;
}

std::optional<double> StateMachine::timerDeadline(std::string_view name) const {
  for (const Timer& timer : timers_) {
    if (timer.name == name) return timer.deadline_s;
  }
  return std::nullopt;
}

std::vector<TimerInfo> StateMachine::pendingTimers() const {
  std::vector<Timer> sorted = timers_;
  std::sort(sorted.begin(), sorted.end(), [](const Timer& a, const Timer& b) {
    return a.deadline_s != b.deadline_s ? a.deadline_s < b.deadline_s : a.sequence < b.sequence;
  });
  std::vector<TimerInfo> result;
  for (const Timer& timer : sorted) result.push_back(TimerInfo{timer.name, timer.deadline_s, timer.owner});
  return result;
}

bool StateMachine::isActive(StateId state) const {
  return leaf_ != kNoState && state >= 0 && state < static_cast<StateId>(states_.size()) &&
         isAncestorOrSelf(state, leaf_);
}

std::string StateMachine::activePath() const { return leaf_ == kNoState ? std::string() : pathOf(leaf_); }

std::string StateMachine::pathOf(StateId state) const {
  checkState(state, "pathOf");
  std::string path = states_[state].name;
  for (StateId walk = states_[state].parent; walk != kNoState; walk = states_[walk].parent) {
    path.insert(0, states_[walk].name + "/");
  }
  return path;
}

const std::string& StateMachine::nameOf(StateId state) const {
  checkState(state, "nameOf");
  return states_[state].name;
}

StateId StateMachine::parentOf(StateId state) const {
  checkState(state, "parentOf");
  return states_[state].parent;
}

std::optional<StateId> StateMachine::findState(std::string_view path) const {
  std::size_t start = 0;
  StateId current = kNoState;
  while (start <= path.size()) {
    const std::size_t slash = path.find('/', start);
    const std::string_view part = path.substr(start, slash == std::string_view::npos ? path.npos : slash - start);
    if (current == kNoState) {
      if (part != states_[root()].name) return std::nullopt;
      current = root();
    } else {
      const auto& children = states_[current].children;
      const auto child = std::find_if(children.begin(), children.end(),
                                      [&](StateId candidate) { return states_[candidate].name == part; });
      if (child == children.end()) return std::nullopt;
      current = *child;
    }
    if (slash == std::string_view::npos) return current;
    start = slash + 1;
  }
  return std::nullopt;
}

std::optional<StateId> StateMachine::historyRecord(StateId composite) const {
  checkState(composite, "historyRecord");
  const StateId record = history_records_[composite];
  if (record == kNoState) return std::nullopt;
  return record;
}

}  // namespace bondline::behaviors
