#include "bondline/agents/control/control_status.hpp"

namespace bondline::control {

const char* toString(ControlCode code) {
  switch (code) {
    case ControlCode::ok: return "ok";
    case ControlCode::non_finite_input: return "non-finite input";
    case ControlCode::non_positive_dt: return "non-positive dt";
  }
  return "unknown";
}

}  // namespace bondline::control
