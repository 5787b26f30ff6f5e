#pragma once
// The mapping matrix K of eq. (8): u = K * (speed^2 per rotor), with
// u = [roll torque, pitch torque, yaw torque, thrust]. The allocator inverts it
// (pseudo-inverse for more than four rotors) and, when the rotors would
// saturate, gives up authority in this order: yaw first, then collective
// thrust, and roll/pitch last, because attitude keeps the vehicle upright.
#include <Eigen/Core>
#include <vector>

#include "bondline/core/vehicle_parameters.hpp"

namespace bondline::control {

using AllocationMatrix = Eigen::Matrix<double, 4, Eigen::Dynamic>;

struct AllocationResult {
  std::vector<double> rotor_speeds;  // rad/s
  bool saturated = false;
  Eigen::Vector4d achieved = Eigen::Vector4d::Zero();  // the u the speeds really produce
};

AllocationMatrix makeAllocationMatrix(const AirframeParameters& airframe);

class ControlAllocator {
 public:
  explicit ControlAllocator(const AirframeParameters& airframe);
  // torque: N m, body frame; thrust: N. Non-finite inputs give all rotors at minimum speed.
  AllocationResult allocate(const Vector3& torque, double thrust) const;
  // The same into `result`, whose rotor vector keeps its storage: the control
  // stack allocates at the rate loop's 500 Hz, and a fresh vector each time
  // was a heap allocation and a free per call.
  void allocate(const Vector3& torque, double thrust, AllocationResult& result) const;
  const AllocationMatrix& matrix() const { return matrix_; }
  double maxThrust() const;

 private:
  AllocationMatrix matrix_;
  Eigen::Matrix<double, Eigen::Dynamic, 4> inverse_;
  double min_speed_squared_;
  double max_speed_squared_;
};

}  // namespace bondline::control
