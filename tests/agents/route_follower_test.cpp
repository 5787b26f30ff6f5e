// The route's payload flags: a spray_on waypoint opens the nozzle for its
// hold_s from arrival only; a camera_on waypoint streams on its segment and
// while holding there; a waypoint's speed limits its segment.
#include "bondline/agents/flight/route_follower.hpp"

#include <gtest/gtest.h>

namespace bondline::flight {
namespace {

struct FlagTimes {
  double first_spray_s = -1.0;
  double last_spray_s = -1.0;
  double first_camera_s = -1.0;
  double last_camera_s = -1.0;
  std::vector<std::optional<std::size_t>> waypoint_while_spraying;
  double max_speed_to_camera = 0.0;
};

// Flies the route with a vehicle that is always exactly on its setpoint.
FlagTimes fly(const RouteParameters& route, double duration_s) {
  RouteFollower follower(route, Vector3(0.0, 0.0, 0.1), 0.0, 0.0);
  control::VehicleEstimate estimate;
  estimate.valid = true;
  estimate.pose.position = Vector3(0.0, 0.0, 0.1);
  FlagTimes times;
  for (int step = 0; step <= static_cast<int>(duration_s * 100.0); ++step) {
    const double t = step * 0.01;
    const RouteCommand command = follower.update(t, estimate);
    estimate.pose.position = command.setpoint.translation.position;
    if (command.spray_on) {
      if (times.first_spray_s < 0.0) times.first_spray_s = t;
      times.last_spray_s = t;
      times.waypoint_while_spraying.push_back(follower.activeWaypoint());
    }
    if (command.camera_on) {
      if (times.first_camera_s < 0.0) times.first_camera_s = t;
      times.last_camera_s = t;
    }
    if (follower.activeWaypoint() == std::optional<std::size_t>(2) && follower.phase() == RoutePhase::cruise) {
      times.max_speed_to_camera = std::max(times.max_speed_to_camera, command.setpoint.translation.velocity.norm());
    }
  }
  return times;
}

RouteParameters sprayRoute() {
  RouteParameters route;
  route.takeoff_altitude = 2.0;
  route.waypoints = {RouteWaypoint{Vector3(2.0, 0.0, 2.1), 0.0, 1.0, 0.0, false, false},
                     RouteWaypoint{Vector3(2.0, 0.0, 2.1), 0.0, 2.0, 0.0, true, false},
                     RouteWaypoint{Vector3(2.0, 1.0, 2.1), 0.0, 0.5, 0.25, false, true},
                     RouteWaypoint{Vector3(0.0, 0.0, 2.1), 0.0, 0.0, 0.0, false, false}};
  return route;
}

TEST(RouteFollowerTest, GivenASprayWaypointThenTheNozzleIsOpenForItsHoldOnly) {
  const FlagTimes times = fly(sprayRoute(), 40.0);
  ASSERT_GT(times.first_spray_s, 0.0);
  EXPECT_NEAR(times.last_spray_s - times.first_spray_s, 2.0, 0.011);
  for (const auto& waypoint : times.waypoint_while_spraying) EXPECT_EQ(waypoint, std::optional<std::size_t>(1));
  EXPECT_LT(times.last_spray_s, times.first_camera_s) << "the camera waypoint comes after";
}

TEST(RouteFollowerTest, GivenACameraWaypointThenItStreamsOnItsSegmentAndHoldAtItsSpeed) {
  const FlagTimes times = fly(sprayRoute(), 40.0);
  ASSERT_GT(times.first_camera_s, 0.0);
  // 1 m at 0.25 m/s with 1 m/s^2 ramps: 4.25 s, then the 0.5 s hold.
  EXPECT_NEAR(times.last_camera_s - times.first_camera_s, 4.25 + 0.5, 0.05);
  EXPECT_NEAR(times.max_speed_to_camera, 0.25, 1e-9) << "the waypoint's speed, not the route's 1.5 m/s";
}

TEST(RouteFollowerTest, GivenNoFlagsThenNothingIsSwitchedOn) {
  RouteParameters route = sprayRoute();
  for (RouteWaypoint& waypoint : route.waypoints) waypoint.spray_on = waypoint.camera_on = false;
  const FlagTimes times = fly(route, 40.0);
  EXPECT_LT(times.first_spray_s, 0.0);
  EXPECT_LT(times.first_camera_s, 0.0);
}

}  // namespace
}  // namespace bondline::flight
