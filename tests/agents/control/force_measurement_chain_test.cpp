#include "bondline/agents/control/force_measurement_chain.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace bondline::control {
namespace {

constexpr double kDt = 0.001;  // the paper's 1 kHz F/T rate
const Quaternion kLevel = Quaternion::Identity();
constexpr double kQuarterTurn = std::numbers::pi / 2.0;

Quaternion about(const Vector3& axis, double angle) { return Quaternion(Eigen::AngleAxisd(angle, axis)); }

// Feeds the same reading `samples` times and returns the last output.
FilteredForce feed(ForceMeasurementChain& chain, const Vector3& force, int samples,
                   const Quaternion& orientation = kLevel) {
  Result<FilteredForce, ControlCode> result;
  for (int i = 0; i < samples; ++i) {
    result = chain.update(force, orientation, kDt);
    EXPECT_TRUE(result.ok());
  }
  return result.value();
}

class ForceMeasurementChainTest : public ::testing::Test {
 protected:
  ForceFilterParameters parameters_;  // reference: median 21, T = 50 ms, average 10
  ForceMeasurementChain chain_{parameters_};
};

TEST_F(ForceMeasurementChainTest, GivenConstantForceWhenFilteredThenOutputConvergesToIt) {
  const Vector3 force(3.0, -2.0, 7.5);
  const FilteredForce output = feed(chain_, force, 1000);  // 20 lag time constants
  EXPECT_NEAR((output.tool - force).norm(), 0.0, 1e-9);
  EXPECT_NEAR((output.world - force).norm(), 0.0, 1e-9);
}

TEST_F(ForceMeasurementChainTest, GivenSettledForceWhenSingleSample100NewtonSpikeThenOutputStaysWithinOnePercent) {
  const Vector3 base(4.0, -5.0, 10.0);
  feed(chain_, base, 500);
  const Vector3 spike = base + Vector3::Constant(100.0);
  double worst = 0.0;
  for (int i = 0; i < 200; ++i) {
    const Vector3 tool = chain_.update(i == 0 ? spike : base, kLevel, kDt).value().tool;
    worst = std::max(worst, (tool - base).cwiseQuotient(base).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 0.01);
}

TEST_F(ForceMeasurementChainTest, GivenStepWhenFilteredThenCrosses63PercentAfterLagPlusWindowDelays) {
  feed(chain_, Vector3::Zero(), 100);
  const double step = 10.0;
  // Output k samples after the step (k = 0 is the first sample at the new value).
  std::vector<double> response;
  for (int k = 0; k < 400; ++k) {
    response.push_back(chain_.update(Vector3(step, 0.0, 0.0), kLevel, kDt).value().tool.x());
  }

  // The median (21) holds the old value until 11 of its samples are new: it
  // flips at k = 10 and nothing passes before.
  for (int k = 0; k < 10; ++k) EXPECT_EQ(response[static_cast<std::size_t>(k)], 0.0) << "k = " << k;
  EXPECT_GT(response[10], 0.0);
  // The exact lag answers on the sample that brings the step, so it reaches
  // 1 - 1/e at k = 10 + 49; the 10-sample average delays by 4.5 samples more:
  // 63.2 % is crossed at k = 63.5, i.e. T + median delay (10 ms) + averaging
  // delay (4.5 ms) - 1 sample. Samples 63 and 64 bracket it; each sits half a
  // sample from the crossing, where the slope is 0.74 % of the step per
  // sample, and the average of an exponential is not exactly the delayed
  // exponential (curvature term w^2/(24 T^2) * 0.37 = 0.06 %): hence 0.5 %.
  const double target = (1.0 - std::exp(-1.0)) * step;
  EXPECT_LT(response[63], target);
  EXPECT_GT(response[64], target);
  EXPECT_NEAR(response[63], target, 0.005 * step);
  EXPECT_NEAR(response[64], target, 0.005 * step);
  // Same bookkeeping at three time constants (95 %): k = 10 + 149 + 4.5.
  EXPECT_NEAR(response[164], (1.0 - std::exp(-3.0)) * step, 0.005 * step);
  for (std::size_t k = 1; k < response.size(); ++k) EXPECT_GE(response[k], response[k - 1]);
  EXPECT_NEAR(response.back(), step, 1e-2);
}

TEST_F(ForceMeasurementChainTest, GivenYawedOrPitchedToolWhenFilteredThenWorldForceIsRotated) {
  const Vector3 along_tool_x(2.0, 0.0, 0.0);
  ForceMeasurementChain yawed(parameters_);
  const FilteredForce yaw_output = feed(yawed, along_tool_x, 50, about(Vector3::UnitZ(), kQuarterTurn));
  EXPECT_NEAR((yaw_output.world - Vector3(0.0, 2.0, 0.0)).norm(), 0.0, 1e-12);  // x turns to y (ENU, z up)
  EXPECT_NEAR((yaw_output.tool - along_tool_x).norm(), 0.0, 1e-12);

  ForceMeasurementChain pitched(parameters_);
  const FilteredForce pitch_output = feed(pitched, along_tool_x, 50, about(Vector3::UnitY(), kQuarterTurn));
  EXPECT_NEAR((pitch_output.world - Vector3(0.0, 0.0, -2.0)).norm(), 0.0, 1e-12);  // nose down: x to -z
}

TEST_F(ForceMeasurementChainTest, GivenNonUnitQuaternionWhenFilteredThenItIsNormalised) {
  const Quaternion scaled(3.0 * about(Vector3::UnitZ(), kQuarterTurn).coeffs());
  const FilteredForce output = feed(chain_, Vector3(1.0, 0.0, 0.0), 5, scaled);
  EXPECT_NEAR((output.world - Vector3(0.0, 1.0, 0.0)).norm(), 0.0, 1e-12);
}

TEST_F(ForceMeasurementChainTest, GivenConstantSensorOffsetWhenZeroedThenItIsRemovedWithoutTransient) {
  const Vector3 offset(0.5, -0.3, 1.2);
  feed(chain_, offset, 500);
  ASSERT_TRUE(chain_.zero());
  EXPECT_NEAR((chain_.offset() - offset).norm(), 0.0, 1e-9);
  // Still reading only the offset: no decaying step, zero from the first sample.
  for (int i = 0; i < 100; ++i) EXPECT_NEAR(chain_.update(offset, kLevel, kDt).value().tool.norm(), 0.0, 1e-9);
  // A real contact force on top of the offset is reported without it.
  const Vector3 contact(4.0, 0.0, -1.0);
  const FilteredForce output = feed(chain_, offset + contact, 2000);  // 40 T
  EXPECT_NEAR((output.tool - contact).norm(), 0.0, 1e-9);
  // A second zero() adds to the first.
  ASSERT_TRUE(chain_.zero());
  EXPECT_NEAR((chain_.offset() - (offset + contact)).norm(), 0.0, 1e-9);
}

TEST_F(ForceMeasurementChainTest, GivenAVibratingSensorWhenZeroedThenTheOutputStaysFilteredNotRaw) {
  // The airframe shakes the tool at 80 Hz by +-1 N around a 0.4 N offset.
  const auto raw = [](int i) { return Vector3(0.4 + std::sin(2.0 * 3.141592653589793 * 80.0 * kDt * i), 0.0, 0.0); };
  int i = 0;
  for (; i < 1000; ++i) ASSERT_TRUE(chain_.update(raw(i), kLevel, kDt).ok());
  const double filtered_before = std::abs(chain_.latest().tool.x() - 0.4);
  ASSERT_TRUE(chain_.zero());
  EXPECT_NEAR(chain_.latest().tool.norm(), 0.0, 1e-12);
  // Right after the zero the output stays as small as the filtered ripple was.
  double largest = 0.0;
  for (int k = 0; k < 50; ++k, ++i) largest = std::max(largest, std::abs(chain_.update(raw(i), kLevel, kDt).value().tool.x()));
  EXPECT_LT(largest, filtered_before + 0.05);
  EXPECT_LT(largest, 0.2);  // a restarted chain passes the first raw sample: up to 1 N
}

TEST_F(ForceMeasurementChainTest, GivenNoSampleYetWhenZeroedThenRefusedAndOffsetUnchanged) {
  EXPECT_FALSE(chain_.zero());
  EXPECT_EQ(chain_.offset(), Vector3::Zero());
}

TEST_F(ForceMeasurementChainTest, GivenNonFiniteInputOrBadDtWhenUpdatedThenRejectedAndStateUnchanged) {
  ForceMeasurementChain twin(parameters_);
  feed(chain_, Vector3(1.0, 2.0, 3.0), 30);
  feed(twin, Vector3(1.0, 2.0, 3.0), 30);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(chain_.update(Vector3(nan, 0.0, 0.0), kLevel, kDt).code(), ControlCode::non_finite_input);
  EXPECT_EQ(chain_.update(Vector3(0.0, inf, 0.0), kLevel, kDt).code(), ControlCode::non_finite_input);
  EXPECT_EQ(chain_.update(Vector3::Zero(), Quaternion(nan, 0.0, 0.0, 0.0), kDt).code(),
            ControlCode::non_finite_input);
  EXPECT_EQ(chain_.update(Vector3::Zero(), Quaternion(0.0, 0.0, 0.0, 0.0), kDt).code(),
            ControlCode::non_finite_input);
  EXPECT_EQ(chain_.update(Vector3::Zero(), kLevel, 0.0).code(), ControlCode::non_positive_dt);
  EXPECT_EQ(chain_.update(Vector3::Zero(), kLevel, -kDt).code(), ControlCode::non_positive_dt);
  EXPECT_EQ(chain_.update(Vector3::Zero(), kLevel, nan).code(), ControlCode::non_positive_dt);
  const Result<FilteredForce, ControlCode> rejected = chain_.update(Vector3(nan, 0.0, 0.0), kLevel, kDt);
  EXPECT_EQ(rejected.value().tool, twin.latest().tool);  // the previous output comes back
  // After the rejections both chains still produce identical outputs.
  for (int i = 0; i < 50; ++i) {
    const Vector3 sample(std::sin(0.1 * i), 2.0, -1.0);
    EXPECT_EQ(chain_.update(sample, kLevel, kDt).value().tool, twin.update(sample, kLevel, kDt).value().tool);
  }
}

TEST(ForceMeasurementChainWindowTest, GivenFewerSamplesThanWindowWhenFilteredThenMedianOfWhatIsThere) {
  // Lag off and an average of one expose the median stage alone.
  ForceMeasurementChain chain(ForceFilterParameters{5, 0.0, 1});
  const double inputs[] = {1.0, 9.0, 2.0, 8.0, 3.0, 100.0, 4.0};
  const double expected[] = {1.0, 5.0, 2.0, 5.0, 3.0, 8.0, 4.0};  // the last two: windows {9,2,8,3,100}, {2,8,3,100,4}
  for (std::size_t i = 0; i < 7; ++i) {
    const Vector3 output = chain.update(Vector3::Constant(inputs[i]), kLevel, kDt).value().tool;
    EXPECT_DOUBLE_EQ(output.x(), expected[i]) << "sample " << i;
  }
}

TEST_F(ForceMeasurementChainTest, GivenHistoryWhenResetThenRestartsOnNextSampleAndKeepsOffset) {
  feed(chain_, Vector3(1.0, 1.0, 1.0), 200);
  ASSERT_TRUE(chain_.zero());
  feed(chain_, Vector3(5.0, 5.0, 5.0), 200);
  chain_.reset();
  EXPECT_EQ(chain_.latest().tool, Vector3::Zero());
  const Vector3 output = chain_.update(Vector3(3.0, 3.0, 3.0), kLevel, kDt).value().tool;
  EXPECT_NEAR((output - Vector3(2.0, 2.0, 2.0)).norm(), 0.0, 1e-9);  // no history, offset still applied
}

TEST_F(ForceMeasurementChainTest, GivenTheWindowsFillingThenWarmOnlyFromTheSampleThatFillsTheLongerOneAndAgainAfterAReset) {
  // Median 21 and average 10: the median window is the longer.
  EXPECT_FALSE(chain_.warm());
  feed(chain_, Vector3(1.0, 2.0, 3.0), 20);
  EXPECT_FALSE(chain_.warm()) << "20 of 21 median samples";
  feed(chain_, Vector3(1.0, 2.0, 3.0), 1);
  EXPECT_TRUE(chain_.warm());
  chain_.reset();
  EXPECT_FALSE(chain_.warm());
  feed(chain_, Vector3(1.0, 2.0, 3.0), 21);
  EXPECT_TRUE(chain_.warm());
}

}  // namespace
}  // namespace bondline::control
