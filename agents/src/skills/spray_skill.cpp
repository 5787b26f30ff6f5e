#include "bondline/agents/skills/spray_skill.hpp"

#include <algorithm>
#include <cmath>

namespace bondline::skills {
namespace {

constexpr double kSettleTime = 1.0;        // s still before the nozzle opens
constexpr double kMinimumStandoff = 0.3;   // m: closer than this the aim is not trusted
constexpr double kAimTolerance = 0.005;    // m of predicted miss left uncorrected
constexpr int kMaxAimCorrections = 3;

}  // namespace

SpraySkill::SpraySkill(const SprayerPayloadParameters& sprayer, double gravity, const Vector3& target,
                       const Vector3& normal, double duration_s, const FlightSkillParameters& flight)
    : sprayer_(sprayer), gravity_(gravity), target_(target), normal_(normal.normalized()), duration_s_(duration_s),
      flight_(flight) {}

Vector3 SpraySkill::predictedMiss(const control::VehicleEstimate& estimate) const {
  const Vector3 nozzle = estimate.pose.position + estimate.pose.orientation * sprayer_.nozzle_position;
  const Vector3 axis = (estimate.pose.orientation * sprayer_.nozzle_direction).normalized();
  const double approach = -axis.dot(normal_);
  if (approach < 1e-3) return Vector3::Zero();  // not facing the surface: nothing to predict
  const double distance = (nozzle - target_).dot(normal_) / approach;
  const double flight_time = distance / std::max(sprayer_.droplet_speed, 1e-3);
  const Vector3 hit = nozzle + distance * axis - Vector3(0.0, 0.0, 0.5 * gravity_ * flight_time * flight_time);
  const Vector3 miss = hit - target_;
  return miss - miss.dot(normal_) * normal_;  // in the surface
}

SkillTick SpraySkill::update(const SkillInputs& inputs) {
  const double now = inputs.time_s;
  SkillTick tick;
  tick.command.armed = true;
  tick.command.tracking = true;
  if (stage_ == Stage::aim && !segment_) {
    // Face the surface; keep the standoff the vehicle has, measured at the nozzle.
    const Vector3 inward = -normal_;
    aim_yaw_ = inward.head<2>().norm() > 1e-3 ? std::atan2(inward.y(), inward.x())
                                               : eulerFromQuaternion(inputs.estimate.pose.orientation).yaw;
    const Quaternion heading(Eigen::AngleAxisd(aim_yaw_, Vector3::UnitZ()));
    const Vector3 nozzle_now = inputs.estimate.pose.position + heading * sprayer_.nozzle_position;
    const double standoff = std::max(kMinimumStandoff, (nozzle_now - target_).dot(normal_));
    // Over the standoff the droplets fall g t^2 / 2, t = standoff / speed.
    const double flight_time = standoff / std::max(sprayer_.droplet_speed, 1e-3);
    const double fall = 0.5 * gravity_ * flight_time * flight_time;
    const Vector3 nozzle_aim = target_ + standoff * normal_ + Vector3(0.0, 0.0, fall);
    aim_position_ = nozzle_aim - heading * sprayer_.nozzle_position;
    segment_.emplace(inputs.estimate.pose.position, eulerFromQuaternion(inputs.estimate.pose.orientation).yaw,
                     aim_position_, aim_yaw_, flight::SegmentLimits{0.5, 0.5, 0.6, 0.6});
    stage_start_s_ = now;
  }
  const double elapsed = now - stage_start_s_;
  tick.command.setpoint.translation.position = aim_position_;
  tick.command.setpoint.yaw = aim_yaw_;
  switch (stage_) {
    case Stage::aim:
      if (elapsed < segment_->duration()) {
        const flight::SegmentSample sample = segment_->sample(elapsed);
        tick.command.setpoint.translation = {sample.position, sample.velocity, sample.acceleration};
        tick.command.setpoint.yaw = sample.yaw;
      } else {
        stage_ = Stage::settle;
        stage_start_s_ = now;
      }
      report(0.1);
      break;
    case Stage::settle: {
      const bool still = (inputs.estimate.pose.position - aim_position_).norm() < 0.5 * flight_.settle_radius &&
                         inputs.estimate.linear_velocity.norm() < 0.5 * flight_.settle_speed;
      if (still && elapsed >= kSettleTime) {
        // Hovering, the vehicle holds a small attitude of its own (its centre
        // of mass is not under the rotors' centre): where would the nozzle's
        // axis put the resin now? Shift the aim by the miss and settle again.
        const Vector3 miss = predictedMiss(inputs.estimate);
        if (miss.norm() > kAimTolerance && aim_corrections_ < kMaxAimCorrections) {
          aim_position_ -= miss;
          ++aim_corrections_;
          stage_start_s_ = now;
        } else {
          stage_ = Stage::spray;
          stage_start_s_ = now;
        }
      } else if (elapsed > flight_.settle_timeout_s) {
        fail(SkillFailure::not_settled, "did not settle at the spray position");
      }
      report(0.2, duration_s_);
      break;
    }
    case Stage::spray:
      tick.spray_on = elapsed < duration_s_;
      report(0.2 + 0.8 * std::min(1.0, elapsed / std::max(duration_s_, 1e-9)), std::max(0.0, duration_s_ - elapsed));
      if (elapsed >= duration_s_) {
        stage_ = Stage::done;
        succeed();
      }
      break;
    case Stage::done:
      break;
  }
  return tick;
}

}  // namespace bondline::skills
