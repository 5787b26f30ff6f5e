#include "bondline/sim/motor_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace bondline::sim {
namespace {

TEST(MotorModelTest, GivenStepUpWhenOneTimeConstantPassesThenSpeedReaches63Percent) {
  MotorModel motor(0.0125, 0.025, 1475.0);
  for (int i = 0; i < 125; ++i) motor.update(1000.0, 0.0001);
  EXPECT_NEAR(motor.speed(), 1000.0 * (1.0 - std::exp(-1.0)), 1e-6);
}

TEST(MotorModelTest, GivenStepDownThenTheSlowerConstantApplies) {
  MotorModel motor(0.0125, 0.025, 1475.0);
  motor.reset(1000.0);
  for (int i = 0; i < 25; ++i) motor.update(0.0, 0.001);
  EXPECT_NEAR(motor.speed(), 1000.0 * std::exp(-1.0), 1e-6);
}

TEST(MotorModelTest, GivenCommandsOutsideRangeThenSpeedSaturates) {
  MotorModel motor(0.0125, 0.025, 1475.0);
  for (int i = 0; i < 1000; ++i) motor.update(5000.0, 0.001);
  EXPECT_NEAR(motor.speed(), 1475.0, 1e-6);
  for (int i = 0; i < 1000; ++i) motor.update(-50.0, 0.001);
  EXPECT_NEAR(motor.speed(), 0.0, 1e-6);
  motor.update(std::nan(""), 0.001);
  EXPECT_TRUE(std::isfinite(motor.speed()));
}

}  // namespace
}  // namespace bondline::sim
