#include "bondline/agents/control/impedance_filter.hpp"

#include <cmath>

namespace bondline::control {
namespace {

TustinBiquad axisFilter(const ImpedanceParameters& parameters, int axis) {
  return TustinBiquad({0.0, 0.0, 1.0},
                      {parameters.mass[axis], parameters.damping[axis], parameters.stiffness[axis]});
}

}  // namespace

ImpedanceFilter::ImpedanceFilter(const ImpedanceParameters& parameters)
    : axes_{axisFilter(parameters, 0), axisFilter(parameters, 1), axisFilter(parameters, 2)} {}

Result<Vector3, ControlCode> ImpedanceFilter::update(const Vector3& position_reference, const Vector3& force_reference,
                                                     const Vector3& force, double dt, const Vector3& error_gain) {
  if (!(dt > 0.0) || !std::isfinite(dt)) return {failure(ControlCode::non_positive_dt), command_};
  if (!position_reference.allFinite() || !force_reference.allFinite() || !force.allFinite() ||
      !error_gain.allFinite()) {
    return {failure(ControlCode::non_finite_input), command_};
  }
  force_error_ = force_reference - force;
  for (int axis = 0; axis < 3; ++axis) {
    const std::size_t index = static_cast<std::size_t>(axis);
    command_[axis] = position_reference[axis] + axes_[index].step(error_gain[axis] * force_error_[axis], dt);
  }
  return command_;
}

void ImpedanceFilter::reset() {
  for (TustinBiquad& axis : axes_) axis.reset();
  force_error_.setZero();
  command_.setZero();
}

}  // namespace bondline::control
