#include "scripted_goals.hpp"

#include <algorithm>

namespace bondline::runner {
namespace {

skills::ScriptedGoal goal(SkillKind kind) {
  skills::ScriptedGoal scripted;
  scripted.goal.kind = kind;
  return scripted;
}

// Straight up from the pad to `altitude_above_start` above it, once the start delay has passed.
skills::ScriptedGoal takeOff(const VehicleSetup& setup, double altitude_above_start) {
  skills::ScriptedGoal take_off = goal(SkillKind::take_off);
  const double pad_z = setup.start_position.z() + setup.vehicle.airframe.landing_gear_height;
  take_off.goal.target = Vector3(setup.start_position.x(), setup.start_position.y(), pad_z + altitude_above_start);
  take_off.not_before_s = setup.start_delay_s;
  return take_off;
}

skills::ScriptedGoal goTo(const Vector3& position, double yaw, double speed, bool camera_on) {
  skills::ScriptedGoal go_to = goal(SkillKind::go_to);
  go_to.goal.target = position;
  go_to.goal.yaw = yaw;
  go_to.goal.speed = speed;
  go_to.goal.camera_on = camera_on;
  return go_to;
}

std::vector<skills::ScriptedGoal> routeGoals(const VehicleSetup& setup) {
  const RouteParameters& route = setup.route;
  std::vector<skills::ScriptedGoal> goals{takeOff(setup, route.takeoff_altitude)};
  for (const RouteWaypoint& waypoint : route.waypoints) {
    goals.push_back(goTo(waypoint.position, waypoint.yaw, waypoint.speed > 0.0 ? waypoint.speed : route.cruise_speed,
                         waypoint.camera_on));
    if (waypoint.hold_s > 0.0) {
      skills::ScriptedGoal hover = goal(SkillKind::hover);
      hover.goal.duration_s = waypoint.hold_s;
      hover.goal.camera_on = waypoint.camera_on;
      hover.goal.spray_on = waypoint.spray_on;
      goals.push_back(hover);
    }
  }
  if (route.land) goals.push_back(goal(SkillKind::land));
  return goals;
}

std::vector<skills::ScriptedGoal> contactGoals(const VehicleSetup& setup, const ContactTaskParameters& task) {
  std::vector<skills::ScriptedGoal> goals{takeOff(setup, setup.route.takeoff_altitude)};
  skills::ScriptedGoal approach = goal(SkillKind::approach);
  approach.goal.target = task.target;
  approach.goal.normal = task.normal;
  goals.push_back(approach);
  skills::ScriptedGoal contact = approach;
  contact.goal.kind = SkillKind::contact;
  contact.goal.force_n = task.force_n;
  goals.push_back(contact);
  skills::ScriptedGoal hold = goal(SkillKind::hold);
  hold.goal.force_n = task.force_n;
  hold.goal.duration_s = task.hold_s;
  goals.push_back(hold);
  // A pressing test: the sensor stays on the rod.
  skills::ScriptedGoal detach = goal(SkillKind::detach);
  detach.goal.keep_payload = true;
  goals.push_back(detach);
  return goals;
}

// Home: above the pad, at least as high as the target (clear of the ground
// on the way back from under a deck), then down.
std::vector<skills::ScriptedGoal> homeAndLand(const VehicleSetup& setup, double altitude) {
  const double pad_z = setup.start_position.z() + setup.vehicle.airframe.landing_gear_height;
  const Vector3 home(setup.start_position.x(), setup.start_position.y(), std::max(altitude, pad_z + 1.0));
  return {goTo(home, setup.start_yaw, setup.route.cruise_speed, false), goal(SkillKind::land)};
}

}  // namespace

skills::GoalSequence scriptedSequence(const VehicleSetup& setup) {
  if (setup.contact && setup.vehicle.arm) {
    std::vector<skills::ScriptedGoal> goals = contactGoals(setup, *setup.contact);
    const double home_altitude =
        std::max(setup.contact->target.z(), setup.start_position.z() + setup.route.takeoff_altitude);
    std::vector<skills::ScriptedGoal> home = homeAndLand(setup, home_altitude);
    goals.insert(goals.end(), home.begin(), home.end());
    return skills::GoalSequence(std::move(goals), std::move(home));
  }
  return skills::GoalSequence(routeGoals(setup), {goal(SkillKind::land)});
}

}  // namespace bondline::runner
