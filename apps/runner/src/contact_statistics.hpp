#pragma once
// Measures a contact task from the simulation's truth, step by step: the force
// the tool really presses with, how it settled, whether contact held, how the
// tool sat on the surface. Independent of what the agent believes.
#include <optional>
#include <vector>

#include "bondline/agents/skills/skill_agent.hpp"
#include "bondline/runner/moving_mean_statistics.hpp"
#include "bondline/scenario/scenario_parameters.hpp"
#include "bondline/runner/scenario_run.hpp"
#include "bondline/sim/simulated_vehicle.hpp"

namespace bondline::runner {

class ContactStatistics {
 public:
  ContactStatistics(const VehicleSetup& setup, const WorldParameters& world);
  // After every world step: the truth, and what the agent's contact skills are doing.
  void observe(double time_s, const sim::VehicleTruth& truth, const skills::SkillAgent& agent);
  // `failure`: why the task failed, empty when it did not.
  ContactReport finish(const skills::SkillAgent& agent, const std::string& failure) const;

 private:
  double pressedDepth(const Pose& face) const;

  // For the settling and the overshoot (which average ten of them).
  struct Sample {
    double time_s;
    double force_n;  // pressing force along the inward normal, averaged over 10 ms
  };

  ContactTaskParameters task_;
  const WorldParameters& world_;
  double tool_weight_n_;
  Vector3 inward_;
  std::vector<Sample> samples_;           // from the first touch to the retract
  std::optional<double> first_touch_s_;
  std::optional<double> hold_start_s_;    // contact detected by the agent
  std::optional<double> hold_end_s_;      // retract began
  double window_sum_ = 0.0;
  int window_count_ = 0;
  bool touching_ = true;
  double lost_since_s_ = -1.0;
  int contact_lost_count_ = 0;
  bool counted_loss_ = false;
  double min_orientation_dot_ = 1.0;
  Vector3 face_sum_ = Vector3::Zero();
  int face_count_ = 0;
  int touched_element_ = -1;
  double hold_kappa_ = 0.0;       // m/N along the normal, last value while pressing
  // The last seconds of the hold, for the surface's effective stiffness (truth):
  // pressing force over the face's depth below the undeformed surface.
  double end_force_sum_ = 0.0;
  double end_depth_sum_ = 0.0;
  double face_half_width_y_ = 0.0;     // m, of the sensor's glued face along the tool's y
  double face_half_width_z_ = 0.0;     // m, and along its z
  std::optional<Vector3> surface_point_;  // on the touched face, undeformed
  int end_count_ = 0;
  std::optional<Vector3> body_at_contact_;
  std::optional<Vector3> joints_before_touch_;
  MovingMeanStatistics hold_force_;  // the hold's force: mean, std, range
  double body_travel_sum_ = 0.0;
  double joint_travel_sum_ = 0.0;
};

}  // namespace bondline::runner
