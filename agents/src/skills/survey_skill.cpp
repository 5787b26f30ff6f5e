#include "bondline/agents/skills/survey_skill.hpp"

#include <algorithm>
#include <cmath>

namespace bondline::skills {

SurveySkill::SurveySkill(const Vector3& hint, const Vector3& normal, const SurveySkillParameters& parameters,
                         Vector3 joints)
    : hint_(hint), normal_(normal.normalized()), parameters_(parameters), joints_(joints) {}

void SurveySkill::startLeg(double time_s, const Vector3& from, const Vector3& to) {
  segment_.emplace(from, yaw_, to, yaw_, flight::SegmentLimits{parameters_.speed, parameters_.acceleration, 0.6, 0.6});
  leg_start_s_ = time_s;
}

SkillTick SurveySkill::update(const SkillInputs& inputs) {
  const double now = inputs.time_s;
  if (legs_.empty()) {
    // Face the surface; slide along its horizontal tangent (for a surface seen
    // from below, along the body's left).
    const Vector3 inward = -normal_;
    yaw_ = inward.head<2>().norm() > 1e-3 ? std::atan2(inward.y(), inward.x())
                                           : eulerFromQuaternion(inputs.estimate.pose.orientation).yaw;
    Vector3 along = normal_.cross(Vector3::UnitZ());
    if (along.norm() < 1e-3) along = Vector3(-std::sin(yaw_), std::cos(yaw_), 0.0);
    along.normalize();
    const Vector3 here = inputs.estimate.pose.position;
    const double standoff =
        std::clamp((here - hint_).dot(normal_), parameters_.min_standoff_m, parameters_.max_standoff_m);
    // The pass runs through the point in front of the hint at this standoff,
    // at the vehicle's own height offset from it.
    const Vector3 in_plane = here - hint_ - (here - hint_).dot(normal_) * normal_;
    const Vector3 centre = hint_ + standoff * normal_ + (in_plane - in_plane.dot(along) * along);
    legs_ = {here, centre - parameters_.half_width_m * along, centre + parameters_.half_width_m * along, centre};
    for (std::size_t i = 1; i < legs_.size(); ++i) {
      total_duration_s_ += flight::StraightSegment(legs_[i - 1], yaw_, legs_[i], yaw_,
                                                   flight::SegmentLimits{parameters_.speed, parameters_.acceleration,
                                                                         0.6, 0.6})
                               .duration();
    }
    leg_ = 1;
    startLeg(now, legs_[0], legs_[1]);
  }
  SkillTick tick;
  tick.camera_enabled = true;
  tick.command.armed = true;
  tick.command.tracking = true;
  tick.command.joints = joints_;
  tick.command.setpoint.yaw = yaw_;
  tick.command.setpoint.translation.position = legs_.back();
  if (phase() != SkillPhase::running) return tick;
  double elapsed = now - leg_start_s_;
  if (elapsed >= segment_->duration()) {
    elapsed_before_leg_s_ += segment_->duration();
    if (leg_ + 1 >= legs_.size()) {
      succeed();
      return tick;
    }
    startLeg(now, legs_[leg_], legs_[leg_ + 1]);
    ++leg_;
    elapsed = 0.0;
  }
  const flight::SegmentSample sample = segment_->sample(elapsed);
  tick.command.setpoint.translation = {sample.position, sample.velocity, sample.acceleration};
  const double done = elapsed_before_leg_s_ + elapsed;
  report(total_duration_s_ > 0.0 ? std::min(0.99, done / total_duration_s_) : 0.99,
         std::max(0.0, total_duration_s_ - done));
  return tick;
}

}  // namespace bondline::skills
