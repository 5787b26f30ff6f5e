#include "bondline/agents/control/position_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace bondline::control {
namespace {

constexpr double kDt = 0.01;  // 100 Hz position loop
const double kNan = std::numeric_limits<double>::quiet_NaN();

class PositionControllerTest : public ::testing::Test {
 protected:
  PositionControlParameters parameters_ = ControllerParameters{}.position;
  PositionController position_{parameters_};
  VelocityController velocity_{parameters_};
};

TEST_F(PositionControllerTest, GivenSmallPositionErrorWhenUpdatedThenVelocityIsGainTimesErrorPlusFeedforward) {
  TranslationalState state{Vector3(1.0, 2.0, 3.0), Vector3(0.3, 0.0, 0.0)};
  TranslationalSetpoint setpoint;
  setpoint.position = Vector3(1.2, 1.9, 3.1);
  setpoint.velocity = Vector3(0.5, -0.2, 0.1);
  const Result<Vector3, ControlCode> result = position_.update(state, setpoint);
  ASSERT_TRUE(result.ok());
  const Vector3 expected = setpoint.velocity + parameters_.position_gain.cwiseProduct(setpoint.position - state.position);
  EXPECT_TRUE(result.value().isApprox(expected, 1e-12));
  EXPECT_NEAR(result.value().x(), 0.5 + 1.8 * 0.2, 1e-12);
  EXPECT_NEAR(result.value().z(), 0.1 + 3.0 * 0.1, 1e-12);
}

TEST_F(PositionControllerTest, GivenOnSetpointWhenUpdatedThenOnlyFeedforward) {
  TranslationalSetpoint setpoint;
  setpoint.velocity = Vector3(1.0, 0.5, -0.5);
  const Result<Vector3, ControlCode> result = position_.update(TranslationalState{}, setpoint);
  EXPECT_TRUE(result.value().isApprox(setpoint.velocity, 1e-15));
}

TEST_F(PositionControllerTest, GivenLargeHorizontalErrorWhenUpdatedThenSpeedLimitedAndDirectionKept) {
  TranslationalSetpoint setpoint;
  setpoint.position = Vector3(30.0, -40.0, 0.0);
  const Vector3 velocity = position_.update(TranslationalState{}, setpoint).value();
  EXPECT_NEAR(velocity.head<2>().norm(), parameters_.max_horizontal_speed, 1e-12);
  EXPECT_NEAR(velocity.x() / velocity.y(), -0.75, 1e-12);
  EXPECT_GT(velocity.x(), 0.0);
  EXPECT_NEAR(velocity.z(), 0.0, 1e-15);
}

TEST_F(PositionControllerTest, GivenLargeVerticalErrorWhenUpdatedThenAscentAndDescentLimited) {
  TranslationalSetpoint up;
  up.position = Vector3(0.0, 0.0, 20.0);
  EXPECT_DOUBLE_EQ(position_.update(TranslationalState{}, up).value().z(), parameters_.max_ascent_speed);
  TranslationalSetpoint down;
  down.position = Vector3(0.0, 0.0, -20.0);
  EXPECT_DOUBLE_EQ(position_.update(TranslationalState{}, down).value().z(), -parameters_.max_descent_speed);
  // The vertical limit does not touch the horizontal part.
  down.position.x() = 0.5;
  EXPECT_NEAR(position_.update(TranslationalState{}, down).value().x(), 1.8 * 0.5, 1e-12);
}

TEST_F(PositionControllerTest, GivenNonFiniteInputWhenUpdatedThenRejected) {
  TranslationalSetpoint setpoint;
  setpoint.position.x() = kNan;
  EXPECT_EQ(position_.update(TranslationalState{}, setpoint).code(), ControlCode::non_finite_input);
  setpoint = TranslationalSetpoint{};
  setpoint.velocity.z() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(position_.update(TranslationalState{}, setpoint).code(), ControlCode::non_finite_input);
  TranslationalState state;
  state.velocity.y() = kNan;
  EXPECT_EQ(position_.update(state, TranslationalSetpoint{}).code(), ControlCode::non_finite_input);
  state = TranslationalState{};
  state.position.y() = kNan;
  const Result<Vector3, ControlCode> result = position_.update(state, TranslationalSetpoint{});
  EXPECT_EQ(result.code(), ControlCode::non_finite_input);
  EXPECT_EQ(result.value(), Vector3::Zero());
}

TEST_F(PositionControllerTest, GivenVelocityErrorWhenFirstStepThenPLawPlusFeedforwardPlusNoIntegral) {
  const Vector3 error(0.2, -0.1, 0.3);
  const Vector3 feedforward(0.5, 0.0, -0.5);
  const Result<Vector3, ControlCode> result = velocity_.update(Vector3::Zero(), error, feedforward, kDt);
  ASSERT_TRUE(result.ok());
  // The integral applied in this step is the one from before it (zero); the derivative has no history.
  EXPECT_TRUE(result.value().isApprox(feedforward + parameters_.velocity_gain.cwiseProduct(error), 1e-12));
  EXPECT_TRUE(velocity_.integral().isApprox(parameters_.velocity_integral_gain.cwiseProduct(error) * kDt, 1e-12));
}

TEST_F(PositionControllerTest, GivenPersistentSmallErrorWhenUpdatedThenIntegralGrowsToLimit) {
  const Vector3 setpoint(0.1, -0.1, 0.1);
  for (int step = 0; step < 5000; ++step) {
    ASSERT_TRUE(velocity_.update(Vector3::Zero(), setpoint, Vector3::Zero(), kDt).ok());
    for (int axis = 0; axis < 3; ++axis) EXPECT_LE(std::abs(velocity_.integral()[axis]), parameters_.integral_limit);
  }
  EXPECT_DOUBLE_EQ(velocity_.integral().x(), parameters_.integral_limit);
  EXPECT_DOUBLE_EQ(velocity_.integral().y(), -parameters_.integral_limit);
  EXPECT_DOUBLE_EQ(velocity_.integral().z(), parameters_.integral_limit);
  velocity_.reset();
  EXPECT_EQ(velocity_.integral(), Vector3::Zero());
}

TEST_F(PositionControllerTest, GivenSaturatedOutputWhenErrorPushesFurtherThenIntegralDoesNotWindUp) {
  const Vector3 setpoint(5.0, 0.0, -5.0);  // far beyond the acceleration limits
  for (int step = 0; step < 500; ++step) {
    const Result<Vector3, ControlCode> result = velocity_.update(Vector3::Zero(), setpoint, Vector3::Zero(), kDt);
    ASSERT_TRUE(result.ok());
    EXPECT_NEAR(result.value().x(), parameters_.max_horizontal_acceleration, 1e-12);
    EXPECT_NEAR(result.value().z(), -parameters_.max_vertical_acceleration, 1e-12);
  }
  EXPECT_EQ(velocity_.integral().x(), 0.0);
  EXPECT_EQ(velocity_.integral().z(), 0.0);
}

TEST_F(PositionControllerTest, GivenSaturatedOutputWhenErrorOpposesThenIntegralUnwinds) {
  for (int step = 0; step < 100; ++step) {
    ASSERT_TRUE(velocity_.update(Vector3::Zero(), Vector3(0.0, 0.0, 0.1), Vector3::Zero(), kDt).ok());
  }
  const double wound = velocity_.integral().z();
  ASSERT_GT(wound, 0.0);
  // Feed-forward saturates upward while the error points down: integrating reduces the push.
  const Result<Vector3, ControlCode> result =
      velocity_.update(Vector3(0.0, 0.0, 0.1), Vector3::Zero(), Vector3(0.0, 0.0, 20.0), kDt);
  EXPECT_DOUBLE_EQ(result.value().z(), parameters_.max_vertical_acceleration);
  EXPECT_LT(velocity_.integral().z(), wound);
}

TEST_F(PositionControllerTest, GivenLargeHorizontalErrorWhenUpdatedThenAccelerationLimitedAndDirectionKept) {
  const Vector3 acceleration = velocity_.update(Vector3::Zero(), Vector3(4.0, 3.0, 0.0), Vector3::Zero(), kDt).value();
  EXPECT_NEAR(acceleration.head<2>().norm(), parameters_.max_horizontal_acceleration, 1e-12);
  EXPECT_NEAR(acceleration.x() / acceleration.y(), 4.0 / 3.0, 1e-12);
  const Vector3 up = velocity_.update(Vector3::Zero(), Vector3::Zero(), Vector3(0.0, 0.0, 50.0), kDt).value();
  EXPECT_DOUBLE_EQ(up.z(), parameters_.max_vertical_acceleration);
}

TEST_F(PositionControllerTest, GivenNonFiniteOrBadDtWhenVelocityUpdatedThenRejectedAndStateUnchanged) {
  ASSERT_TRUE(velocity_.update(Vector3::Zero(), Vector3(0.1, 0.1, 0.1), Vector3::Zero(), kDt).ok());
  const Vector3 integral = velocity_.integral();
  EXPECT_EQ(velocity_.update(Vector3(kNan, 0, 0), Vector3::Zero(), Vector3::Zero(), kDt).code(),
            ControlCode::non_finite_input);
  EXPECT_EQ(velocity_.update(Vector3::Zero(), Vector3(0, kNan, 0), Vector3::Zero(), kDt).code(),
            ControlCode::non_finite_input);
  EXPECT_EQ(velocity_.update(Vector3::Zero(), Vector3::Zero(), Vector3(0, 0, kNan), kDt).code(),
            ControlCode::non_finite_input);
  EXPECT_EQ(velocity_.update(Vector3::Zero(), Vector3(1, 1, 1), Vector3::Zero(), 0.0).code(),
            ControlCode::non_positive_dt);
  EXPECT_EQ(velocity_.update(Vector3::Zero(), Vector3(1, 1, 1), Vector3::Zero(), -kDt).code(),
            ControlCode::non_positive_dt);
  EXPECT_EQ(velocity_.integral(), integral);
}

}  // namespace
}  // namespace bondline::control
