#pragma once
// Force and beta references move as steps (paper section 5.2, Figure 5): the
// impedance controller expects a step, and TOPP-RA would make them smooth,
// slow and overshooting, which beta's hard range [0, 1] does not allow. So
// they are not time-scaled at all: each is held, then ramps at a constant,
// high rate (100 units/s in the reference) from its previous value to its
// final one, and only on the final segment, because no force can be exerted
// before contact. The ramp ends when the path reaches the final waypoint; if
// the final segment is too short for it (even zero time, when the last two
// waypoints differ only in force), it starts where the segment starts and the
// trajectory is extended until it ends, rather than raising the rate.
//
// Piecewise constant velocity means the acceleration is zero except for two
// impulses at the ramp's corners; samples report zero there.
#include "bondline/agents/planning/planning_status.hpp"

namespace bondline::planning {

inline constexpr double kDefaultStepRate = 100.0;  // units/s

struct StepRamp {
  double from = 0.0;
  double to = 0.0;
  double start_time = 0.0;  // s
  double end_time = 0.0;    // s

  // Monotone from `from` to `to`, never outside them.
  double value(double time) const;
  double velocity(double time) const;  // +-rate on [start_time, end_time), 0 elsewhere
};

// segment_start: when the path reaches the second-to-last waypoint; arrival:
// when it reaches the last one (>= segment_start). rate > 0, finite.
Result<StepRamp, PlanningCode> planStepRamp(double from, double to, double segment_start, double arrival,
                                            double rate = kDefaultStepRate);

}  // namespace bondline::planning
