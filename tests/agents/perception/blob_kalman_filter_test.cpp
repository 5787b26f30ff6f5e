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

// Known answer for eqs. (23)-(24), worked by hand. Ts = 0.1 s (rate 10 Hz),
// acceleration noise 3 (q = 9), sigma = 0.1 m (R = sigma^2 = 0.01), initial
// velocity std 1 m/s. Start at t = 0 with z0 = 0: x = [0, 0], P0 = diag(R, 1).
// Predict one step, F = [1 Ts; 0 1], Q = q [Ts^3/3 Ts^2/2; Ts^2/2 Ts]:
//   F P0 F' = [R + Ts^2  Ts; Ts  1] = [0.02 0.1; 0.1 1]
//   Q       = 9 [0.001/3 0.005; 0.005 0.1] = [0.003 0.045; 0.045 0.9]
//   P-      = [0.023 0.145; 0.145 1.9]       -> position std sqrt(0.023)
// Correct with z1 = 1 at t = 0.1 (innovation 1 on x):
//   S = P-00 + R = 0.033,  K = P-(:,0) / S = [23/33, 145/33]
//   x = [23/33, 145/33];   P+ = P- - K P-(0,:):
//   P+00 = 0.023 (10/33) = 0.23/33,  P+01 = 0.145 (10/33) = 1.45/33,
//   P+11 = 1.9 - 145/33 * 0.145 = 41.675/33
// One more prediction (no measurement) reads the whole P+ through the std:
//   P00 = P+00 + 2 Ts P+01 + Ts^2 P+11 + q Ts^3/3 = (0.23 + 0.29 + 0.41675)/33 + 0.003.
// Q built with Ts^2 in place of Ts^3/3 makes P-00 = 0.11; R taken as sigma
// (0.1) in place of sigma^2 makes S = 0.123: both miss every figure below.
TEST(BlobKalmanFilterTest, GivenOneStepAndOneMeasurementThenGainAndCovarianceAreTheHandWorkedValues) {
  BlobKalmanParameters parameters;
  parameters.rate_hz = 10.0;
  parameters.acceleration_noise = 3.0;
  parameters.measurement_noise_m = 0.1;
  parameters.initial_velocity_std = 1.0;
  parameters.reset_silence_s = 10.0;
  {
    BlobKalmanFilter predicted_only(parameters);
    ASSERT_TRUE(predicted_only.update(0.0, Vector3::Zero()).ok());
    EXPECT_NEAR(predicted_only.estimate().position_std, 0.1, 1e-15) << "P0 = R: sigma, not sqrt(sigma)";
    const auto predicted = predicted_only.update(0.1, std::nullopt);
    ASSERT_TRUE(predicted.ok());
    EXPECT_EQ(predicted.value().steps_since_measurement, 1);
    EXPECT_NEAR(predicted.value().position_std, std::sqrt(0.023), 1e-12) << "P- = F P0 F' + Q";
  }
  BlobKalmanFilter filter(parameters);
  ASSERT_TRUE(filter.update(0.0, Vector3::Zero()).ok());
  const auto corrected = filter.update(0.1, Vector3(1.0, -2.0, 0.0));
  ASSERT_TRUE(corrected.ok());
  // The gain on each axis: K0 on the position, K1 on the velocity.
  EXPECT_NEAR(corrected.value().position.x(), 23.0 / 33.0, 1e-12);
  EXPECT_NEAR(corrected.value().position.y(), -2.0 * 23.0 / 33.0, 1e-12);
  EXPECT_NEAR(corrected.value().position.z(), 0.0, 1e-15);
  EXPECT_NEAR(corrected.value().velocity.x(), 145.0 / 33.0, 1e-11);
  EXPECT_NEAR(corrected.value().velocity.y(), -2.0 * 145.0 / 33.0, 1e-11);
  EXPECT_NEAR(corrected.value().position_std, std::sqrt(0.23 / 33.0), 1e-12) << "P+00";
  const auto next = filter.update(0.2, std::nullopt);
  ASSERT_TRUE(next.ok());
  EXPECT_NEAR(next.value().position_std, std::sqrt((0.23 + 0.29 + 0.41675) / 33.0 + 0.003), 1e-12)
      << "P+01 and P+11 through the next prediction";
  // The velocity carries the prediction: x = 23/33 + Ts 145/33.
  EXPECT_NEAR(next.value().position.x(), 23.0 / 33.0 + 0.1 * 145.0 / 33.0, 1e-12);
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
