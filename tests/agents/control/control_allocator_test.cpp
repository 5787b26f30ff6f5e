#include "bondline/agents/control/control_allocator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace bondline::control {
namespace {

constexpr double kHoverThrust = 2.5 * 9.81;  // N

AirframeParameters plusAirframe() {
  AirframeParameters airframe;
  airframe.rotors = makeRotorLayout("plus", 4, 0.314);
  return airframe;
}

// What the rotor speeds really produce, independent of result.achieved.
Eigen::Vector4d produced(const ControlAllocator& allocator, const AllocationResult& result) {
  Eigen::VectorXd squared(static_cast<Eigen::Index>(result.rotor_speeds.size()));
  for (std::size_t i = 0; i < result.rotor_speeds.size(); ++i) {
    squared[static_cast<Eigen::Index>(i)] = result.rotor_speeds[i] * result.rotor_speeds[i];
  }
  return allocator.matrix() * squared;
}

class ControlAllocatorTest : public ::testing::Test {
 protected:
  AirframeParameters airframe_ = plusAirframe();
  ControlAllocator allocator_{airframe_};
  double k_ = airframe_.thrust_constant;
  double arm_ = 0.314;
};

TEST_F(ControlAllocatorTest, GivenPlusLayoutWhenMatrixBuiltThenColumnsMatchRotorGeometry) {
  const AllocationMatrix& matrix = allocator_.matrix();
  ASSERT_EQ(matrix.cols(), 4);
  const double yaw = airframe_.moment_constant * k_;
  // Rotor 0 on +x (counter-clockwise): lifting it pitches the nose up, i.e. negative pitch torque (FLU).
  EXPECT_NEAR(matrix(0, 0), 0.0, 1e-15);
  EXPECT_NEAR(matrix(1, 0), -arm_ * k_, 1e-15);
  EXPECT_NEAR(matrix(2, 0), -yaw, 1e-18);
  // Rotor 1 on +y (clockwise): positive roll, counter-clockwise reaction torque.
  EXPECT_NEAR(matrix(0, 1), arm_ * k_, 1e-15);
  EXPECT_NEAR(matrix(1, 1), 0.0, 1e-15);
  EXPECT_NEAR(matrix(2, 1), yaw, 1e-18);
  // Rotor 2 on -x, rotor 3 on -y.
  EXPECT_NEAR(matrix(1, 2), arm_ * k_, 1e-15);
  EXPECT_NEAR(matrix(2, 2), -yaw, 1e-18);
  EXPECT_NEAR(matrix(0, 3), -arm_ * k_, 1e-15);
  EXPECT_NEAR(matrix(2, 3), yaw, 1e-18);
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(matrix(3, i), k_);
}

TEST_F(ControlAllocatorTest, GivenDefaultAirframeWhenMaxThrustThenAllRotorsAtFullSpeed) {
  EXPECT_NEAR(allocator_.maxThrust(), 4.0 * k_ * airframe_.max_rotor_speed * airframe_.max_rotor_speed, 1e-9);
  EXPECT_GT(allocator_.maxThrust(), 2.0 * kHoverThrust);
}

TEST_F(ControlAllocatorTest, GivenFeasibleRequestNearHoverWhenAllocatedThenRoundTripExact) {
  const Vector3 torques[] = {Vector3::Zero(), Vector3(0.1, -0.05, 0.02), Vector3(-0.2, 0.15, -0.05),
                             Vector3(0.0, 0.0, 0.1)};
  for (const Vector3& torque : torques) {
    const AllocationResult result = allocator_.allocate(torque, kHoverThrust);
    EXPECT_FALSE(result.saturated);
    ASSERT_EQ(result.rotor_speeds.size(), 4u);
    const Eigen::Vector4d wanted(torque.x(), torque.y(), torque.z(), kHoverThrust);
    const Eigen::Vector4d got = produced(allocator_, result);
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(got[i], wanted[i], 1e-6 * std::max(std::abs(wanted[i]), 1e-3)) << "component " << i;
    }
    EXPECT_TRUE(result.achieved.isApprox(got, 1e-12));
    for (const double speed : result.rotor_speeds) {
      EXPECT_GE(speed, airframe_.min_rotor_speed);
      EXPECT_LE(speed, airframe_.max_rotor_speed);
    }
  }
}

TEST_F(ControlAllocatorTest, GivenHugeYawRequestWhenAllocatedThenRollPitchThrustKeptAndYawReduced) {
  const Vector3 torque(0.1, -0.08, 5.0);
  const AllocationResult result = allocator_.allocate(torque, kHoverThrust);
  EXPECT_TRUE(result.saturated);
  const Eigen::Vector4d got = produced(allocator_, result);
  EXPECT_NEAR(got[0], torque.x(), 1e-6 * std::abs(torque.x()));
  EXPECT_NEAR(got[1], torque.y(), 1e-6 * std::abs(torque.y()));
  EXPECT_NEAR(got[3], kHoverThrust, 1e-6 * kHoverThrust);
  EXPECT_GT(got[2], 0.0);
  EXPECT_LT(got[2], torque.z());
  for (const double speed : result.rotor_speeds) {
    EXPECT_GE(speed, airframe_.min_rotor_speed - 1e-9);
    EXPECT_LE(speed, airframe_.max_rotor_speed + 1e-9);
  }
}

TEST_F(ControlAllocatorTest, GivenThrustAboveMaxWhenAllocatedThenRollPitchKeptAndThrustReduced) {
  const Vector3 torque(0.3, -0.2, 0.0);
  const double thrust = 1.3 * allocator_.maxThrust();
  const AllocationResult result = allocator_.allocate(torque, thrust);
  EXPECT_TRUE(result.saturated);
  const Eigen::Vector4d got = produced(allocator_, result);
  EXPECT_NEAR(got[0], torque.x(), 1e-6 * std::abs(torque.x()));
  EXPECT_NEAR(got[1], torque.y(), 1e-6 * std::abs(torque.y()));
  EXPECT_LT(got[3], allocator_.maxThrust());
  EXPECT_GT(got[3], 0.9 * allocator_.maxThrust());
  const double fastest = *std::max_element(result.rotor_speeds.begin(), result.rotor_speeds.end());
  EXPECT_NEAR(fastest, airframe_.max_rotor_speed, 1e-6);
}

TEST_F(ControlAllocatorTest, GivenImpossibleRollPitchWhenAllocatedThenScaledWithDirectionKept) {
  const Vector3 torque(20.0, 10.0, 0.0);
  const AllocationResult result = allocator_.allocate(torque, kHoverThrust);
  EXPECT_TRUE(result.saturated);
  const Eigen::Vector4d got = produced(allocator_, result);
  EXPECT_GT(got[0], 0.0);
  EXPECT_LT(got[0], torque.x());
  EXPECT_NEAR(got[0] / got[1], 2.0, 1e-6);
  for (const double speed : result.rotor_speeds) EXPECT_LE(speed, airframe_.max_rotor_speed + 1e-9);
}

TEST_F(ControlAllocatorTest, GivenNonFiniteInputWhenAllocatedThenAllRotorsAtMinimumAndSaturated) {
  AirframeParameters airframe = airframe_;
  airframe.min_rotor_speed = 100.0;  // make "minimum" distinguishable from zero
  const ControlAllocator allocator(airframe);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const AllocationResult results[] = {allocator.allocate(Vector3(nan, 0.0, 0.0), kHoverThrust),
                                      allocator.allocate(Vector3(0.0, 0.0, inf), kHoverThrust),
                                      allocator.allocate(Vector3::Zero(), nan)};
  for (const AllocationResult& result : results) {
    EXPECT_TRUE(result.saturated);
    ASSERT_EQ(result.rotor_speeds.size(), 4u);
    for (const double speed : result.rotor_speeds) EXPECT_DOUBLE_EQ(speed, 100.0);
    EXPECT_TRUE(result.achieved.allFinite());
  }
}

}  // namespace
}  // namespace bondline::control
