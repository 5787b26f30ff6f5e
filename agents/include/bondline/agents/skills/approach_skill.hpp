#pragma once
// The approach (paper section 5): from where the vehicle is to the standoff in
// front of the target, the end-effector on the surface normal at the optimal
// arm pose q*. Planned by TOPP-RA over x, y, z, roll, pitch, yaw, q1..q3,
// corrected by the model in the loop when a simulated copy is available, then
// flown sample by sample. The plan is a function of the state at the first
// update; it is computed off the control tick by the agent's ComputeWorker,
// and until the worker says it may be used the vehicle holds where it was.
#include <memory>
#include <optional>
#include <string>

#include "bondline/agents/compute_worker.hpp"
#include "bondline/agents/planning/trajectory_sampler.hpp"
#include "bondline/agents/skills/skill.hpp"
#include "bondline/core/arm_kinematics.hpp"
#include "bondline/agents/control/controller_parameters.hpp"
#include "bondline/agents/skills/skill_parameters.hpp"
#include "bondline/core/vehicle_simulation.hpp"

namespace bondline::skills {

struct ApproachReport {
  double duration_s = 0.0;
  bool corrected = false;
  // The rehearsed end-effector errors of the plan as TOPP-RA made it, when
  // corrected (the corrected plan is not rehearsed again: `bondline plan
  // --model-correct` measures it).
  double initial_rms_orientation_rad = 0.0;
  double initial_rms_position_m = 0.0;
};

// Everything the plan needs, copied: the job may outlive the skill.
struct ApproachProblem {
  VehicleParameters vehicle;
  std::shared_ptr<const ArmKinematics> kinematics;  // the agent's (its q* cache outlives the job)
  ControllerParameters controller;
  double gravity = 9.81;
  const VehicleSimulationFactory* copies = nullptr;  // null: no model-in-the-loop correction
  SkillParameters parameters;
  Vector3 target = Vector3::Zero();
  Vector3 normal = -Vector3::UnitX();
  Pose start_pose;
  Vector3 start_joints = Vector3::Zero();
};

struct ApproachPlan {
  std::optional<planning::SampledTrajectory> trajectory;  // none: the plan failed
  std::string failure;                                    // why, when it failed
  ApproachReport report;
};

// The plan itself (a pure function of the problem).
ApproachPlan planApproach(const ApproachProblem& problem);

class ApproachSkill final : public Skill {
 public:
  // `copies` may be null: the plan is then flown as TOPP-RA made it. The
  // vehicle and controller parameters, the factory and the worker must
  // outlive the skill.
  ApproachSkill(const VehicleParameters& vehicle, std::shared_ptr<const ArmKinematics> kinematics,
                const ControllerParameters& controller, double gravity, const VehicleSimulationFactory* copies,
                const Vector3& target, const Vector3& normal, const SkillParameters& parameters,
                ComputeWorker& worker);
  SkillTick update(const SkillInputs& inputs) override;
  bool usesForceSensor() const override { return true; }
  const ApproachReport& approachReport() const { return report_; }
  // The plan has been taken from the worker (or failed).
  bool planned() const { return trajectory_.has_value() || phase() == SkillPhase::failed; }

 private:
  SkillTick holdWhilePlanning() const;

  const VehicleParameters& vehicle_;
  std::shared_ptr<const ArmKinematics> kinematics_;
  const ControllerParameters& controller_;
  double gravity_;
  const VehicleSimulationFactory* copies_;
  Vector3 target_;
  Vector3 normal_;
  SkillParameters parameters_;
  ComputeWorker& worker_;
  ComputeTicket ticket_;
  std::shared_ptr<ApproachPlan> result_;  // written by the job, read once the worker says it is ready
  Pose hold_pose_;                        // where the vehicle waits for the plan
  Vector3 hold_joints_ = Vector3::Zero();
  std::optional<planning::SampledTrajectory> trajectory_;
  double start_s_ = 0.0;
  ApproachReport report_;
};

}  // namespace bondline::skills
