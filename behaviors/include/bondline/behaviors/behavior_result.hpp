#pragma once
// What the behaviors layer answers when a call cannot be carried out
// (core/result.hpp holds the shape). Inputs from outside (times, snapshots,
// mission specs, operator commands) are checked and answered with a message
// that says what was wrong; programming errors while building a state table
// throw std::logic_error, because no caller could recover from them.
#include "bondline/core/result.hpp"

namespace bondline::behaviors {

enum class BehaviorCode {
  ok,
  invalid_input,  // a time, mission spec or snapshot that is not valid
  wrong_state,    // the call does not fit the state: started twice, advanced before start, a refused command
  invalid_table,  // the state table cannot run: a history target without history, a timer re-arming forever
};

}  // namespace bondline::behaviors
