#include "bondline/agents/control/control_allocator.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

namespace bondline::control {
namespace {

using RotorVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 12, 1>;

struct ShiftRange {
  double low = -std::numeric_limits<double>::infinity();
  double high = std::numeric_limits<double>::infinity();
  bool feasible() const { return low <= high; }
};

// Range of s such that low <= w + s * direction <= high holds for every rotor.
ShiftRange shiftRange(const RotorVector& w, const RotorVector& direction, double low, double high) {
  ShiftRange range;
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    if (std::abs(direction[i]) < 1e-15) {
      if (w[i] < low - 1e-12 || w[i] > high + 1e-12) range.low = 1.0, range.high = 0.0;
      continue;
    }
    double a = (low - w[i]) / direction[i];
    double b = (high - w[i]) / direction[i];
    if (a > b) std::swap(a, b);
    range.low = std::max(range.low, a);
    range.high = std::min(range.high, b);
  }
  return range;
}

bool withinBounds(const RotorVector& w, double low, double high) {
  return (w.array() >= low - 1e-12).all() && (w.array() <= high + 1e-12).all();
}

}  // namespace

AllocationMatrix makeAllocationMatrix(const AirframeParameters& airframe) {
  AllocationMatrix matrix(4, static_cast<Eigen::Index>(airframe.rotors.size()));
  const double k = airframe.thrust_constant;
  for (std::size_t i = 0; i < airframe.rotors.size(); ++i) {
    const RotorParameters& rotor = airframe.rotors[i];
    matrix.col(static_cast<Eigen::Index>(i)) << rotor.position.y() * k, -rotor.position.x() * k,
        -rotor.spin_direction * airframe.moment_constant * k, k;
  }
  return matrix;
}

ControlAllocator::ControlAllocator(const AirframeParameters& airframe)
    : matrix_(makeAllocationMatrix(airframe)),
      min_speed_squared_(airframe.min_rotor_speed * airframe.min_rotor_speed),
      max_speed_squared_(airframe.max_rotor_speed * airframe.max_rotor_speed) {
  inverse_ = matrix_.completeOrthogonalDecomposition().pseudoInverse();
}

double ControlAllocator::maxThrust() const { return matrix_.row(3).sum() * max_speed_squared_; }

AllocationResult ControlAllocator::allocate(const Vector3& torque, double thrust) const {
  AllocationResult result;
  allocate(torque, thrust, result);
  return result;
}

void ControlAllocator::allocate(const Vector3& torque, double thrust, AllocationResult& result) const {
  result.saturated = false;
  const Eigen::Index rotor_count = matrix_.cols();
  RotorVector w = RotorVector::Constant(rotor_count, min_speed_squared_);
  if (torque.allFinite() && std::isfinite(thrust)) {
    // The pseudo-inverse's columns, scaled, rather than three full products
    // with vectors that are mostly zeros: the zero terms add nothing (no FMA
    // here), so each entry is the same sum of the same one or two products.
    const RotorVector roll_pitch = inverse_.col(0) * torque.x() + inverse_.col(1) * torque.y();
    const RotorVector collective = inverse_.col(3);
    const RotorVector yaw = inverse_.col(2) * torque.z();
    const double low = min_speed_squared_;
    const double high = max_speed_squared_;

    // Roll and pitch first: scale them down only if no collective shift fits them.
    double roll_pitch_scale = 1.0;
    RotorVector base = roll_pitch + thrust * collective;
    if (!withinBounds(base, low, high)) {
      result.saturated = true;
      if (!shiftRange(base, collective, low, high).feasible()) {
        double feasible_scale = 0.0;
        double infeasible_scale = 1.0;
        for (int iteration = 0; iteration < 30; ++iteration) {
          const double middle = 0.5 * (feasible_scale + infeasible_scale);
          if (shiftRange(middle * roll_pitch + thrust * collective, collective, low, high).feasible()) {
            feasible_scale = middle;
          } else {
            infeasible_scale = middle;
          }
        }
        roll_pitch_scale = feasible_scale;
        base = roll_pitch_scale * roll_pitch + thrust * collective;
      }
      // Then thrust: the smallest change of collective that fits.
      const ShiftRange range = shiftRange(base, collective, low, high);
      const double shift = std::clamp(0.0, range.low, range.high);
      base += shift * collective;
    }
    // Yaw last, with whatever margin is left.
    double yaw_scale = 1.0;
    for (Eigen::Index i = 0; i < rotor_count; ++i) {
      const double candidate = base[i] + yaw[i];
      if (candidate > high && yaw[i] > 0.0) yaw_scale = std::min(yaw_scale, (high - base[i]) / yaw[i]);
      if (candidate < low && yaw[i] < 0.0) yaw_scale = std::min(yaw_scale, (low - base[i]) / yaw[i]);
    }
    yaw_scale = std::clamp(yaw_scale, 0.0, 1.0);
    if (yaw_scale < 1.0) result.saturated = true;
    w = (base + yaw_scale * yaw).cwiseMax(low).cwiseMin(high);
  } else {
    result.saturated = true;
  }
  result.rotor_speeds.resize(static_cast<std::size_t>(rotor_count));
  for (Eigen::Index i = 0; i < rotor_count; ++i) result.rotor_speeds[static_cast<std::size_t>(i)] = std::sqrt(w[i]);
  result.achieved = matrix_ * w;
}

}  // namespace bondline::control
