#include "bondline/agents/planning/planning_status.hpp"

namespace bondline::planning {

const char* toString(PlanningStatus status) {
  switch (status) {
    case PlanningStatus::ok: return "ok";
    case PlanningStatus::infeasible: return "infeasible";
    case PlanningStatus::invalid_input: return "invalid input";
  }
  return "unknown";
}

}  // namespace bondline::planning
