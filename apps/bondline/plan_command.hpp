#pragma once
// `bondline plan`: the time parametrisation of issue 4 on CSV files.
//
// waypoints: a header row of DoF names, then one row per waypoint (>= 2).
// limits: the same header, then exactly two rows: velocity limits, then
// acceleration limits, all > 0. DoFs named roll and pitch are carried (not
// limited: the underactuated UAV's attitude is not planned), --step-dofs are
// stepped at the final waypoint; their limits are read but not used.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bondline/agents/control/controller_parameters.hpp"
#include "bondline/core/vehicle_parameters.hpp"

namespace bondline::apps {

// The vehicle whose simulated copy rehearses the plan (section 5.3).
struct ModelCorrectionOptions {
  VehicleParameters vehicle;
  ControllerParameters controller;
  double gravity = 9.80665;
  double step_s = 0.001;
  std::uint64_t seed = 1;
  int passes = 1;
};

struct PlanOptions {
  std::string waypoints_path;
  std::string limits_path;
  std::string output_path;  // the sampled trajectory as CSV; empty: none
  double sample_time = 0.01;
  int gridpoints = 0;  // 0: max(100, 2 x waypoints)
  std::vector<std::string> step_dofs;
  // When set: fly the plan on a simulated copy, correct the joints by eq. (21),
  // report both flights' end-effector errors; --out then holds the corrected plan.
  std::optional<ModelCorrectionOptions> model_correction;
};

// Prints a JSON summary on stdout. Returns 0 when planned, 1 when no plan
// exists, 2 for bad input (the message on stderr names the file, row and column).
int runPlanCommand(const PlanOptions& options);

}  // namespace bondline::apps
