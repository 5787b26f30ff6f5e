#pragma once
// The approach (paper section 5): from where the vehicle is to the standoff in
// front of the target, the end-effector on the surface normal at the optimal
// arm pose q*. Planned by TOPP-RA over x, y, z, roll, pitch, yaw, q1..q3,
// corrected by the model in the loop when a simulated copy is available, then
// flown sample by sample. Planning happens on the first update: it is a
// function of the state then, and the time it takes is simulation-free.
#include <optional>
#include <string>

#include "bondline/agents/planning/trajectory_sampler.hpp"
#include "bondline/agents/skills/skill.hpp"
#include "bondline/core/controller_parameters.hpp"
#include "bondline/core/skill_parameters.hpp"
#include "bondline/core/vehicle_simulation.hpp"

namespace bondline::skills {

struct ApproachReport {
  double duration_s = 0.0;
  bool corrected = false;
  double initial_rms_orientation_rad = 0.0;    // rehearsed end-effector errors, when corrected
  double corrected_rms_orientation_rad = 0.0;
  double initial_rms_position_m = 0.0;
  double corrected_rms_position_m = 0.0;
};

class ApproachSkill final : public Skill {
 public:
  // `copies` may be null: the plan is then flown as TOPP-RA made it.
  ApproachSkill(const VehicleParameters& vehicle, const ControllerParameters& controller, double gravity,
                const VehicleSimulationFactory* copies, const Vector3& target, const Vector3& normal,
                const SkillParameters& parameters);
  SkillTick update(const SkillInputs& inputs) override;
  const ApproachReport& approachReport() const { return report_; }

 private:
  bool plan(const SkillInputs& inputs);

  const VehicleParameters& vehicle_;
  const ControllerParameters& controller_;
  double gravity_;
  const VehicleSimulationFactory* copies_;
  Vector3 target_;
  Vector3 normal_;
  SkillParameters parameters_;
  std::optional<planning::SampledTrajectory> trajectory_;
  double start_s_ = 0.0;
  ApproachReport report_;
};

}  // namespace bondline::skills
