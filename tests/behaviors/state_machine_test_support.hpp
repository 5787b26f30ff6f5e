#pragma once
// A small table used by the engine tests, with every entry and exit logged:
//
//   top
//   ├─ a            (deep history unless told otherwise)
//   │  ├─ a1
//   │  │  ├─ a11
//   │  │  └─ a12
//   │  └─ a2
//   ├─ b
//   │  ├─ b1
//   │  └─ b2
//   └─ c
#include <string>
#include <vector>

#include "bondline/behaviors/state_machine.hpp"

namespace bondline::behaviors::testing {

struct LoggedTable {
  StateMachine machine{"top"};
  std::vector<std::string> log;
  StateId a, a1, a11, a12, a2, b, b1, b2, c;

  explicit LoggedTable(HistoryKind a_history = HistoryKind::deep) {
    a = machine.addState("a", machine.root());
    a1 = machine.addState("a1", a);
    a11 = machine.addState("a11", a1);
    a12 = machine.addState("a12", a1);
    a2 = machine.addState("a2", a);
    b = machine.addState("b", machine.root());
    b1 = machine.addState("b1", b);
    b2 = machine.addState("b2", b);
    c = machine.addState("c", machine.root());
    machine.setHistory(a, a_history);
    for (StateId state = 0; state < static_cast<StateId>(machine.stateCount()); ++state) {
      const std::string name = machine.nameOf(state);
      machine.onEntry(state, [this, name](const Event&) { log.push_back("enter " + name); });
      machine.onExit(state, [this, name](const Event&) { log.push_back("exit " + name); });
    }
  }

  // An action that logs its own name, for ordering assertions.
  TransitionAction logAction(std::string text) {
    return [this, text](const Event&) { log.push_back(text); };
  }
  std::vector<std::string> takeLog() {
    std::vector<std::string> taken;
    taken.swap(log);
    return taken;
  }
};

}  // namespace bondline::behaviors::testing
