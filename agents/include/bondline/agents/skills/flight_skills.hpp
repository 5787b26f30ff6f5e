#pragma once
// Skills that only fly: take off, go to, hover, land. Each moves on straight,
// rest-to-rest segments from where the vehicle is when the skill starts.
#include <optional>

#include "bondline/agents/flight/straight_segment.hpp"
#include "bondline/agents/skills/skill.hpp"
#include "bondline/agents/skills/skill_parameters.hpp"

namespace bondline::skills {

// Flies one segment to `target`, then holds there; succeeds once settled.
// Used for take-off (vertical) and go-to. `tracked`: the setpoint counts as a
// flown reference in tracking statistics (not during the take-off climb, whose
// error is the motors spinning up).
class SegmentSkill final : public Skill {
 public:
  SegmentSkill(const Vector3& target, std::optional<double> target_yaw, const flight::SegmentLimits& limits,
               const FlightSkillParameters& parameters, Vector3 joints, bool tracked = true);
  SkillTick update(const SkillInputs& inputs) override;

 private:
  Vector3 target_;
  std::optional<double> target_yaw_;
  flight::SegmentLimits limits_;
  FlightSkillParameters parameters_;
  Vector3 joints_;
  bool tracked_;
  std::optional<flight::StraightSegment> segment_;
  double start_s_ = 0.0;
};

// Holds a position for a duration (0: until replaced; it then never succeeds):
// the setpoint the vehicle was flying when it started, or where it stands.
class HoverSkill final : public Skill {
 public:
  HoverSkill(double duration_s, Vector3 joints);
  SkillTick update(const SkillInputs& inputs) override;

 private:
  Vector3 position_ = Vector3::Zero();
  double yaw_ = 0.0;
  double duration_s_;
  Vector3 joints_;
  std::optional<double> start_s_;
};

// Descends where it is and disarms once the vehicle has stopped sinking.
class LandSkill final : public Skill {
 public:
  LandSkill(const FlightSkillParameters& parameters, Vector3 joints);
  SkillTick update(const SkillInputs& inputs) override;

 private:
  FlightSkillParameters parameters_;
  Vector3 joints_;
  std::optional<double> reference_z_;
  Vector3 position_ = Vector3::Zero();
  double yaw_ = 0.0;
  double last_s_ = 0.0;
  double still_since_s_ = -1.0;
  bool landed_ = false;
};

}  // namespace bondline::skills
