#include "bondline/agents/control/rate_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "bondline/core/vehicle_parameters.hpp"

namespace bondline::control {
namespace {

constexpr double kDt = 0.002;  // 500 Hz rate loop

class RateControllerTest : public ::testing::Test {
 protected:
  AttitudeControlParameters parameters_ = ControllerParameters{}.attitude;
  Vector3 inertia_ = AirframeParameters{}.inertia_diagonal;
  RateController controller_{parameters_, inertia_};
};

TEST_F(RateControllerTest, GivenLevelHoverWhenZeroErrorThenZeroTorque) {
  const Result<Vector3, ControlCode> result = controller_.update(Vector3::Zero(), Vector3::Zero(), kDt);
  ASSERT_TRUE(result.ok());
  EXPECT_NEAR(result.value().norm(), 0.0, 1e-15);
}

TEST_F(RateControllerTest, GivenSpinningBodyWhenZeroErrorThenOnlyGyroscopicTorque) {
  const Vector3 rate(0.5, -0.3, 0.2);
  const Result<Vector3, ControlCode> result = controller_.update(rate, rate, kDt);
  ASSERT_TRUE(result.ok());
  const Vector3 gyroscopic = rate.cross(inertia_.cwiseProduct(rate));
  EXPECT_GT(gyroscopic.norm(), 1e-4);  // the term is really exercised
  EXPECT_TRUE(result.value().isApprox(gyroscopic, 1e-12));
}

TEST_F(RateControllerTest, GivenLevelHoverWhenRateErrorThenTorqueOpposesError) {
  for (int axis = 0; axis < 3; ++axis) {
    for (const double error : {0.4, -0.4}) {
      RateController controller(parameters_, inertia_);
      Vector3 setpoint = Vector3::Zero();
      setpoint[axis] = error;
      const Result<Vector3, ControlCode> result = controller.update(Vector3::Zero(), setpoint, kDt);
      ASSERT_TRUE(result.ok());
      // The integral is updated before it is applied, so the first step carries one increment of it.
      const double expected =
          inertia_[axis] * (parameters_.rate_gain[axis] + parameters_.rate_integral_gain[axis] * kDt) * error;
      EXPECT_NEAR(result.value()[axis], expected, 1e-12 * std::abs(expected)) << "axis " << axis;
      EXPECT_NEAR(result.value()[axis], inertia_[axis] * parameters_.rate_gain[axis] * error,
                  1e-3 * std::abs(expected));
      EXPECT_GT(result.value()[axis] * error, 0.0);
      for (int other = 0; other < 3; ++other) {
        if (other != axis) {
          EXPECT_NEAR(result.value()[other], 0.0, 1e-15);
        }
      }
    }
  }
}

TEST_F(RateControllerTest, GivenPersistentErrorWhenUpdatedThenIntegralGrowsAndIsBounded) {
  const Vector3 setpoint(1.0, -1.0, 1.0);
  Vector3 previous = Vector3::Zero();
  for (int step = 0; step < 2000; ++step) {
    ASSERT_TRUE(controller_.update(Vector3::Zero(), setpoint, kDt).ok());
    const Vector3& integral = controller_.integral();
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_GE(integral[axis] * setpoint[axis], previous[axis] * setpoint[axis]);
      EXPECT_LE(std::abs(integral[axis]), parameters_.rate_integral_limit);
    }
    previous = integral;
  }
  // One step adds gain * error * dt until the limit.
  EXPECT_DOUBLE_EQ(controller_.integral().x(), parameters_.rate_integral_limit);
  EXPECT_DOUBLE_EQ(controller_.integral().y(), -parameters_.rate_integral_limit);
  EXPECT_DOUBLE_EQ(controller_.integral().z(), parameters_.rate_integral_limit);
}

TEST_F(RateControllerTest, GivenOneStepWhenUpdatedThenIntegralIsGainTimesErrorTimesDt) {
  ASSERT_TRUE(controller_.update(Vector3::Zero(), Vector3(0.5, 0.0, -0.25), kDt).ok());
  EXPECT_NEAR(controller_.integral().x(), parameters_.rate_integral_gain.x() * 0.5 * kDt, 1e-15);
  EXPECT_NEAR(controller_.integral().y(), 0.0, 1e-15);
  EXPECT_NEAR(controller_.integral().z(), parameters_.rate_integral_gain.z() * -0.25 * kDt, 1e-15);
}

TEST_F(RateControllerTest, GivenWoundUpIntegralWhenResetThenIntegralCleared) {
  for (int step = 0; step < 100; ++step) {
    ASSERT_TRUE(controller_.update(Vector3(0.1, 0.2, 0.0), Vector3(1, 1, 1), kDt).ok());
  }
  ASSERT_GT(controller_.integral().norm(), 0.1);
  controller_.reset();
  EXPECT_EQ(controller_.integral(), Vector3::Zero());
  // No memory of the previous rate either: the next step equals that of a fresh controller.
  RateController fresh(parameters_, inertia_);
  const Vector3 rate(0.7, -0.4, 0.1);
  const Vector3 setpoint(0.2, 0.3, -0.1);
  EXPECT_TRUE(controller_.update(rate, setpoint, kDt).value().isApprox(fresh.update(rate, setpoint, kDt).value(), 1e-12));
}

TEST_F(RateControllerTest, GivenRateIncreasingWhenUpdatedThenDerivativeOpposesMotion) {
  ASSERT_TRUE(controller_.update(Vector3::Zero(), Vector3::Zero(), kDt).ok());
  const Vector3 rate(0.01, 0.0, 0.0);
  const Result<Vector3, ControlCode> result = controller_.update(rate, rate, kDt);
  ASSERT_TRUE(result.ok());
  // Zero error, so only the derivative on the measurement (and a negligible gyroscopic term) acts.
  const double expected = -inertia_.x() * parameters_.rate_derivative_gain.x() * rate.x() / kDt;
  EXPECT_NEAR(result.value().x(), expected, 1e-12);
  EXPECT_LT(result.value().x(), 0.0);
}

TEST_F(RateControllerTest, GivenSteadyRateWhenSetpointStepsThenNoDerivativeKick) {
  const Vector3 rate(0.1, 0.0, 0.0);
  ASSERT_TRUE(controller_.update(rate, rate, kDt).ok());
  const Vector3 setpoint(1.1, 0.0, 0.0);
  const Result<Vector3, ControlCode> result = controller_.update(rate, setpoint, kDt);
  const double expected = inertia_.x() * (parameters_.rate_gain.x() * 1.0 + controller_.integral().x());
  EXPECT_NEAR(result.value().x(), expected, 1e-12);
}

TEST_F(RateControllerTest, GivenNonFiniteInputWhenUpdatedThenRejectedAndStateUnchanged) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  RateController twin(parameters_, inertia_);
  for (int step = 0; step < 10; ++step) {
    ASSERT_TRUE(controller_.update(Vector3(0.1, 0.0, 0.0), Vector3(0.5, 0.5, 0.5), kDt).ok());
    ASSERT_TRUE(twin.update(Vector3(0.1, 0.0, 0.0), Vector3(0.5, 0.5, 0.5), kDt).ok());
  }
  const Vector3 integral_before = controller_.integral();
  const Result<Vector3, ControlCode> bad_rate = controller_.update(Vector3(nan, 0.0, 0.0), Vector3::Zero(), kDt);
  EXPECT_EQ(bad_rate.code(), ControlCode::non_finite_input);
  EXPECT_FALSE(bad_rate.ok());
  const Result<Vector3, ControlCode> bad_setpoint = controller_.update(Vector3::Zero(), Vector3(0.0, inf, 0.0), kDt);
  EXPECT_EQ(bad_setpoint.code(), ControlCode::non_finite_input);
  EXPECT_EQ(controller_.integral(), integral_before);
  // The derivative memory is untouched too: the next good step matches a controller that never saw NaN.
  const Vector3 rate(0.3, 0.0, -0.1);
  EXPECT_TRUE(controller_.update(rate, Vector3::Zero(), kDt).value().isApprox(twin.update(rate, Vector3::Zero(), kDt).value(),
                                                                              1e-12));
}

TEST_F(RateControllerTest, GivenNonPositiveDtWhenUpdatedThenRejectedAndIntegratorUnchanged) {
  ASSERT_TRUE(controller_.update(Vector3::Zero(), Vector3(1.0, 1.0, 1.0), kDt).ok());
  const Vector3 integral_before = controller_.integral();
  for (const double dt : {0.0, -0.002}) {
    const Result<Vector3, ControlCode> result = controller_.update(Vector3::Zero(), Vector3(1.0, 1.0, 1.0), dt);
    EXPECT_EQ(result.code(), ControlCode::non_positive_dt) << "dt " << dt;
    EXPECT_EQ(controller_.integral(), integral_before);
  }
  EXPECT_FALSE(controller_.update(Vector3::Zero(), Vector3::Zero(), std::numeric_limits<double>::quiet_NaN()).ok());
  EXPECT_EQ(controller_.integral(), integral_before);
}

}  // namespace
}  // namespace bondline::control
