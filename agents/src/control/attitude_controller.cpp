#include "bondline/agents/control/attitude_controller.hpp"

#include <algorithm>

namespace bondline::control {

Result<Vector3, ControlCode> AttitudeController::update(const Quaternion& attitude, const Quaternion& attitude_setpoint) const {
  if (!attitude.coeffs().allFinite() || !attitude_setpoint.coeffs().allFinite() ||
      attitude_setpoint.norm() < 1e-6 || attitude.norm() < 1e-6) {
    return {failure(ControlCode::non_finite_input), Vector3::Zero()};
  }
  Quaternion error = attitude.normalized().conjugate() * attitude_setpoint.normalized();
  if (error.w() < 0.0) error.coeffs() *= -1.0;  // the short way round
  // 2 * vector part is the rotation vector for small errors and stays bounded for large ones.
  Vector3 rate = 2.0 * parameters_.attitude_gain.cwiseProduct(error.vec());
  for (int axis = 0; axis < 3; ++axis) {
    rate[axis] = std::clamp(rate[axis], -parameters_.max_rate[axis], parameters_.max_rate[axis]);
  }
  return rate;
}

}  // namespace bondline::control
