#include "bondline/agents/skills/flight_skills.hpp"

#include <algorithm>
#include <cmath>

namespace bondline::skills {
namespace {

constexpr double kLandingMaxLead = 0.3;     // m the descent reference may run below the vehicle
constexpr double kLandingStillSpeed = 0.05; // m/s
constexpr double kLandingStillTime = 1.0;   // s

flight::FlightCommand holdCommand(const Vector3& position, double yaw, const Vector3& joints) {
  flight::FlightCommand command;
  command.setpoint.translation.position = position;
  command.setpoint.yaw = yaw;
  command.armed = true;
  command.tracking = true;
  command.joints = joints;
  return command;
}

}  // namespace

SegmentSkill::SegmentSkill(const Vector3& target, std::optional<double> target_yaw,
                           const flight::SegmentLimits& limits, const FlightSkillParameters& parameters,
                           Vector3 joints, bool tracked)
    : target_(target), target_yaw_(target_yaw), limits_(limits), parameters_(parameters), joints_(joints),
      tracked_(tracked) {}

SkillTick SegmentSkill::update(const SkillInputs& inputs) {
  if (!segment_) {
    // In the air the segment leaves from the reference being flown: the
    // estimate would put the tracking error (and its noise) into the reference.
    const Vector3 start = inputs.flown ? inputs.flown->translation.position : inputs.estimate.pose.position;
    const double yaw = inputs.flown ? inputs.flown->yaw : eulerFromQuaternion(inputs.estimate.pose.orientation).yaw;
    if (!target_yaw_) target_yaw_ = yaw;
    segment_.emplace(start, yaw, target_, *target_yaw_, limits_);
    start_s_ = inputs.time_s;
  }
  const double elapsed = inputs.time_s - start_s_;
  SkillTick tick;
  tick.command = holdCommand(target_, *target_yaw_, joints_);
  tick.command.tracking = tracked_;
  if (elapsed < segment_->duration()) {
    const flight::SegmentSample sample = segment_->sample(elapsed);
    tick.command.setpoint.translation = {sample.position, sample.velocity, sample.acceleration};
    tick.command.setpoint.yaw = sample.yaw;
    report(segment_->duration() > 0.0 ? 0.95 * elapsed / segment_->duration() : 0.95,
           segment_->duration() - elapsed);
    return tick;
  }
  const bool settled = (inputs.estimate.pose.position - target_).norm() < parameters_.settle_radius &&
                       inputs.estimate.linear_velocity.norm() < parameters_.settle_speed;
  if (settled) {
    succeed();
  } else if (elapsed > segment_->duration() + parameters_.settle_timeout_s) {
    fail(SkillFailure::not_settled, "did not settle within " + std::to_string(parameters_.settle_radius) + " m of the target");
  }
  return tick;
}

HoverSkill::HoverSkill(double duration_s, Vector3 joints) : duration_s_(duration_s), joints_(joints) {}

SkillTick HoverSkill::update(const SkillInputs& inputs) {
  if (!start_s_) {
    start_s_ = inputs.time_s;
    position_ = inputs.flown ? inputs.flown->translation.position : inputs.estimate.pose.position;
    yaw_ = inputs.flown ? inputs.flown->yaw : eulerFromQuaternion(inputs.estimate.pose.orientation).yaw;
  }
  const double elapsed = inputs.time_s - *start_s_;
  if (duration_s_ > 0.0) {
    report(std::min(1.0, elapsed / duration_s_), std::max(0.0, duration_s_ - elapsed));
    if (elapsed >= duration_s_) succeed();
  }
  SkillTick tick;
  tick.command = holdCommand(position_, yaw_, joints_);
  return tick;
}

LandSkill::LandSkill(const FlightSkillParameters& parameters, Vector3 joints)
    : parameters_(parameters), joints_(joints) {}

SkillTick LandSkill::update(const SkillInputs& inputs) {
  const control::VehicleEstimate& estimate = inputs.estimate;
  SkillTick tick;
  tick.command.joints = joints_;
  if (landed_) return tick;  // disarmed on the ground
  if (!reference_z_) {
    reference_z_ = estimate.pose.position.z();
    position_ = estimate.pose.position;
    yaw_ = eulerFromQuaternion(estimate.pose.orientation).yaw;
    last_s_ = inputs.time_s;
  }
  const double dt = inputs.time_s - last_s_;
  last_s_ = inputs.time_s;
  // The reference descends at the vertical speed but never runs far below the
  // vehicle: on the ground it stops leading, and the vehicle counts as landed
  // once it has stopped sinking.
  reference_z_ = std::max(*reference_z_ - parameters_.vertical_speed * dt, estimate.pose.position.z() - kLandingMaxLead);
  const bool still = std::abs(estimate.linear_velocity.z()) < kLandingStillSpeed &&
                     *reference_z_ < estimate.pose.position.z() - 0.2;
  if (!still) {
    still_since_s_ = -1.0;
  } else if (still_since_s_ < 0.0) {
    still_since_s_ = inputs.time_s;
  } else if (inputs.time_s - still_since_s_ >= kLandingStillTime) {
    landed_ = true;
    succeed();
    return tick;
  }
  tick.command = holdCommand(Vector3(position_.x(), position_.y(), *reference_z_), yaw_, joints_);
  tick.command.setpoint.translation.velocity = Vector3(0.0, 0.0, -parameters_.vertical_speed);
  tick.command.tracking = false;
  return tick;
}

}  // namespace bondline::skills
