#pragma once
// Target impedance of eq. (10), per world axis: the commanded position is the
// reference plus the force error shaped by a mass-spring-damper,
//   x_c = x_r + G(s) e,  G(s) = 1 / (M s^2 + B s + K),  e = f_r - f  (eq. 11),
// so the manipulator yields like that mass-spring-damper to force errors.
// G runs as a Tustin biquad, which keeps its DC gain 1/K exact at any rate.
#include <array>

#include "bondline/agents/control/control_status.hpp"
#include "bondline/agents/control/tustin_biquad.hpp"
#include "bondline/agents/contact/contact_parameters.hpp"

namespace bondline::control {

class ImpedanceFilter {
 public:
  explicit ImpedanceFilter(const ImpedanceParameters& parameters);

  // All vectors in the world frame: position_reference x_r (m), force_reference
  // f_r and measured force f (N, force the tool exerts on the surface), dt (s).
  // error_gain multiplies e before G per axis; 1 is eq. (10) as printed. The
  // stiffness adaptation passes its gain scale here (StiffnessAdaptation::
  // gainScale) so that the whole e -> x_c path shrinks on stiff surfaces.
  // Returns the commanded position x_c (m); a rejected update returns the
  // previous command and leaves the filter as it was.
  Result<Vector3, ControlCode> update(const Vector3& position_reference, const Vector3& force_reference,
                                      const Vector3& force, double dt, const Vector3& error_gain = Vector3::Ones());

  const Vector3& forceError() const { return force_error_; }  // e = f_r - f of the last accepted update, N
  void reset();

 private:
  std::array<TustinBiquad, 3> axes_;
  Vector3 force_error_ = Vector3::Zero();
  Vector3 command_ = Vector3::Zero();
};

}  // namespace bondline::control
