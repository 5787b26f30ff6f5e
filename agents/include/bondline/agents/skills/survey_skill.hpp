#pragma once
// The manipulator's search for the resin (paper section 6, Figures 7-8): from
// its standoff it flies a pass along the surface, left of the hint, across to
// the right and back to the middle, facing the surface with the camera on.
// The agent's blob perception runs on every frame meanwhile and its detections
// go out as they come; the skill succeeds when the pass is flown, and keeps the
// camera on while it holds there, so the orchestrator can wait for a lock.
#include <optional>

#include "bondline/agents/flight/straight_segment.hpp"
#include "bondline/agents/skills/skill.hpp"
#include "bondline/agents/skills/skill_parameters.hpp"

namespace bondline::skills {

class SurveySkill final : public Skill {
 public:
  SurveySkill(const Vector3& hint, const Vector3& normal, const SurveySkillParameters& parameters, Vector3 joints);
  SkillTick update(const SkillInputs& inputs) override;

 private:
  void startLeg(double time_s, const Vector3& from, const Vector3& to);

  Vector3 hint_;
  Vector3 normal_;
  SurveySkillParameters parameters_;
  Vector3 joints_;
  std::vector<Vector3> legs_;  // the pass's corners, flown in order
  std::size_t leg_ = 0;
  double yaw_ = 0.0;
  std::optional<flight::StraightSegment> segment_;
  double leg_start_s_ = 0.0;
  double total_duration_s_ = 0.0;
  double elapsed_before_leg_s_ = 0.0;
};

}  // namespace bondline::skills
