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

}  // namespace
}  // namespace bondline::control
