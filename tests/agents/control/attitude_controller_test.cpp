#include "bondline/agents/control/attitude_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "bondline/core/units.hpp"

namespace bondline::control {
namespace {

Quaternion aboutAxis(double angle, const Vector3& axis) { return Quaternion(Eigen::AngleAxisd(angle, axis)); }

class AttitudeControllerTest : public ::testing::Test {
 protected:
  AttitudeControlParameters parameters_ = ControllerParameters{}.attitude;
  AttitudeController controller_{parameters_};
};

TEST_F(AttitudeControllerTest, GivenIdentityWhenSetpointIdentityThenZeroRate) {
  const Result<Vector3, ControlCode> result = controller_.update(Quaternion::Identity(), Quaternion::Identity());
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result.value(), Vector3::Zero());
}

TEST_F(AttitudeControllerTest, GivenAttitudeOnSetpointWhenUpdatedThenZeroRate) {
  const Quaternion attitude = quaternionFromEuler(0.2, -0.3, 1.4);
  const Result<Vector3, ControlCode> result = controller_.update(attitude, attitude);
  ASSERT_TRUE(result.ok());
  EXPECT_NEAR(result.value().norm(), 0.0, 1e-12);
}

TEST_F(AttitudeControllerTest, GivenLevelWhenSmallRollErrorThenRollRateProportional) {
  for (const double error : {0.1, -0.1}) {
    const Result<Vector3, ControlCode> result = controller_.update(Quaternion::Identity(), aboutAxis(error, Vector3::UnitX()));
    ASSERT_TRUE(result.ok());
    EXPECT_NEAR(result.value().x(), 2.0 * parameters_.attitude_gain.x() * std::sin(error / 2.0), 1e-12);
    EXPECT_NEAR(result.value().x(), parameters_.attitude_gain.x() * error, 1e-3);
    EXPECT_GT(result.value().x() * error, 0.0);
    EXPECT_NEAR(result.value().y(), 0.0, 1e-12);
    EXPECT_NEAR(result.value().z(), 0.0, 1e-12);
  }
}

TEST_F(AttitudeControllerTest, GivenLevelWhenSmallPitchOrYawErrorThenThatAxisRate) {
  for (int axis = 1; axis < 3; ++axis) {
    const Vector3 unit = Vector3::Unit(axis);
    const Result<Vector3, ControlCode> result = controller_.update(Quaternion::Identity(), aboutAxis(-0.05, unit));
    ASSERT_TRUE(result.ok());
    EXPECT_NEAR(result.value()[axis], 2.0 * parameters_.attitude_gain[axis] * std::sin(-0.025), 1e-12);
    EXPECT_NEAR((result.value() - result.value()[axis] * unit).norm(), 0.0, 1e-12);
  }
}

TEST_F(AttitudeControllerTest, GivenYawedVehicleWhenRollErrorInBodyFrameThenBodyRollRate) {
  // The error is expressed in the body frame: heading must not leak into roll/pitch.
  const Quaternion attitude = aboutAxis(kPi / 2.0, Vector3::UnitZ());
  const Quaternion setpoint = attitude * aboutAxis(0.1, Vector3::UnitX());
  const Result<Vector3, ControlCode> result = controller_.update(attitude, setpoint);
  ASSERT_TRUE(result.ok());
  EXPECT_NEAR(result.value().x(), 2.0 * parameters_.attitude_gain.x() * std::sin(0.05), 1e-12);
  EXPECT_NEAR(result.value().y(), 0.0, 1e-12);
  EXPECT_NEAR(result.value().z(), 0.0, 1e-12);
}

TEST_F(AttitudeControllerTest, GivenLargeErrorWhenUpdatedThenRateSaturatesAtMaxRate) {
  const Result<Vector3, ControlCode> roll = controller_.update(Quaternion::Identity(), aboutAxis(1.5, Vector3::UnitX()));
  ASSERT_TRUE(roll.ok());
  EXPECT_DOUBLE_EQ(roll.value().x(), parameters_.max_rate.x());
  const Result<Vector3, ControlCode> pitch = controller_.update(Quaternion::Identity(), aboutAxis(-1.5, Vector3::UnitY()));
  EXPECT_DOUBLE_EQ(pitch.value().y(), -parameters_.max_rate.y());
  const Result<Vector3, ControlCode> yaw = controller_.update(Quaternion::Identity(), aboutAxis(2.5, Vector3::UnitZ()));
  EXPECT_DOUBLE_EQ(yaw.value().z(), parameters_.max_rate.z());
  // Any attitude error: every axis within its limit.
  const Result<Vector3, ControlCode> mixed =
      controller_.update(quaternionFromEuler(-1.0, 0.5, 2.0), quaternionFromEuler(1.2, -0.7, -2.5));
  for (int axis = 0; axis < 3; ++axis) EXPECT_LE(std::abs(mixed.value()[axis]), parameters_.max_rate[axis]);
}

TEST_F(AttitudeControllerTest, GivenNegatedSetpointQuaternionWhenUpdatedThenSameRate) {
  const Quaternion attitude = quaternionFromEuler(0.1, 0.05, 0.3);
  const Quaternion setpoint = quaternionFromEuler(-0.1, 0.15, 0.6);
  Quaternion negated = setpoint;
  negated.coeffs() *= -1.0;
  const Vector3 direct = controller_.update(attitude, setpoint).value();
  EXPECT_GT(direct.norm(), 0.1);
  EXPECT_TRUE(controller_.update(attitude, negated).value().isApprox(direct, 1e-12));
  Quaternion negated_attitude = attitude;
  negated_attitude.coeffs() *= -1.0;
  EXPECT_TRUE(controller_.update(negated_attitude, setpoint).value().isApprox(direct, 1e-12));
}

TEST_F(AttitudeControllerTest, GivenErrorBeyondHalfTurnWhenUpdatedThenTurnsTheShortWay) {
  // 350 degrees of yaw is 10 degrees the other way.
  const Result<Vector3, ControlCode> result =
      controller_.update(Quaternion::Identity(), aboutAxis(350.0 * kPi / 180.0, Vector3::UnitZ()));
  ASSERT_TRUE(result.ok());
  EXPECT_NEAR(result.value().z(), 2.0 * parameters_.attitude_gain.z() * std::sin(-5.0 * kPi / 180.0), 1e-12);
  EXPECT_LT(result.value().z(), 0.0);
}

TEST_F(AttitudeControllerTest, GivenUnnormalisedQuaternionsWhenUpdatedThenSameAsNormalised) {
  const Quaternion attitude = quaternionFromEuler(0.1, 0.0, 0.0);
  const Quaternion setpoint = quaternionFromEuler(0.0, 0.2, 0.1);
  Quaternion scaled_setpoint = setpoint;
  scaled_setpoint.coeffs() *= 3.0;
  Quaternion scaled_attitude = attitude;
  scaled_attitude.coeffs() *= 0.5;
  EXPECT_TRUE(controller_.update(scaled_attitude, scaled_setpoint)
                  .value().isApprox(controller_.update(attitude, setpoint).value(), 1e-12));
}

TEST_F(AttitudeControllerTest, GivenNonFiniteOrZeroQuaternionWhenUpdatedThenRejected) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Quaternion bad(nan, 0.0, 0.0, 0.0);
  const Result<Vector3, ControlCode> bad_attitude = controller_.update(bad, Quaternion::Identity());
  EXPECT_EQ(bad_attitude.code(), ControlCode::non_finite_input);
  EXPECT_EQ(bad_attitude.value(), Vector3::Zero());
  EXPECT_EQ(controller_.update(Quaternion::Identity(), bad).code(), ControlCode::non_finite_input);
  const Quaternion infinite(1.0, std::numeric_limits<double>::infinity(), 0.0, 0.0);
  EXPECT_EQ(controller_.update(Quaternion::Identity(), infinite).code(), ControlCode::non_finite_input);
  const Quaternion zero(0.0, 0.0, 0.0, 0.0);
  EXPECT_EQ(controller_.update(zero, Quaternion::Identity()).code(), ControlCode::non_finite_input);
}

}  // namespace
}  // namespace bondline::control
