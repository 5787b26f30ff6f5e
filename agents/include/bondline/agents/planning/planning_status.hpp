#pragma once
// What a planner can fail with (core/result.hpp holds the shape). A planning
// failure carries a message: the caller is usually a person with a CSV file,
// and "invalid input" alone does not say which number.
#include "bondline/core/result.hpp"

namespace bondline::planning {

enum class PlanningCode { ok, infeasible, invalid_input };

}  // namespace bondline::planning
