#pragma once
// What the planner does with each DoF of a waypoint (eq. 18):
// - planned: time-scaled by TOPP-RA within its velocity and acceleration limits;
// - carried: roll and pitch. The UAV is underactuated, its attitude follows from
//   the thrust it needs, so the paper leaves them out of the planning; they
//   ride along on the spline at the planned path parameter, unlimited, until
//   the model-in-the-loop step replaces them with what a simulated flight shows;
// - step: force references and beta, moved as steps at the final waypoint
//   (step_interpolation.hpp), also outside TOPP-RA.
#include <string>
#include <vector>

#include "bondline/agents/planning/toppra.hpp"

namespace bondline::planning {

enum class DofRole { planned, carried, step };

// By name: the names in step_names are steps (even roll or pitch), "roll" and
// "pitch" are carried, everything else is planned.
std::vector<DofRole> dofRoles(const std::vector<std::string>& names, const std::vector<std::string>& step_names);

// The limits TOPP-RA gets: as given for planned DoFs, +infinity (no limit) for the others.
ToppraLimits plannedLimits(const ToppraLimits& given, const std::vector<DofRole>& roles);

std::vector<int> dofsWithRole(const std::vector<DofRole>& roles, DofRole role);

}  // namespace bondline::planning
