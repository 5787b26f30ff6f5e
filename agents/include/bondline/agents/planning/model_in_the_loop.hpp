#pragma once
// Model-based correction of a planned trajectory (paper section 5.3, eq. 21).
//
// The plan from TOPP-RA (eq. 20) leaves roll and pitch out: the multirotor is
// underactuated, its attitude is whatever the thrust direction needs. Flying
// the plan on a simulated copy of the vehicle shows that attitude; with it,
// eq. (21) gives the end-effector's pose in the arm base frame,
//   T_L0^ee = (T_B^L0)^-1 (T_W^B)^-1 T_W^ee,
// where T_W^B is the planned position and yaw with the recorded roll and
// pitch, and T_W^ee the planned end-effector pose. The arm's inverse
// kinematics then gives joint references that keep the end-effector where
// the plan put it: the arm's null space absorbs the body's tilt. The arm is
// planar (body x-z), so it corrects pitch fully and roll not at all; where no
// exact solution exists the closest one is used (arm_kinematics.hpp).
//
// The rehearsal: the copy takes off from the ground below the plan's start,
// climbs to it, hovers until settled, then flies the plan sample by sample
// through the same control stack the agent runs, and keeps the final
// setpoint until roll and pitch have both stayed under a threshold for a
// hold time (reference: 0.1 rad for 2 s). The corrected plan is then flown
// on a fresh copy too, so the report compares measured end-effector errors
// of both flights, not predictions.
//
// The correction itself reads only the attitude at the plan's samples: the
// settling after the plan's end and the flight of the final corrected plan
// are measurements for a report. A caller that reports neither (the approach
// skill) turns them off and gets the same corrected plan to the last bit for
// less than half the simulated seconds.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bondline/agents/planning/planning_status.hpp"
#include "bondline/agents/planning/trajectory_sampler.hpp"
#include "bondline/agents/control/controller_parameters.hpp"
#include "bondline/core/vehicle_simulation.hpp"

namespace bondline::planning {

struct RehearsalOptions {
  double attitude_settle_rad = 0.1;  // roll and pitch both below this ...
  double settle_hold_s = 2.0;        // ... for this long ends the rehearsal
  double max_settle_s = 30.0;        // after the plan: give up settling after this
  double climb_speed = 1.0;          // m/s from the ground to the plan's start
  double start_hold_s = 2.0;         // s hovering at the start before the plan
  double start_tolerance_m = 0.02;   // the hover counts as settled inside this
  double max_start_s = 60.0;         // give up reaching the start after this
  int passes = 1;                    // rehearse-and-correct rounds (the paper: one)
  bool measure_settling = true;      // false: a rehearsal ends at the plan's last sample (settled stays false)
  bool fly_corrected_plan = true;    // false: the final corrected plan is not flown (no corrected_flight)
};

// Where the DoFs of eq. (18) sit in a trajectory's columns, from their names:
// x y z roll pitch yaw q1 q2 q3 (other columns are carried through untouched).
struct ManipulatorDofColumns {
  int x = -1, y = -1, z = -1, roll = -1, pitch = -1, yaw = -1, q1 = -1, q2 = -1, q3 = -1;
};
Result<ManipulatorDofColumns, PlanningCode> manipulatorDofColumns(const std::vector<std::string>& names);

// Measured in a rehearsal: the true end-effector against the planned one.
struct EndEffectorError {
  double rms_position_m = 0.0;
  double max_position_m = 0.0;
  double rms_orientation_rad = 0.0;  // angle between the true and the planned tool axes
  double max_orientation_rad = 0.0;
};

struct RehearsalTrace {
  std::vector<double> time;  // s since the plan started, one per trajectory sample
  std::vector<double> roll;  // rad, true
  std::vector<double> pitch;
  std::vector<double> end_effector_position_error;  // m
  std::vector<double> end_effector_orientation_error;  // rad
  EndEffectorError error;
  double max_joint_tracking_error_rad = 0.0;  // true joints against the previous sample's references
  double settle_time_s = 0.0;  // after the plan's end, until the attitude settled
  bool settled = false;
};

struct ModelCorrection {
  SampledTrajectory corrected;      // q1..q3 replaced (positions, velocities, accelerations), roll/pitch recorded
  RehearsalTrace initial_flight;    // the plan as TOPP-RA made it
  std::optional<RehearsalTrace> corrected_flight;  // the corrected plan, on a fresh copy (fly_corrected_plan)
  int closest_solutions = 0;        // samples where no exact inverse kinematics existed (last pass)
};

class ModelInTheLoopCorrector {
 public:
  ModelInTheLoopCorrector(const VehicleParameters& vehicle, const ControllerParameters& controller, double gravity,
                          const VehicleSimulationFactory& copies, RehearsalOptions options = {});

  // Flies `plan` on a copy and records what happened (no correction).
  Result<RehearsalTrace, PlanningCode> rehearse(const SampledTrajectory& plan, const ManipulatorDofColumns& columns) const;
  // Rehearses, corrects by eq. (21), and rehearses the corrected plan.
  Result<ModelCorrection, PlanningCode> correct(const SampledTrajectory& plan, const ManipulatorDofColumns& columns) const;

 private:
  // Flies `plan`, measuring the end-effector against the one `intent` plans.
  Result<RehearsalTrace, PlanningCode> fly(const SampledTrajectory& plan, const SampledTrajectory& intent,
                                           const ManipulatorDofColumns& columns) const;

  // Eq. (21) at every sample with the attitude `flown` recorded.
  SampledTrajectory correctedFor(const SampledTrajectory& plan, const RehearsalTrace& flown,
                                 const ManipulatorDofColumns& columns, int& closest_solutions) const;

  VehicleParameters vehicle_;
  ControllerParameters controller_;
  double gravity_;
  const VehicleSimulationFactory& copies_;
  RehearsalOptions options_;
};

}  // namespace bondline::planning
