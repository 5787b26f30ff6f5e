#include "bondline/agents/control/stiffness_adaptation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bondline::control {
namespace {

// Time constant of the first-order filter on the finite difference of e. The
// force reaching this loop has already been through the measurement chain's
// 50 ms lag, so only sample-to-sample noise is left to smooth; every extra ms
// here costs phase in the loop (at 100 Hz with a 50 ms position lag, 20 ms
// already lowers the stable stiffness by half).
constexpr double kErrorRateTimeConstant = 0.01;  // s

TustinBiquad kappaRateFilter(const AdaptationParameters& adaptation, const ImpedanceParameters& impedance,
                             int axis) {
  const double mass = impedance.mass[axis];
  return TustinBiquad({0.0, mass * adaptation.gamma2, mass * adaptation.gamma1},
                      {mass, impedance.damping[axis], impedance.stiffness[axis]});
}

}  // namespace

void StiffnessAdaptation::Axis::restart() {
  kappa_rate_filter.reset();
  previous_kappa_rate = previous_error = error_rate = 0.0;
  running = false;
}

StiffnessAdaptation::StiffnessAdaptation(const AdaptationParameters& adaptation,
                                         const ImpedanceParameters& impedance)
    : parameters_(adaptation),
      axes_{Axis{kappaRateFilter(adaptation, impedance, 0)}, Axis{kappaRateFilter(adaptation, impedance, 1)},
            Axis{kappaRateFilter(adaptation, impedance, 2)}},
      nominal_dt_(impedance.rate_hz > 0.0 ? 1.0 / impedance.rate_hz : 0.01) {
  reset();
}

double StiffnessAdaptation::scaleFor(double kappa, double dt) const {
  const double fast_gain = parameters_.gamma2 * parameters_.weight_derivative;
  if (!(parameters_.max_environment_stiffness > 0.0) || !(fast_gain > 0.0)) return 1.0;
  // Until kappa is known, assume the stiffest surface allowed: slow but stable.
  const double compliance = std::max(kappa, 1.0 / parameters_.max_environment_stiffness);
  return std::min(1.0, parameters_.scheduled_loop_gain * compliance / (fast_gain * dt));
}

Result<Vector3, ControlCode> StiffnessAdaptation::update(const Vector3& environment_position, const Vector3& force_reference,
                                                         const Vector3& force, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) return {failure(ControlCode::non_positive_dt), reference_};
  if (!environment_position.allFinite() || !force_reference.allFinite() || !force.allFinite()) {
    return {failure(ControlCode::non_finite_input), reference_};
  }
  const double rate_smoothing = 1.0 - std::exp(-dt / kErrorRateTimeConstant);
  for (int index = 0; index < 3; ++index) {
    Axis& axis = axes_[static_cast<std::size_t>(index)];
    const double reference = force_reference[index];
    // Scale from the kappa before this step, so this step's x_r and x_c use the same one.
    gain_scale_[index] = scaleFor(kappa_[index], dt);
    if (!(std::abs(reference) >= parameters_.min_reference_force)) {
      if (axis.running) axis.restart();
      continue;
    }
    const double error = reference - force[index];
    if (axis.running) {
      axis.error_rate += rate_smoothing * ((error - axis.previous_error) / dt - axis.error_rate);
    } else {
      axis.error_rate = 0.0;  // no history: a derivative now would be a kick
      axis.running = true;
    }
    axis.previous_error = error;
    const double sigma =
        (parameters_.weight_proportional * error + parameters_.weight_derivative * axis.error_rate) / reference;
    const double kappa_rate = axis.kappa_rate_filter.step(gain_scale_[index] * sigma, dt);
    kappa_[index] += 0.5 * dt * (kappa_rate + axis.previous_kappa_rate);
    axis.previous_kappa_rate = kappa_rate;
  }
  reference_ = environment_position + kappa_.cwiseProduct(force_reference);
  return reference_;
}

Vector3 StiffnessAdaptation::stiffnessEstimate() const {
  Vector3 stiffness;
  for (int axis = 0; axis < 3; ++axis) {
    stiffness[axis] = kappa_[axis] > 0.0 ? 1.0 / kappa_[axis] : std::numeric_limits<double>::infinity();
  }
  return stiffness;
}

void StiffnessAdaptation::reset() {
  for (Axis& axis : axes_) axis.restart();
  kappa_ = Vector3::Constant(parameters_.initial_kappa);
  for (int axis = 0; axis < 3; ++axis) gain_scale_[axis] = scaleFor(kappa_[axis], nominal_dt_);
  reference_.setZero();
}

}  // namespace bondline::control
