#pragma once
// A scripted vehicle's task as skill goals: the route (take off, go to each
// waypoint, hover its hold_s with its camera or nozzle, land) or the contact
// task (take off, approach, contact, hold, detach keeping the sensor, fly
// home, land), with the recovery that brings it down after a failure.
#include "bondline/agents/skills/goal_sequence.hpp"
#include "bondline/scenario/scenario_parameters.hpp"

namespace bondline::runner {

skills::GoalSequence scriptedSequence(const VehicleSetup& setup);

}  // namespace bondline::runner
