#include "bondline/agents/planning/step_interpolation.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace bondline::planning {

double StepRamp::value(double time) const {
  if (!(time > start_time)) return from;
  if (time >= end_time) return to;
  // A fraction clamped into [0, 1] cannot overshoot, whatever the round-off in the times.
  const double fraction = std::clamp((time - start_time) / (end_time - start_time), 0.0, 1.0);
  const double value = from + (to - from) * fraction;
  return std::clamp(value, std::min(from, to), std::max(from, to));
}

double StepRamp::velocity(double time) const {
  if (time < start_time || time >= end_time) return 0.0;
  return (to - from) / (end_time - start_time);
}

Result<StepRamp, PlanningCode> planStepRamp(double from, double to, double segment_start, double arrival, double rate) {
  if (!std::isfinite(from) || !std::isfinite(to)) {
    return failure(PlanningCode::invalid_input, "step values must be finite");
  }
  if (!(rate > 0.0) || !std::isfinite(rate)) {
    return failure(PlanningCode::invalid_input,
                   "step rate must be > 0 and finite, got " + std::to_string(rate));
  }
  if (!std::isfinite(segment_start) || !std::isfinite(arrival) || arrival < segment_start) {
    return failure(PlanningCode::invalid_input, "the final segment must start before it ends");
  }
  const double duration = std::fabs(to - from) / rate;
  StepRamp ramp;
  ramp.from = from;
  ramp.to = to;
  ramp.end_time = std::max(arrival, segment_start + duration);
  ramp.start_time = std::max(segment_start, ramp.end_time - duration);
  return ramp;
}

}  // namespace bondline::planning
