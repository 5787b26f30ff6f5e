#include "bondline/agents/control/control_status.hpp"

namespace bondline::control {

const char* toString(ControlStatus status) {
  switch (status) {
    case ControlStatus::ok: return "ok";
    case ControlStatus::non_finite_input: return "non-finite input";
    case ControlStatus::non_positive_dt: return "non-positive dt";
  }
  return "unknown";
}

}  // namespace bondline::control
