// From a desired acceleration and heading to collective thrust and attitude
// (agents/control/thrust_attitude_mapping.hpp). The expected values are worked
// out by hand from the mapping's definition: body z along the specific force
// a + g e_z, tilt limited keeping its vertical part, heading about body z,
// thrust the specific force times mass projected on the current body z.
#include "bondline/agents/control/thrust_attitude_mapping.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace bondline::control {
namespace {

constexpr double kMass = 2.0;        // kg
constexpr double kMaxThrust = 40.0;  // N, all rotors at full speed
constexpr double kGravity = 9.81;

Quaternion about(double angle, const Vector3& axis) { return Quaternion(Eigen::AngleAxisd(angle, axis)); }

class ThrustAttitudeMappingTest : public ::testing::Test {
 protected:
  PositionControlParameters parameters_ = defaults();  // max_tilt 0.6 rad, thrust 10-90 % of the maximum
  ThrustAttitudeMapping mapping_{parameters_, kMass, kMaxThrust, kGravity};

  static PositionControlParameters defaults() { return PositionControlParameters{}; }

  ThrustAttitudeSetpoint map(const Quaternion& attitude, const Vector3& acceleration, double yaw) const {
    const Result<ThrustAttitudeSetpoint, ControlCode> result = mapping_.update(attitude, acceleration, yaw);
    EXPECT_TRUE(result.ok()) << result.message();
    return result.value();
  }
};

TEST_F(ThrustAttitudeMappingTest, GivenNoAccelerationWhenLevelThenLevelAttitudeAndTheWeightAsThrust) {
  const ThrustAttitudeSetpoint setpoint = map(Quaternion::Identity(), Vector3::Zero(), 0.0);
  EXPECT_NEAR(setpoint.attitude.angularDistance(Quaternion::Identity()), 0.0, 1e-12);
  EXPECT_NEAR(setpoint.thrust, kMass * kGravity, 1e-12);  // 19.62 N
}

TEST_F(ThrustAttitudeMappingTest, GivenAHeadingThenTheAttitudeIsThatYawAboutTheVertical) {
  const ThrustAttitudeSetpoint setpoint = map(Quaternion::Identity(), Vector3::Zero(), 0.7);
  EXPECT_NEAR(setpoint.attitude.angularDistance(about(0.7, Vector3::UnitZ())), 0.0, 1e-12);
  EXPECT_NEAR(setpoint.thrust, kMass * kGravity, 1e-12);
}

TEST_F(ThrustAttitudeMappingTest, GivenAForwardAccelerationThenPitchedByItsAngleAndThrustProjectedOnTheCurrentAxis) {
  // a = (1, 0, 0): specific force (1, 0, g), a tilt of atan(1/g) = 0.1016 rad
  // about +y (body z leans towards +x).
  const double tilt = std::atan2(1.0, kGravity);
  const ThrustAttitudeSetpoint from_level = map(Quaternion::Identity(), Vector3(1.0, 0.0, 0.0), 0.0);
  EXPECT_NEAR(from_level.attitude.angularDistance(about(tilt, Vector3::UnitY())), 0.0, 1e-12);
  // Still level: only the vertical part of the specific force is along body z.
  EXPECT_NEAR(from_level.thrust, kMass * kGravity, 1e-12);
  // Already at the tilt: all of it, m sqrt(1 + g^2) = 19.7217 N.
  const ThrustAttitudeSetpoint tilted = map(about(tilt, Vector3::UnitY()), Vector3(1.0, 0.0, 0.0), 0.0);
  EXPECT_NEAR(tilted.thrust, kMass * std::sqrt(1.0 + kGravity * kGravity), 1e-12);
}

TEST_F(ThrustAttitudeMappingTest, GivenAnAccelerationAlongTheHeadingThenYawThenPitchAndBodyXAlongTheHeading) {
  const double yaw = M_PI / 2.0;
  const double tilt = std::atan2(1.0, kGravity);
  const ThrustAttitudeSetpoint setpoint = map(Quaternion::Identity(), Vector3(0.0, 1.0, 0.0), yaw);
  const Quaternion expected = about(yaw, Vector3::UnitZ()) * about(tilt, Vector3::UnitY());
  EXPECT_NEAR(setpoint.attitude.angularDistance(expected), 0.0, 1e-12);
  const Vector3 body_x = setpoint.attitude * Vector3::UnitX();
  EXPECT_NEAR((body_x - Vector3(0.0, std::cos(tilt), -std::sin(tilt))).norm(), 0.0, 1e-12);
}

TEST_F(ThrustAttitudeMappingTest, GivenMoreHorizontalAccelerationThanTheTiltAllowsThenTiltIsMaxTiltAndTheVerticalPartKept) {
  // 20 m/s^2 sideways needs atan(20/g) = 1.11 rad; the limit is 0.6 rad.
  const ThrustAttitudeSetpoint setpoint = map(Quaternion::Identity(), Vector3(20.0, 0.0, 0.0), 0.0);
  EXPECT_NEAR(setpoint.attitude.angularDistance(about(parameters_.max_tilt, Vector3::UnitY())), 0.0, 1e-12);
  // At that attitude the thrust holds altitude: m g / cos(max_tilt) = 23.78 N.
  const ThrustAttitudeSetpoint at_tilt = map(setpoint.attitude, Vector3(20.0, 0.0, 0.0), 0.0);
  EXPECT_NEAR(at_tilt.thrust, kMass * kGravity / std::cos(parameters_.max_tilt), 1e-9);
}

TEST_F(ThrustAttitudeMappingTest, GivenADownwardDemandBeyondFreeFallThenBodyZStaysUpAndThrustIsTheMinimum) {
  // a = -2 g: the specific force is floored at 0.1 g up (1.962 N at 2 kg),
  // below the 10 % minimum of 40 N.
  const ThrustAttitudeSetpoint setpoint = map(Quaternion::Identity(), Vector3(0.0, 0.0, -2.0 * kGravity), 0.0);
  EXPECT_NEAR(setpoint.attitude.angularDistance(Quaternion::Identity()), 0.0, 1e-12);
  EXPECT_NEAR(setpoint.thrust, parameters_.min_thrust_fraction * kMaxThrust, 1e-12);  // 4 N
}

TEST_F(ThrustAttitudeMappingTest, GivenAClimbBeyondTheMaximumThenThrustIsCappedAtTheMaximumFraction) {
  // m (g + 20) = 59.6 N wanted; 90 % of 40 N = 36 N allowed.
  const ThrustAttitudeSetpoint setpoint = map(Quaternion::Identity(), Vector3(0.0, 0.0, 20.0), 0.0);
  EXPECT_NEAR(setpoint.thrust, parameters_.max_thrust_fraction * kMaxThrust, 1e-12);
}

TEST_F(ThrustAttitudeMappingTest, GivenTheMassChangedThenTheThrustScalesWithIt) {
  mapping_.setMass(2.5);
  EXPECT_EQ(mapping_.mass(), 2.5);
  EXPECT_NEAR(map(Quaternion::Identity(), Vector3(0.0, 0.0, 1.0), 0.0).thrust, 2.5 * (kGravity + 1.0), 1e-12);
}

TEST_F(ThrustAttitudeMappingTest, GivenANonFiniteInputThenRejectedWithItsCode) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(mapping_.update(Quaternion(nan, 0.0, 0.0, 0.0), Vector3::Zero(), 0.0).code(), ControlCode::non_finite_input);
  EXPECT_EQ(mapping_.update(Quaternion::Identity(), Vector3(0.0, nan, 0.0), 0.0).code(), ControlCode::non_finite_input);
  EXPECT_EQ(mapping_.update(Quaternion::Identity(), Vector3::Zero(), std::numeric_limits<double>::infinity()).code(),
            ControlCode::non_finite_input);
}

}  // namespace
}  // namespace bondline::control
