#pragma once
// Adaptive position reference of eqs. (16)-(17), per world axis. Zero steady
// force error needs x_r = x_e + f_r / k_e (eq. 15) with k_e unknown, so kappa
// estimates 1/k_e and x_r = x_e + kappa f_r (eq. 16). Adaptation law, in the
// reference form (docs/METHOD.md, eq. 17; the paper prints kappa'' twice):
//   K kappa' + B kappa'' + M kappa''' = M gamma1 sigma + M gamma2 sigma',
//   sigma = (Wp e + Wd e') / f_r,  e = f_r - f,
// with M, B, K those of the impedance filter on the same axis. kappa' comes
// from a Tustin biquad, kappa from the trapezoid rule.
//
// Gain scaling (not in the paper). Between e and the position command the
// law acts, at high frequency, like an integral force controller of gain
// gamma2 Wd; the surface multiplies it by k_e. Sampled at dt with one sample
// of measurement delay, the loop stays stable only while k_e gamma2 Wd dt is
// below about 1.2 (0.75 with a 50 ms lag in position tracking): k_e ~ 1.5e3
// N/m at 100 Hz, while bridge concrete is ~1e5. Continuous-time analysis
// (Appendix A) hides this: it puts that root at -gamma2 Wd k_e rad/s. So each
// axis scales its law and its impedance error by
//   scale = min(1, g max(kappa, 1/k_max) / (gamma2 Wd dt)),
// g = scheduled_loop_gain and k_max = max_environment_stiffness: with kappa at
// 1/k_e the loop is the paper's loop on a surface of stiffness g/(gamma2 Wd dt)
// (312 N/m at 100 Hz), and surfaces softer than that get the paper's law as is.
// The controller never learns k_e; it uses its own kappa and a design bound.
// Caveat: if x_e lies short of the real surface by d, kappa settles at
// 1/k_e + d/f_r, the scale believes the surface is softer and the loop can
// lose stability on stiff surfaces once k_e d / f_r exceeds ~1-3. Give x_e the
// measured contact position (or d <= 0) when the surface may be stiff.
#include <array>

#include "bondline/agents/control/control_status.hpp"
#include "bondline/agents/control/tustin_biquad.hpp"
#include "bondline/agents/contact/contact_parameters.hpp"

namespace bondline::control {

class StiffnessAdaptation {
 public:
  StiffnessAdaptation(const AdaptationParameters& adaptation, const ImpedanceParameters& impedance);

  // World frame: environment_position x_e (m, undeformed surface / planned
  // contact point), force_reference f_r and measured force f (N), dt (s).
  // An axis adapts while |f_r| >= min_reference_force; otherwise it holds
  // kappa and clears its filters, so re-activation starts clean.
  // Returns x_r = x_e + kappa f_r (m); a rejected update returns the previous
  // x_r and changes nothing.
  Result<Vector3, ControlCode> update(const Vector3& environment_position, const Vector3& force_reference,
                                      const Vector3& force, double dt);

  const Vector3& kappa() const { return kappa_; }  // m/N
  // 1/kappa (N/m); +infinity where kappa <= 0, i.e. no positive compliance
  // identified yet (kappa_0 = 0) or kappa has absorbed an x_e placed beyond
  // the surface. Meaningful as k_e only when x_e is the true surface position.
  Vector3 stiffnessEstimate() const;
  // The scale of the last update, to pass to ImpedanceFilter::update as error_gain.
  const Vector3& gainScale() const { return gain_scale_; }
  bool active(int axis) const { return axes_[static_cast<std::size_t>(axis)].running; }

  void reset();  // kappa back to its initial value, all filters cleared

 private:
  struct Axis {
    TustinBiquad kappa_rate_filter;
    double previous_kappa_rate = 0.0;
    double previous_error = 0.0;
    double error_rate = 0.0;
    bool running = false;

    void restart();
  };

  double scaleFor(double kappa, double dt) const;

  AdaptationParameters parameters_;
  std::array<Axis, 3> axes_;
  Vector3 kappa_;
  Vector3 gain_scale_;
  Vector3 reference_ = Vector3::Zero();
  double nominal_dt_;
};

}  // namespace bondline::control
