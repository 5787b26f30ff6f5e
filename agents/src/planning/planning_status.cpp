#include "bondline/agents/planning/planning_status.hpp"

namespace bondline::planning {

const char* toString(PlanningCode code) {
  switch (code) {
    case PlanningCode::ok: return "ok";
    case PlanningCode::infeasible: return "infeasible";
    case PlanningCode::invalid_input: return "invalid input";
  }
  return "unknown";
}

}  // namespace bondline::planning
