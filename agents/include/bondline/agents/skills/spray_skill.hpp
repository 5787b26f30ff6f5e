#pragma once
// The sprayer's part: aim the nozzle at the target from where the vehicle
// stands off the surface, settle, open the nozzle for the duration, close it
// and hold. The aim corrects for the droplets' fall over the standoff (they
// leave at the nozzle's exit speed and fly ballistically, see sim/spray_nozzle).
#include <optional>

#include "bondline/agents/flight/straight_segment.hpp"
#include "bondline/agents/skills/skill.hpp"
#include "bondline/agents/skills/skill_parameters.hpp"
#include "bondline/core/vehicle_parameters.hpp"

namespace bondline::skills {

class SpraySkill final : public Skill {
 public:
  SpraySkill(const SprayerPayloadParameters& sprayer, double gravity, const Vector3& target, const Vector3& normal,
             double duration_s, const FlightSkillParameters& flight);
  SkillTick update(const SkillInputs& inputs) override;

 private:
  enum class Stage { aim, settle, spray, done };
  // Where the resin would land now, minus the target, within the surface.
  Vector3 predictedMiss(const control::VehicleEstimate& estimate) const;
  SprayerPayloadParameters sprayer_;
  double gravity_;
  Vector3 target_;
  Vector3 normal_;
  double duration_s_;
  FlightSkillParameters flight_;
  Stage stage_ = Stage::aim;
  std::optional<flight::StraightSegment> segment_;
  Vector3 aim_position_ = Vector3::Zero();
  double aim_yaw_ = 0.0;
  double stage_start_s_ = 0.0;
  int aim_corrections_ = 0;
};

}  // namespace bondline::skills
