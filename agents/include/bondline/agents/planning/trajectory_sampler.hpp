#pragma once
// From a parametrised path to the trajectory of eq. (20): position, velocity
// and acceleration of every DoF every Ts seconds.
//
// Time: u is constant on each stage, so x = s_dot^2 is linear in s there and
// the stage takes exactly t = 2 delta / (sqrt(x_i) + sqrt(x_{i+1})). The usual
// trapezoid on 1/sqrt(x) diverges wherever the path stops (x = 0); this one
// does not, and it is exact for the profile TOPP-RA computed. Within a
// stage s(t) = s_i + sqrt(x_i) t + u t^2 / 2, and
//   velocity q' s_dot,   acceleration q'' s_dot^2 + q' u.
// Every DoF follows the spline this way, whether or not TOPP-RA limited it:
// that is how roll and pitch are carried (dof_roles.hpp). Step DoFs are
// replaced by their step ramps (step_interpolation.hpp).
//
// Samples are t_k = k Ts, k = 0..K, K = ceil(duration / Ts): a uniform 100 Hz
// stream for the controller, whose last sample holds the final waypoint at
// rest (it is placed at the duration itself when that lies within 1e-9 Ts of
// K Ts, so the stream always ends exactly there).
#include <Eigen/Core>
#include <vector>

#include "bondline/agents/planning/cubic_spline_path.hpp"
#include "bondline/agents/planning/planning_status.hpp"
#include "bondline/agents/planning/step_interpolation.hpp"
#include "bondline/agents/planning/toppra.hpp"

namespace bondline::planning {

struct SamplerOptions {
  double sample_time = 0.01;            // Ts, s
  double step_rate = kDefaultStepRate;  // units/s
  std::vector<int> step_dofs;           // DoF indices moved as steps
};

// One row per sample, stored row by row: the sampler writes a sample at a
// time (column-major, 39 columns of a 13-DoF trajectory fight over the cache).
using TrajectoryMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct SampledTrajectory {
  std::vector<double> time;   // s
  TrajectoryMatrix position;  // samples x DoFs
  TrajectoryMatrix velocity;
  TrajectoryMatrix acceleration;
  double path_duration = 0.0;  // when the path reaches its last waypoint
  double duration = 0.0;       // >= path_duration: step ramps may end later
};

// t_i at each gridpoint; +infinity from a stage where x = 0 at both ends (the
// path cannot move there), which no TOPP-RA solution has.
std::vector<double> gridpointTimes(const ToppraSolution& solution);

// When the path passes s, given gridpointTimes(solution).
double timeAtPathParameter(const ToppraSolution& solution, const std::vector<double>& times, double s);

Result<SampledTrajectory, PlanningCode> sampleTrajectory(const CubicSplinePath& path, const ToppraSolution& solution,
                                                         const SamplerOptions& options = {});

// The largest |v| / v_max and |a| / a_max over all samples and the DoFs with
// finite limits (TOPP-RA's DoFs); 0 when there are none.
struct LimitRatios {
  double velocity = 0.0;
  double acceleration = 0.0;
};
LimitRatios maxLimitRatios(const SampledTrajectory& trajectory, const ToppraLimits& limits);

}  // namespace bondline::planning
