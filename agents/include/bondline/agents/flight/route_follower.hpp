#pragma once
// Flies a route: wait, take off vertically, visit each waypoint on a straight
// segment, hold, then land and disarm once the vehicle stops sinking. Produces
// the setpoint for the control stack at every call; time is an argument.
// Waypoints are positions of the body origin.
#include <optional>
#include <vector>

#include "bondline/agents/control/flight_control_stack.hpp"
#include "bondline/agents/flight/straight_segment.hpp"
#include "bondline/core/scenario_parameters.hpp"

namespace bondline::flight {

enum class RoutePhase { waiting, takeoff, cruise, hold, landing, landed, finished };
const char* toString(RoutePhase phase);

struct RouteCommand {
  control::FlightSetpoint setpoint;
  bool armed = false;
  bool tracking = false;  // the setpoint is a flown reference (for tracking statistics)
  std::optional<Vector3> joints;  // arm joint setpoint, when the task moves the arm
  // While pressing: the inward normal, along which the position loop's integral
  // holds (there a position error is the force, not a disturbance). Zero otherwise.
  Vector3 contact_normal = Vector3::Zero();
  bool spray_on = false;   // open the nozzle (a spray_on waypoint's hold)
  bool camera_on = false;  // stream the camera (a camera_on waypoint's segment and hold)
};

class RouteFollower {
 public:
  RouteFollower(const RouteParameters& route, const Vector3& start_body_position, double start_yaw,
                double start_delay_s);
  RouteCommand update(double time_s, const control::VehicleEstimate& estimate);
  // Begins in the air at `position` (no take-off): holds there, then flies the waypoints.
  void startAirborne(double time_s, const Vector3& position, double yaw);
  RoutePhase phase() const { return phase_; }
  bool finished() const { return phase_ == RoutePhase::finished || phase_ == RoutePhase::landed; }
  std::size_t waypointIndex() const { return waypoint_index_; }
  // The waypoint being flown to or held at; none during take-off and landing.
  std::optional<std::size_t> activeWaypoint() const { return active_waypoint_; }

 private:
  void startSegment(double time_s, const Vector3& target, double target_yaw, const SegmentLimits& limits);
  void advanceAfterSegment(double time_s);

  RouteParameters route_;
  Vector3 start_position_;
  double start_yaw_;
  double start_delay_s_;
  SegmentLimits cruise_limits_;
  SegmentLimits vertical_limits_;
  RoutePhase phase_ = RoutePhase::waiting;
  std::optional<StraightSegment> segment_;
  double segment_start_s_ = 0.0;
  double hold_until_s_ = 0.0;
  std::size_t waypoint_index_ = 0;
  std::optional<std::size_t> active_waypoint_;
  Vector3 target_ = Vector3::Zero();
  double target_yaw_ = 0.0;
  double landing_reference_z_ = 0.0;
  double last_landing_update_s_ = 0.0;
  double still_since_s_ = -1.0;
};

}  // namespace bondline::flight
