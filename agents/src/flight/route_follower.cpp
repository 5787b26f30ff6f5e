#include "bondline/agents/flight/route_follower.hpp"

#include <algorithm>
#include <cmath>

namespace bondline::flight {
namespace {

constexpr double kHoldSettleTimeout = 5.0;      // s: a hold ends even if the vehicle has not settled
constexpr double kLandingStillSpeed = 0.1;      // m/s
constexpr double kLandingStillTime = 1.0;       // s without sinking before disarming
constexpr double kLandingMaxLead = 0.5;         // m the reference may run below the vehicle

}  // namespace

const char* toString(RoutePhase phase) {
  switch (phase) {
    case RoutePhase::waiting: return "waiting";
    case RoutePhase::takeoff: return "takeoff";
    case RoutePhase::cruise: return "cruise";
    case RoutePhase::hold: return "hold";
    case RoutePhase::landing: return "landing";
    case RoutePhase::landed: return "landed";
    case RoutePhase::finished: return "finished";
  }
  return "unknown";
}

RouteFollower::RouteFollower(const RouteParameters& route, const Vector3& start_body_position, double start_yaw,
                             double start_delay_s)
    : route_(route),
      start_position_(start_body_position),
      start_yaw_(start_yaw),
      start_delay_s_(start_delay_s),
      target_(start_body_position),
      target_yaw_(start_yaw) {
  cruise_limits_ = SegmentLimits{route.cruise_speed, route.cruise_acceleration, 0.6, 0.6};
  vertical_limits_ = SegmentLimits{route.vertical_speed, std::min(route.cruise_acceleration, 1.0), 0.6, 0.6};
}

void RouteFollower::startSegment(double time_s, const Vector3& target, double target_yaw,
                                 const SegmentLimits& limits) {
  segment_.emplace(target_, target_yaw_, target, target_yaw, limits);
  segment_start_s_ = time_s;
  target_ = target;
  target_yaw_ = target_yaw;
}

void RouteFollower::advanceAfterSegment(double time_s) {
  if (waypoint_index_ < route_.waypoints.size()) {
    const RouteWaypoint& waypoint = route_.waypoints[waypoint_index_];
    phase_ = RoutePhase::cruise;
    active_waypoint_ = waypoint_index_;
    SegmentLimits limits = cruise_limits_;
    if (waypoint.speed > 0.0) limits.speed = waypoint.speed;
    startSegment(time_s, waypoint.position, waypoint.yaw, limits);
    return;
  }
  active_waypoint_.reset();
  if (route_.land) {
    phase_ = RoutePhase::landing;
    landing_reference_z_ = target_.z();
    last_landing_update_s_ = time_s;
    still_since_s_ = -1.0;
  } else {
    phase_ = RoutePhase::finished;
  }
}

void RouteFollower::startAirborne(double time_s, const Vector3& position, double yaw) {
  target_ = position;
  target_yaw_ = yaw;
  hold_until_s_ = time_s;
  phase_ = RoutePhase::hold;
}

RouteCommand RouteFollower::update(double time_s, const control::VehicleEstimate& estimate) {
  RouteCommand command;
  command.setpoint.translation.position = target_;
  command.setpoint.yaw = target_yaw_;
  switch (phase_) {
    case RoutePhase::waiting:
      if (time_s >= start_delay_s_ && estimate.valid) {
        target_ = estimate.pose.position;
        phase_ = RoutePhase::takeoff;
        startSegment(time_s, start_position_ + Vector3(0.0, 0.0, route_.takeoff_altitude), target_yaw_,
                     vertical_limits_);
      } else {
        return command;  // disarmed on the ground
      }
      break;
    case RoutePhase::takeoff:
    case RoutePhase::cruise:
      if (time_s - segment_start_s_ >= segment_->duration()) {
        hold_until_s_ = time_s;
        if (phase_ == RoutePhase::cruise) {
          hold_until_s_ += route_.waypoints[waypoint_index_].hold_s;
          ++waypoint_index_;
        }
        phase_ = RoutePhase::hold;
      }
      break;
    case RoutePhase::hold: {
      const bool settled = (estimate.pose.position - target_).norm() < route_.settle_radius;
      if (time_s >= hold_until_s_ && (settled || time_s >= hold_until_s_ + kHoldSettleTimeout)) {
        advanceAfterSegment(time_s);
      }
      break;
    }
    case RoutePhase::landing: {
      const double dt = time_s - last_landing_update_s_;
      last_landing_update_s_ = time_s;
      landing_reference_z_ = std::max(landing_reference_z_ - route_.vertical_speed * dt,
                                      estimate.pose.position.z() - kLandingMaxLead);
      target_.z() = landing_reference_z_;
      const bool still = std::abs(estimate.linear_velocity.z()) < kLandingStillSpeed &&
                         landing_reference_z_ < estimate.pose.position.z() - 0.2;
      if (!still) {
        still_since_s_ = -1.0;
      } else if (still_since_s_ < 0.0) {
        still_since_s_ = time_s;
      } else if (time_s - still_since_s_ >= kLandingStillTime) {
        phase_ = RoutePhase::landed;
        return command;
      }
      command.setpoint.translation.position = target_;
      command.setpoint.translation.velocity = Vector3(0.0, 0.0, -route_.vertical_speed);
      command.armed = true;
      return command;
    }
    case RoutePhase::landed:
      return command;
    case RoutePhase::finished:
      command.armed = true;
      command.tracking = true;
      return command;
  }
  if (phase_ == RoutePhase::takeoff || phase_ == RoutePhase::cruise) {
    const SegmentSample sample = segment_->sample(time_s - segment_start_s_);
    command.setpoint.translation.position = sample.position;
    command.setpoint.translation.velocity = sample.velocity;
    command.setpoint.translation.acceleration = sample.acceleration;
    command.setpoint.yaw = sample.yaw;
  } else {
    command.setpoint.translation.position = target_;
    command.setpoint.yaw = target_yaw_;
  }
  command.armed = true;
  command.tracking = phase_ != RoutePhase::takeoff;
  if (active_waypoint_ && (phase_ == RoutePhase::cruise || phase_ == RoutePhase::hold)) {
    const RouteWaypoint& waypoint = route_.waypoints[*active_waypoint_];
    command.camera_on = waypoint.camera_on;
    // Sprays for hold_s from arrival, not through the settling that may follow.
    command.spray_on = waypoint.spray_on && phase_ == RoutePhase::hold && time_s < hold_until_s_;
  }
  return command;
}

}  // namespace bondline::flight
