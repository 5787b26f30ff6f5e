#include "bondline/agents/contact/contact_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "bondline/core/units.hpp"

namespace bondline::control {
namespace {

constexpr double kSamplePeriod = 0.002;  // s: the wrist sensor's 500 Hz

// The tool points up the inward normal of a girder's underside, 68 degrees
// above the horizontal; hovering free, the sensor reads only what holds the
// tool up, and most of that lies along the normal.
class ContactControllerZeroTest : public ::testing::Test {
 protected:
  ContactControllerZeroTest() { controller_.setContactNormal(inward_); }

  void absorbWeight(double duration_s) {
    const int samples = static_cast<int>(std::lround(duration_s / kSamplePeriod));
    for (int i = 0; i < samples; ++i) {
      ForceTorqueSample sample;
      time_s_ += kSamplePeriod;
      sample.time_s = time_s_;
      sample.force_tool = tool_.conjugate() * Vector3(0.0, 0.0, tool_weight_n_);
      controller_.absorbForce(sample, tool_);
    }
  }
  double normalForce() const { return controller_.measuredForce().dot(inward_); }

  const double angle_ = 68.0 * kPi / 180.0;
  const Vector3 inward_{std::cos(angle_), 0.0, std::sin(angle_)};
  const Quaternion tool_{Eigen::AngleAxisd(angle_, -Vector3::UnitY())};
  const double tool_weight_n_ = 0.9;
  ContactController controller_{ArmParameters{}, ContactParameters{}};
  double time_s_ = 0.0;
};

TEST_F(ContactControllerZeroTest, GivenTheToolWeightAlongTheNormalWhenZeroedThenTheForceReadsZeroBeforeTheNextSample) {
  absorbWeight(1.0);
  // More than the skills' 0.5 N contact threshold: left in place, it is a false contact.
  ASSERT_NEAR(normalForce(), tool_weight_n_ * std::sin(angle_), 1e-6);

  controller_.zeroForceSensor();

  EXPECT_NEAR(controller_.measuredForce().norm(), 0.0, 1e-9);
}

TEST_F(ContactControllerZeroTest, GivenAZeroedSensorWhenTheSameReadingGoesOnThenTheForceStaysZero) {
  absorbWeight(1.0);
  controller_.zeroForceSensor();
  absorbWeight(0.5);
  EXPECT_NEAR(controller_.measuredForce().norm(), 0.0, 1e-9);
}

TEST(ContactControllerZero, GivenNoSampleYetWhenZeroedThenNothingChanges) {
  ContactController controller{ArmParameters{}, ContactParameters{}};
  controller.zeroForceSensor();
  EXPECT_EQ(controller.measuredForce(), Vector3::Zero());
}

// GIVEN a press whose surface is not there (the sensor reads nothing while
// the reference asks for 5 N) WHEN the impedance keeps driving the tool deeper
// THEN the commanded point stops max_press_depth_m past the planned one and
// says so; with no limit it runs on (the runaway the limit exists for).
TEST(ContactControllerPressLimit, GivenNoForceWhilePressingThenTheCommandStopsAtTheDepthLimit) {
  const Vector3 inward = Vector3::UnitX();
  const Vector3 planned(6.0, 0.0, 3.0);
  const Vector3 reference = 5.0 * inward;
  const Vector3 joints(0.0, 0.3, -0.3);
  const Quaternion level = Quaternion::Identity();
  const auto press = [&](double limit_m, double seconds) {
    ContactParameters parameters;
    parameters.max_press_depth_m = limit_m;
    ContactController controller{ArmParameters{}, parameters};
    controller.setContactNormal(inward);
    ContactControlOutput last;
    double deepest = 0.0;
    const int updates = static_cast<int>(std::lround(seconds / 0.01));
    for (int i = 0; i < updates; ++i) {
      const auto output = controller.update(planned, reference, 0.5, planned - Vector3(0.6, 0.0, 0.0), joints, level, 0.01);
      EXPECT_TRUE(output.ok()) << output.message();
      if (!output.ok()) break;
      last = output.value();
      deepest = std::max(deepest, (last.commanded_end_effector - planned).dot(inward));
    }
    return std::pair{last, deepest};
  };
  const auto [limited, limited_deepest] = press(0.25, 20.0);
  EXPECT_TRUE(limited.press_limited);
  EXPECT_NEAR(limited_deepest, 0.25, 1e-9);
  const auto [unlimited, unlimited_deepest] = press(1e6, 20.0);
  EXPECT_FALSE(unlimited.press_limited);
  EXPECT_GT(unlimited_deepest, 1.0) << "without the limit the press runs on";
}

}  // namespace
}  // namespace bondline::control
