#pragma once
// The surface's stiffness measured directly: how far the tool went into the
// surface for the force it holds there, k = f / depth, from the agent's own
// signals (the tool point from odometry and arm kinematics, the wrist sensor).
//
// Why not kappa: the adaptation's kappa is 1/k_e only when the force comes
// from the position loop tracking x_r (the paper's setting). Here the thrust
// feed-forward and its trim carry the force, so kappa settles on whatever the
// first second left it and says nothing about the surface (ARCHITECTURE.md).
//
// Two numbers make the estimate, each averaged so that odometry noise (1 mm
// per sample) averages down:
//  - where the surface is: a straight line fitted to the tool's depth over the
//    last moments of the approach, read at the instant the raw force first
//    rises (the touch). The line, not the sample then: one sample is 1 mm off.
//  - how deep the tool is while it holds the force: depth and raw force
//    averaged over the end of the hold (the last `end_window_s`).
// Raw force, not the filtered one: the filter chain lags ~80 ms, and depth and
// force must be averaged over the same instants.
//
// The result is a secant, compliance c = (d_hold - d_touch) / (f_hold - f_onset), with its
// standard error from the two averages' scatter (white noise assumed, which
// the simulated odometry is) and the line's own error at the touch. It is "resolved" when c exceeds two standard
// errors. A stiff surface is not: 5 N into 1e5 N/m is 50 um, far below what
// odometry resolves in a few seconds, and the honest figure is then a lower
// bound, 1 / (max(c, 0) + 2 sigma). A viscous surface (damping / stiffness
// longer than the hold) is still creeping at the end of it: then `settled` is
// false and the secant reads stiffer than the surface is.
#include <array>
#include <optional>

namespace bondline::contact {

struct SurfaceStiffnessEstimatorParameters {
  // Raw normal force (N) that marks the touch: 5 sigma of the sensor's noise. The
  // secant counts from it (the tool is this much pressed in at the touch).
  double onset_force_n = 0.1;
  // Consecutive samples at or above the onset force that make a touch; the first
  // of them is its instant. One or two samples are the tool's inertia: the arm
  // jerks when the approach starts and the sensor reads 2 N for 4 ms.
  int onset_samples = 10;
  double approach_window_s = 0.5;    // s of approach before the touch that the surface line is fitted to
  // The approach is not quite straight (the position loop still slowing from the
  // fast part, gusts): a line fitted to the noise-free truth over those 0.5 s
  // misses the touch by 0.12 mm rms, 0.05 of it a mean (20 seeds,
  // contact_wall). Added to the fit's own variance. (A quadratic over 1 s has
  // no mean error but as much noise: 0.22 mm in all, either way.)
  double touch_line_error_m = 0.12e-3;
  double end_window_s = 5.0;         // s at the end of the hold that the pressed depth is averaged over
  double block_s = 1.0;              // s per block of the end window (the creep check compares blocks)
  double settled_fraction = 0.01;    // settled when the depth moved less than this share of the travel over the window
  double minimum_force_n = 0.5;      // N below which the hold says nothing about stiffness
};

struct SurfaceStiffnessEstimate {
  double compliance_m_per_n = 0.0;       // secant (d_hold - d_touch) / (f_hold - f_onset)
  double compliance_std_m_per_n = 0.0;   // its standard error
  double travel_m = 0.0;                 // d_hold - d_touch, along the inward normal
  double travel_std_m = 0.0;             // its standard error
  double force_n = 0.0;                  // mean raw normal force over the end window (f_hold)
  bool resolved = false;                 // compliance > 2 standard errors
  bool settled = false;                  // the depth no longer moved over the end window
  // 1 / compliance when resolved; otherwise the lower bound.
  double stiffness_n_per_m = 0.0;
  double lower_bound_n_per_m = 0.0;      // 1 / (max(c, 0) + 2 sigma)
  double upper_bound_n_per_m = 0.0;      // 1 / (c - 2 sigma) when resolved, else infinity
};

class SurfaceStiffnessEstimator {
 public:
  explicit SurfaceStiffnessEstimator(const SurfaceStiffnessEstimatorParameters& parameters = {});

  // A new approach: everything measured so far is forgotten.
  void reset();

  // Free approach towards the surface, each time the tool point's estimate is
  // new: depth along the inward normal (m, any fixed origin); and the zeroed raw
  // normal force at the sensor's rate, until touched() (also past the end of
  // the approach). The first run of `onset_samples` forces at or above the
  // onset level fixes the touch.
  void addApproachDepth(double time_s, double depth_m);
  void addApproachForce(double time_s, double normal_force_n);

  // The steady hold (after the force ramp): the same signals, for the end window.
  void addHoldDepth(double time_s, double depth_m);
  void addHoldForce(double time_s, double normal_force_n);

  bool touched() const { return touch_.has_value(); }
  // Empty before the touch, before a full block of the hold, or when the hold's
  // force is below `minimum_force_n`.
  std::optional<SurfaceStiffnessEstimate> estimate() const;

 private:
  struct Touch {
    double time_s = 0.0;
    double depth_m = 0.0;
    double depth_variance = 0.0;  // m^2, of the fitted line at the touch
  };
  struct Block {
    double start_s = 0.0;
    int depth_count = 0;
    double depth_sum = 0.0;
    double depth_square_sum = 0.0;
    int force_count = 0;
    double force_sum = 0.0;
  };
  static constexpr int kApproachCapacity = 1024;  // 0.5 s at up to 2 kHz
  static constexpr int kBlockCapacity = 64;

  void fitTouch(double touch_time_s);
  Block& holdBlock(double time_s);

  SurfaceStiffnessEstimatorParameters parameters_;
  // Approach samples, a ring of the latest; times ascending.
  std::array<double, kApproachCapacity> approach_time_{};
  std::array<double, kApproachCapacity> approach_depth_{};
  int approach_count_ = 0;
  int approach_next_ = 0;
  std::optional<Touch> touch_;
  int onset_streak_ = 0;          // consecutive approach forces at or above the onset level
  double onset_start_s_ = 0.0;    // the first of them
  // End-window blocks, a ring of the latest; the newest may still be filling.
  std::array<Block, kBlockCapacity> blocks_{};
  int block_count_ = 0;
  int block_next_ = 0;
};

}  // namespace bondline::contact
