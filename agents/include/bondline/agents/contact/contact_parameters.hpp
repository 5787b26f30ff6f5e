#pragma once
// Parameters of the contact loop: force measurement chain, impedance filter
// (paper eq. 10) and stiffness adaptation (eqs. 16-17, Appendix A). Defaults
// are the paper's simulation values (docs/REFERENCE_PARAMETERS.md, "Adaptive
// impedance control") unless a comment says otherwise.
#include "bondline/core/frames.hpp"

namespace bondline {

// Median -> first-order lag -> moving average, run at the sensor rate (1 kHz).
struct ForceFilterParameters {
  int median_window = 21;          // samples; clamped to [1, ForceMeasurementChain::kMaxMedianWindow]
  double lag_time_constant = 0.05;  // s; 0 passes the median output straight through
  int moving_average_window = 10;  // samples; clamped to [1, ForceMeasurementChain::kMaxAverageWindow]
};

// Target impedance per world axis: e = M (x_c'' - x_r'') + B (x_c' - x_r') + K (x_c - x_r).
// All entries must be positive.
struct ImpedanceParameters {
  Vector3 mass{25.0, 25.0, 25.0};         // N s^2/m
  Vector3 damping{100.0, 100.0, 100.0};   // N s/m
  Vector3 stiffness{100.0, 100.0, 100.0};  // N/m
  double rate_hz = 100.0;                 // Hz: rate the impedance loop is scheduled at
};

// Adaptation of kappa ~ 1/k_e: K kappa' + B kappa'' + M kappa''' = M gamma1 sigma + M gamma2 sigma',
// sigma = (Wp e + Wd e') / f_r, with M, B, K from ImpedanceParameters.
struct AdaptationParameters {
  double gamma1 = 0.04;               // m/(N s^3)
  double gamma2 = 0.1;                // m/(N s^2)
  double weight_proportional = 1.5;   // Wp, dimensionless
  double weight_derivative = 0.8;     // Wd, s
  double initial_kappa = 0.0;         // m/N
  double min_reference_force = 0.05;  // N: below this |f_r| the axis does not adapt

  // Not in the paper (added here, see StiffnessAdaptation): the loop gain
  // e -> x grows with k_e, and at 100 Hz the paper's law loses stability
  // above roughly 1.5e3 N/m. The adaptation therefore scales its gain with
  // its own estimate of 1/k_e. This is the stiffest surface the scaled loop
  // must stay stable on (default: WorldParameters' contact stiffness);
  // 0 switches the scaling off and gives the paper's law unchanged.
  double max_environment_stiffness = 1e5;  // N/m
  // Per-sample loop gain k_e * scale * gamma2 * Wd * dt the scaling aims for.
  // The unscaled loop goes unstable near 1.2 (ideal position tracking) and
  // 0.75 (50 ms position lag); 0.25 keeps a factor of three on the latter.
  double scheduled_loop_gain = 0.25;  // dimensionless
};

// Not in the paper: while pressing, the vehicle's thrust is given the force
// reference as a feed-forward, trimmed by an integral of the force error along
// the contact normal. Against a rigid surface the airframe is the only force
// source that is not position-controlled, and without the trim the adaptive
// impedance loop alone takes tens of seconds to remove the last newton.
struct ForceFeedForwardParameters {
  double integral_gain = 1.0;   // 1/s: trim rate per newton of force error
  double trim_limit = 1.0;      // fraction of the force reference the trim may add or remove
};

struct ContactParameters {
  ForceFilterParameters force_filter;
  ImpedanceParameters impedance;
  AdaptationParameters adaptation;
  ForceFeedForwardParameters feed_forward;
  // How far the commanded tool point may run past the planned contact point
  // along the normal. Where the surface is not where it was expected (it gave
  // way, the tool slid off an edge) the force error keeps driving the impedance
  // deeper: unbounded, it once ran 4 m past the wall. 20 N on the softest face
  // of the envelope (1e2 N/m) needs 0.2 m.
  double max_press_depth_m = 0.25;
  // Take the rod's and the sensor's weight, at the tool's estimated
  // orientation, out of every wrist-sensor reading (ForceControlledMotion).
  // Off: the zero at the standoff holds the weight as it was then. On, a
  // 0.25 kg sensor under a steep face no longer reads a false contact when
  // the tool turns after the zero (BENCHMARKS.md, "Sensor catalog"); off by
  // default until its effect on light sensors is measured over seeds.
  bool payload_compensation = false;
};

}  // namespace bondline
