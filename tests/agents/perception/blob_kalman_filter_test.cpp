#include "bondline/agents/perception/blob_kalman_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "bondline/core/random.hpp"

namespace bondline::perception {
namespace {

constexpr double kFramePeriod = 1.0 / 30.0;

TEST(BlobKalmanFilterTest, GivenNoMeasurementYetThenTheEstimateIsInvalid) {
  BlobKalmanFilter filter{BlobKalmanParameters{}};
  const auto result = filter.update(1.0, std::nullopt);
  ASSERT_TRUE(result.ok());
  EXPECT_FALSE(result.value().valid);
}

TEST(BlobKalmanFilterTest, GivenTheFirstMeasurementThenTheFilterStartsThere) {
  BlobKalmanFilter filter{BlobKalmanParameters{}};
  const auto result = filter.update(2.0, Vector3(1.0, 2.0, 3.0));
  ASSERT_TRUE(result.value().valid);
  EXPECT_EQ(result.value().position, Vector3(1.0, 2.0, 3.0));
  EXPECT_EQ(result.value().velocity, Vector3::Zero());
  EXPECT_DOUBLE_EQ(result.value().started_s, 2.0);
}

TEST(BlobKalmanFilterTest, GivenTimeThenItPredictsInWholeStepsAtItsOwnRate) {
  BlobKalmanParameters parameters;
  parameters.rate_hz = 50.0;
  BlobKalmanFilter filter(parameters);
  ASSERT_TRUE(filter.update(0.0, Vector3::Zero()).ok());
  const auto result = filter.update(0.5, std::nullopt);
  EXPECT_EQ(result.value().steps_since_measurement, 25);
  EXPECT_NEAR(result.value().time_s, 0.5, 1e-9);
  const auto later = filter.update(0.51, std::nullopt);  // half a step: no new step
  EXPECT_EQ(later.value().steps_since_measurement, 25);
}

// A blob drifting at constant velocity (the vehicle's odometry drifting),
// measured at 30 Hz with 3 mm noise (the detector's error is ~1 mm), then
// lost for 10 frames: the filter keeps predicting along the learnt velocity,
// its uncertainty growing.
TEST(BlobKalmanFilterTest, GivenATenFrameDropoutThenItPredictsThroughIt) {
  BlobKalmanParameters parameters;
  parameters.measurement_noise_m = 0.003;
  BlobKalmanFilter filter(parameters);
  RandomStream random(3, "kalman-dropout");
  const Vector3 start(2.0, 1.0, 1.5);
  const Vector3 velocity(0.10, -0.05, 0.02);
  const auto truth = [&](double t) -> Vector3 { return start + t * velocity; };
  int k = 0;
  for (; k < 90; ++k) {
    const double t = k * kFramePeriod;
    ASSERT_TRUE(filter.update(t, truth(t) + random.gaussianVector(0.003)).ok());
  }
  const BlobEstimate last_measured = filter.estimate();
  const double dropout_start = k * kFramePeriod;
  double worst = 0.0;
  double previous_std = last_measured.position_std;
  for (int lost = 0; lost < 10; ++lost, ++k) {
    const double t = k * kFramePeriod;
    const auto result = filter.update(t, std::nullopt);
    ASSERT_TRUE(result.value().valid);
    // Straight along the learnt velocity, less and less sure.
    const double elapsed = result.value().time_s - last_measured.time_s;
    EXPECT_TRUE(result.value().position.isApprox(last_measured.position + elapsed * last_measured.velocity, 1e-12));
    EXPECT_GE(result.value().position_std, previous_std);
    previous_std = result.value().position_std;
    // Consistent: every axis within three of its own standard deviations.
    const Vector3 error = result.value().position - truth(result.value().time_s);
    EXPECT_LT(error.cwiseAbs().maxCoeff(), 3.0 * result.value().position_std) << "frame " << lost;
    worst = std::max(worst, error.norm());
  }
  EXPECT_GT(filter.estimate().steps_since_measurement, 14);  // 10 frames = 16 steps at 50 Hz
  EXPECT_LT(worst, 0.02);
  EXPECT_GT(k * kFramePeriod - dropout_start, 0.3);
  const auto resumed = filter.update(k * kFramePeriod, truth(k * kFramePeriod));
  EXPECT_LT((resumed.value().position - truth(k * kFramePeriod)).norm(), 0.01);
}

TEST(BlobKalmanFilterTest, GivenAStaticBlobThenTheEstimateIsSmootherThanTheMeasurements) {
  BlobKalmanFilter filter{BlobKalmanParameters{}};
  RandomStream random(5, "kalman-static");
  const Vector3 truth(6.0, 0.5, 3.0);
  double squared_error = 0.0;
  int count = 0;
  for (int k = 0; k < 300; ++k) {
    const auto result = filter.update(k * kFramePeriod, truth + random.gaussianVector(0.01));
    if (k >= 60) {
      squared_error += (result.value().position - truth).squaredNorm();
      ++count;
    }
  }
  const double rms_per_axis = std::sqrt(squared_error / count / 3.0);
  EXPECT_LT(rms_per_axis, 0.006);  // the measurements' is 0.01
}

TEST(BlobKalmanFilterTest, GivenSilenceLongerThanTheResetTimeThenItForgetsAndRestartsAtTheNextMeasurement) {
  BlobKalmanParameters parameters;
  parameters.reset_silence_s = 2.0;
  BlobKalmanFilter filter(parameters);
  for (int k = 0; k < 30; ++k) {
    ASSERT_TRUE(filter.update(k * kFramePeriod, Vector3(1.0, 0.0, 0.0) + k * 0.01 * Vector3::UnitX()).ok());
  }
  const double last = 29 * kFramePeriod;
  EXPECT_TRUE(filter.update(last + 1.9, std::nullopt).value().valid);
  EXPECT_FALSE(filter.update(last + 2.1, std::nullopt).value().valid);
  const auto restarted = filter.update(last + 2.2, Vector3(5.0, 5.0, 5.0));
  ASSERT_TRUE(restarted.value().valid);
  EXPECT_EQ(restarted.value().position, Vector3(5.0, 5.0, 5.0));
  EXPECT_EQ(restarted.value().velocity, Vector3::Zero());
  EXPECT_DOUBLE_EQ(restarted.value().started_s, last + 2.2);
}

TEST(BlobKalmanFilterTest, GivenAMeasurementAfterTheSilenceThenItRestartsRatherThanJumps) {
  BlobKalmanFilter filter{BlobKalmanParameters{}};
  ASSERT_TRUE(filter.update(0.0, Vector3::Zero()).ok());
  const auto result = filter.update(3.0, Vector3(1.0, 1.0, 1.0));
  EXPECT_EQ(result.value().position, Vector3(1.0, 1.0, 1.0));
  EXPECT_DOUBLE_EQ(result.value().started_s, 3.0);
}

TEST(BlobKalmanFilterTest, GivenNonFiniteInputOrTimeGoingBackThenItIsRejectedAndNothingChanges) {
  BlobKalmanFilter filter{BlobKalmanParameters{}};
  ASSERT_TRUE(filter.update(1.0, Vector3(1.0, 2.0, 3.0)).ok());
  const BlobEstimate before = filter.estimate();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(filter.update(nan, std::nullopt).code(), PerceptionCode::invalid_input);
  EXPECT_EQ(filter.update(1.1, Vector3(nan, 0.0, 0.0)).code(), PerceptionCode::invalid_input);
  EXPECT_EQ(filter.update(0.5, Vector3::Zero()).code(), PerceptionCode::invalid_input);
  EXPECT_EQ(filter.estimate().position, before.position);
  EXPECT_DOUBLE_EQ(filter.estimate().time_s, before.time_s);
}

// Seeded random schedules of measurements and gaps: the reported standard
// deviation stays finite and positive, falls at a measurement, never at a
// prediction.
TEST(BlobKalmanFilterTest, GivenRandomSchedulesThenTheUncertaintyBehaves) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    RandomStream random(seed, "kalman-schedule");
    BlobKalmanFilter filter{BlobKalmanParameters{}};
    double t = 0.0;
    ASSERT_TRUE(filter.update(t, Vector3::Zero()).ok());
    for (int k = 0; k < 200; ++k) {
      t += random.uniform(0.005, 0.1);
      const double before = filter.estimate().position_std;
      const bool measure = random.uniform(0.0, 1.0) < 0.6;
      const auto result =
          filter.update(t, measure ? std::optional<Vector3>(random.gaussianVector(0.01)) : std::nullopt);
      ASSERT_TRUE(result.ok());
      ASSERT_TRUE(result.value().valid);
      EXPECT_TRUE(std::isfinite(result.value().position_std));
      EXPECT_GT(result.value().position_std, 0.0);
      if (measure) {
        EXPECT_LT(result.value().position_std, 0.01 + 1e-12);  // never above one measurement's
      } else {
        EXPECT_GE(result.value().position_std, before);
      }
    }
  }
}

}  // namespace
}  // namespace bondline::perception
