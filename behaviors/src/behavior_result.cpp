#include "bondline/behaviors/behavior_result.hpp"

namespace bondline::behaviors {

const char* toString(BehaviorCode code) {
  switch (code) {
    case BehaviorCode::ok: return "ok";
    case BehaviorCode::invalid_input: return "invalid input";
    case BehaviorCode::wrong_state: return "wrong state";
    case BehaviorCode::invalid_table: return "invalid table";
  }
  return "unknown";
}

}  // namespace bondline::behaviors
