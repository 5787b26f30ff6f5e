#include "bondline/agents/control/joint_servo_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "bondline/core/vehicle_parameters.hpp"

namespace bondline::control {
namespace {

constexpr double kDt = 0.002;  // 500 Hz servo loop

class JointServoControllerTest : public ::testing::Test {
 protected:
  JointServoParameters parameters_ = ControllerParameters{}.joint_servo;
  Vector3 limits_ = ArmParameters{}.joint_max_torque;
  JointServoController servo_{parameters_, limits_};
};

TEST_F(JointServoControllerTest, GivenOnSetpointAtRestWhenUpdatedThenZeroTorque) {
  const Vector3 pose(0.3, -0.2, 0.1);
  const Result<Vector3, ControlCode> result = servo_.update(pose, Vector3::Zero(), pose, kDt);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result.value(), Vector3::Zero());
}

TEST_F(JointServoControllerTest, GivenPositionErrorWhenUpdatedThenTorqueHasErrorSign) {
  const Vector3 error(0.02, -0.03, 0.05);
  const Result<Vector3, ControlCode> result = servo_.update(Vector3::Zero(), Vector3::Zero(), error, kDt);
  ASSERT_TRUE(result.ok());
  for (int joint = 0; joint < 3; ++joint) {
    const double expected =
        (parameters_.proportional_gain[joint] + parameters_.integral_gain[joint] * kDt) * error[joint];
    EXPECT_NEAR(result.value()[joint], expected, 1e-12) << "joint " << joint;
    EXPECT_GT(result.value()[joint] * error[joint], 0.0);
  }
}

TEST_F(JointServoControllerTest, GivenLargeErrorWhenUpdatedThenTorqueClampedToServoLimit) {
  const Result<Vector3, ControlCode> positive = servo_.update(Vector3::Zero(), Vector3::Zero(), Vector3(2.0, 2.0, 2.0), kDt);
  ASSERT_TRUE(positive.ok());
  for (int joint = 0; joint < 3; ++joint) EXPECT_DOUBLE_EQ(positive.value()[joint], limits_[joint]);
  servo_.reset();
  const Result<Vector3, ControlCode> negative =
      servo_.update(Vector3::Zero(), Vector3::Zero(), Vector3(-2.0, -2.0, -2.0), kDt);
  for (int joint = 0; joint < 3; ++joint) EXPECT_DOUBLE_EQ(negative.value()[joint], -limits_[joint]);
}

TEST_F(JointServoControllerTest, GivenPersistentErrorWhenUpdatedThenIntegralBoundedByLimit) {
  // A torque limit above P + integral bound, so that the integral's own bound is what shows.
  JointServoController servo_(parameters_, Vector3::Constant(2.0 * parameters_.integral_limit + 1.0));
  const Vector3 error(0.01, -0.01, 0.01);
  Result<Vector3, ControlCode> result;
  Vector3 previous = servo_.update(Vector3::Zero(), Vector3::Zero(), error, kDt).value();
  for (int step = 0; step < 10000; ++step) {  // 20 s: far longer than the integral needs to saturate
    result = servo_.update(Vector3::Zero(), Vector3::Zero(), error, kDt);
    ASSERT_TRUE(result.ok());
    for (int joint = 0; joint < 3; ++joint) EXPECT_GE(result.value()[joint] * error[joint], previous[joint] * error[joint]);
    previous = result.value();
  }
  for (int joint = 0; joint < 3; ++joint) {
    const double expected =
        parameters_.proportional_gain[joint] * error[joint] + std::copysign(parameters_.integral_limit, error[joint]);
    EXPECT_NEAR(result.value()[joint], expected, 1e-12) << "joint " << joint;
  }
}

TEST_F(JointServoControllerTest, GivenWoundUpIntegralWhenResetThenBehavesLikeNewController) {
  for (int step = 0; step < 500; ++step) {
    ASSERT_TRUE(servo_.update(Vector3::Zero(), Vector3::Zero(), Vector3(0.1, 0.1, 0.1), kDt).ok());
  }
  servo_.reset();
  const Vector3 pose(0.1, 0.2, 0.3);
  const Result<Vector3, ControlCode> result = servo_.update(pose, Vector3::Zero(), pose, kDt);
  EXPECT_NEAR(result.value().norm(), 0.0, 1e-15);
}

TEST_F(JointServoControllerTest, GivenMovingJointOnSetpointWhenUpdatedThenDerivativeOpposesMotion) {
  const Vector3 velocity(1.0, -2.0, 0.5);
  const Result<Vector3, ControlCode> result = servo_.update(Vector3::Zero(), velocity, Vector3::Zero(), kDt);
  ASSERT_TRUE(result.ok());
  for (int joint = 0; joint < 3; ++joint) {
    EXPECT_NEAR(result.value()[joint], -parameters_.derivative_gain[joint] * velocity[joint], 1e-12);
    EXPECT_LT(result.value()[joint] * velocity[joint], 0.0);
  }
}

TEST_F(JointServoControllerTest, GivenNonFiniteInputWhenUpdatedThenRejectedAndStateUnchanged) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  JointServoController twin(parameters_, limits_);
  const Vector3 error(0.05, 0.05, 0.05);
  for (int step = 0; step < 20; ++step) {
    ASSERT_TRUE(servo_.update(Vector3::Zero(), Vector3::Zero(), error, kDt).ok());
    ASSERT_TRUE(twin.update(Vector3::Zero(), Vector3::Zero(), error, kDt).ok());
  }
  const Result<Vector3, ControlCode> bad_position = servo_.update(Vector3(nan, 0, 0), Vector3::Zero(), error, kDt);
  EXPECT_EQ(bad_position.code(), ControlCode::non_finite_input);
  EXPECT_EQ(bad_position.value(), Vector3::Zero());
  EXPECT_EQ(servo_.update(Vector3::Zero(), Vector3(0, nan, 0), error, kDt).code(), ControlCode::non_finite_input);
  EXPECT_EQ(servo_.update(Vector3::Zero(), Vector3::Zero(), Vector3(0, 0, std::numeric_limits<double>::infinity()), kDt)
                .code(),
            ControlCode::non_finite_input);
  EXPECT_EQ(servo_.update(Vector3::Zero(), Vector3::Zero(), error, 0.0).code(), ControlCode::non_positive_dt);
  EXPECT_EQ(servo_.update(Vector3::Zero(), Vector3::Zero(), error, -kDt).code(), ControlCode::non_positive_dt);
  // The integral did not move: the next good step matches the twin that saw no bad input.
  EXPECT_TRUE(servo_.update(Vector3::Zero(), Vector3::Zero(), error, kDt)
                  .value().isApprox(twin.update(Vector3::Zero(), Vector3::Zero(), error, kDt).value(), 1e-15));
}

}  // namespace
}  // namespace bondline::control
