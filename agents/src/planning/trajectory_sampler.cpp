#include "bondline/agents/planning/trajectory_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace bondline::planning {
namespace {

constexpr int kMaxSamples = 10'000'000;

// x is linear in s on a stage (u constant), so its time is exact:
// integral of ds / sqrt(x) = 2 ds / (sqrt(x0) + sqrt(x1)). It stays finite
// when one end is at rest, and is 0 when the path is not limited there (x = inf).
double stageDuration(double ds, double x0, double x1) {
  const double speed_sum = std::sqrt(std::fmax(x0, 0.0)) + std::sqrt(std::fmax(x1, 0.0));
  if (speed_sum == 0.0) return ds == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  return 2.0 * ds / speed_sum;
}

struct PathState {
  double s = 1.0;
  double s_dot = 0.0;
  double s_ddot = 0.0;
};

// On stage i at time t within it (the stage has a finite, positive duration).
PathState stateOnStage(const ToppraSolution& solution, const std::vector<double>& times, std::size_t i, double t) {
  const double s0 = solution.s[i];
  const double s1 = solution.s[i + 1];
  const double x0 = std::fmax(solution.x[i], 0.0);
  const double x1 = std::fmax(solution.x[i + 1], 0.0);
  const double u = (x1 - x0) / (2.0 * (s1 - s0));
  const double tau = t - times[i];
  const double v0 = std::sqrt(x0);
  PathState state;
  state.s = std::clamp(s0 + v0 * tau + 0.5 * u * tau * tau, s0, s1);
  state.s_dot = std::fmax(v0 + u * tau, 0.0);
  state.s_ddot = u;
  return state;
}

std::string checkStepDofs(const CubicSplinePath& path, const std::vector<int>& step_dofs) {
  std::vector<bool> seen(static_cast<std::size_t>(path.dofCount()), false);
  for (const int dof : step_dofs) {
    if (dof < 0 || dof >= path.dofCount()) return "step DoF " + std::to_string(dof) + " is not a DoF of the path";
    if (seen[static_cast<std::size_t>(dof)]) return "step DoF " + std::to_string(dof) + " is listed twice";
    seen[static_cast<std::size_t>(dof)] = true;
    const int last = path.waypointCount() - 1;
    for (int w = 1; w < last; ++w) {
      if (path.waypoint(w, dof) != path.waypoint(0, dof)) {
        return "step DoF " + std::to_string(dof) + " changes at waypoint " + std::to_string(w) +
               ": steps move only between the last two waypoints";
      }
    }
  }
  return {};
}

}  // namespace

std::vector<double> gridpointTimes(const ToppraSolution& solution) {
  std::vector<double> times(solution.s.size(), 0.0);
  for (std::size_t i = 0; i + 1 < solution.s.size(); ++i) {
    times[i + 1] = times[i] + stageDuration(solution.s[i + 1] - solution.s[i], solution.x[i], solution.x[i + 1]);
  }
  return times;
}

double timeAtPathParameter(const ToppraSolution& solution, const std::vector<double>& times, double s) {
  const int stages = solution.gridpointCount() - 1;
  const double clamped = std::clamp(s, 0.0, 1.0);
  const auto i = static_cast<std::size_t>(std::min(static_cast<int>(clamped * stages), stages - 1));
  const double ds = clamped - solution.s[i];
  const double x0 = solution.x[i];
  const double x1 = solution.x[i + 1];
  if (!std::isfinite(x0) || !std::isfinite(x1)) return times[i];
  const double x_at_s = x0 + (x1 - x0) * ds / (solution.s[i + 1] - solution.s[i]);
  return times[i] + stageDuration(ds, x0, x_at_s);
}

Result<SampledTrajectory, PlanningCode> sampleTrajectory(const CubicSplinePath& path, const ToppraSolution& solution,
                                                         const SamplerOptions& options) {
  if (path.dofCount() < 1) return failure(PlanningCode::invalid_input, "empty path");
  if (solution.s.size() < 2 || solution.x.size() != solution.s.size()) {
    return failure(PlanningCode::invalid_input, "no parametrisation to sample");
  }
  if (!(options.sample_time > 0.0) || !std::isfinite(options.sample_time)) {
    return failure(PlanningCode::invalid_input,
                   "sample time must be > 0 and finite, got " + std::to_string(options.sample_time));
  }
  if (const std::string problem = checkStepDofs(path, options.step_dofs); !problem.empty()) {
    return failure(PlanningCode::invalid_input, problem);
  }
  const std::vector<double> times = gridpointTimes(solution);
  const double path_duration = times.back();
  if (!std::isfinite(path_duration)) {
    return failure(PlanningCode::infeasible, "the parametrisation stops the path before its end");
  }

  const int last = path.waypointCount() - 1;
  const double segment_start = timeAtPathParameter(solution, times, path.knot(last - 1));
  std::vector<StepRamp> ramps;
  double duration = path_duration;
  for (const int dof : options.step_dofs) {
    const auto ramp = planStepRamp(path.waypoint(last - 1, dof), path.waypoint(last, dof), segment_start, path_duration,
                                   options.step_rate);
    if (!ramp.ok()) return ramp.status();
    ramps.push_back(ramp.value());
    duration = std::max(duration, ramp.value().end_time);
  }
  const double intervals = std::ceil(duration / options.sample_time - 1e-9);
  if (intervals + 1.0 > kMaxSamples) {
    return failure(PlanningCode::invalid_input, "a " + std::to_string(duration) + " s trajectory at Ts = " +
                                                    std::to_string(options.sample_time) + " s would exceed " +
                                                    std::to_string(kMaxSamples) + " samples");
  }
  const int last_sample = static_cast<int>(std::max(intervals, 0.0));
  const int dofs = path.dofCount();

  SampledTrajectory trajectory;
  trajectory.path_duration = path_duration;
  trajectory.duration = duration;
  trajectory.time.resize(static_cast<std::size_t>(last_sample + 1));
  trajectory.position.resize(last_sample + 1, dofs);
  trajectory.velocity.resize(last_sample + 1, dofs);
  trajectory.acceleration.resize(last_sample + 1, dofs);
  std::vector<double> q(static_cast<std::size_t>(dofs)), dq(static_cast<std::size_t>(dofs));
  std::vector<double> ddq(static_cast<std::size_t>(dofs));
  std::size_t stage = 0;
  const std::size_t last_stage = solution.s.size() - 2;
  for (int k = 0; k <= last_sample; ++k) {
    const double t = k == last_sample ? std::max(k * options.sample_time, duration) : k * options.sample_time;
    PathState state;  // at rest at the end unless t is before the path arrives
    if (t < path_duration) {
      while (stage < last_stage && times[stage + 1] <= t) ++stage;
      state = stateOnStage(solution, times, stage, t);
    }
    path.evaluate(state.s, q.data(), dq.data(), ddq.data());
    trajectory.time[static_cast<std::size_t>(k)] = t;
    for (int j = 0; j < dofs; ++j) {
      const auto dof = static_cast<std::size_t>(j);
      trajectory.position(k, j) = q[dof];
      trajectory.velocity(k, j) = dq[dof] * state.s_dot;
      trajectory.acceleration(k, j) = ddq[dof] * state.s_dot * state.s_dot + dq[dof] * state.s_ddot;
    }
    for (std::size_t r = 0; r < ramps.size(); ++r) {
      const int j = options.step_dofs[r];
      trajectory.position(k, j) = ramps[r].value(t);
      trajectory.velocity(k, j) = ramps[r].velocity(t);
      trajectory.acceleration(k, j) = 0.0;
    }
  }
  return trajectory;
}

LimitRatios maxLimitRatios(const SampledTrajectory& trajectory, const ToppraLimits& limits) {
  LimitRatios ratios;
  for (Eigen::Index j = 0; j < trajectory.position.cols() && j < limits.velocity.size(); ++j) {
    if (std::isfinite(limits.velocity[j])) {
      ratios.velocity =
          std::max(ratios.velocity, trajectory.velocity.col(j).cwiseAbs().maxCoeff() / limits.velocity[j]);
    }
    if (std::isfinite(limits.acceleration[j])) {
      ratios.acceleration =
          std::max(ratios.acceleration, trajectory.acceleration.col(j).cwiseAbs().maxCoeff() / limits.acceleration[j]);
    }
  }
  return ratios;
}

}  // namespace bondline::planning
