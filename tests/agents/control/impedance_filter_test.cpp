#include "bondline/agents/control/impedance_filter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace bondline::control {
namespace {

constexpr double kDt = 0.01;  // the paper's 100 Hz impedance rate

// Step response of 1 / (m s^2 + b s + k), under- or critically damped.
double continuousStep(double m, double b, double k, double t) {
  const double natural = std::sqrt(k / m);
  const double zeta = b / (2.0 * std::sqrt(k * m));
  if (std::abs(zeta - 1.0) < 1e-12) return (1.0 - (1.0 + natural * t) * std::exp(-natural * t)) / k;
  const double damped = natural * std::sqrt(1.0 - zeta * zeta);
  return (1.0 - std::exp(-zeta * natural * t) *
                    (std::cos(damped * t) + zeta / std::sqrt(1.0 - zeta * zeta) * std::sin(damped * t))) /
         k;
}

// Worst |Tustin - continuous| over 20 s of a unit force-error step on x, relative to the DC value 1/k.
// Tustin reads its input as linear between samples, so a step that first shows at sample 0 acts
// like a ramp over the interval before it, centred half a sample earlier: compare at (n + 1/2) dt.
double worstStepError(const ImpedanceParameters& parameters, double dt) {
  ImpedanceFilter filter(parameters);
  const double m = parameters.mass.x(), b = parameters.damping.x(), k = parameters.stiffness.x();
  double worst = 0.0;
  for (int n = 0; n * dt < 20.0; ++n) {
    const Result<Vector3, ControlCode> result = filter.update(Vector3::Zero(), Vector3(1.0, 0.0, 0.0), Vector3::Zero(), dt);
    EXPECT_TRUE(result.ok());
    worst = std::max(worst, std::abs(result.value().x() - continuousStep(m, b, k, (n + 0.5) * dt)) * k);
  }
  return worst;
}

TEST(ImpedanceFilterTest, GivenConstantForceErrorWhenSettledThenOffsetIsErrorOverStiffness) {
  ImpedanceParameters parameters;
  parameters.stiffness = Vector3(100.0, 250.0, 40.0);  // per-axis K, so the axes are told apart
  ImpedanceFilter filter(parameters);
  const Vector3 reference(1.0, -2.0, 3.0);
  const Vector3 force_reference(5.0, 2.0, -1.0), force(1.0, 3.0, 0.5);
  Result<Vector3, ControlCode> result;
  for (int n = 0; n < 6000; ++n) result = filter.update(reference, force_reference, force, kDt);  // 60 s
  ASSERT_TRUE(result.ok());
  const Vector3 error = force_reference - force;
  EXPECT_EQ(filter.forceError(), error);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(result.value()[axis] - reference[axis], error[axis] / parameters.stiffness[axis], 1e-9);
  }
}

// Known answer for the discrete coefficients, worked by hand. Tustin puts
// s = c (1 - z^-1) / (1 + z^-1), c = 2/dt, into G(s) = 1 / (M s^2 + B s + K);
// multiplying through by (1 + z^-1)^2, with (1 - z^-1)^2 = 1 - 2z^-1 + z^-2,
// (1 - z^-1)(1 + z^-1) = 1 - z^-2 and (1 + z^-1)^2 = 1 + 2z^-1 + z^-2:
//   G(z) = (1 + 2z^-1 + z^-2) / (d0 + d1 z^-1 + d2 z^-2),
//   d0 = M c^2 + B c + K,  d1 = 2 (K - M c^2),  d2 = M c^2 - B c + K.
// dt = 0.5 s (c = 4, c^2 = 16). x: M = 1, B = 2, K = 4 -> d = (28, -24, 12);
// y: M = 2, B = 1, K = 3 -> d = (39, -58, 31). A unit step of e from n = 0,
// y[n] = (u[n] + 2u[n-1] + u[n-2] - d1 y[n-1] - d2 y[n-2]) / d0:
//   x: y0 = 1/28, y1 = (3 + 24/28)/28 = 108/784, y2 = (4 + 24*108/784 - 12/28)/28 = 5392/21952
//   y: y0 = 1/39, y1 = (3 + 58/39)/39 = 175/1521, y2 = (4 + 58*175/1521 - 31/39)/39 = 15025/59319
// On top of the position reference, with e = f_r - f (eq. 11).
TEST(ImpedanceFilterTest, GivenAStepAtHalfSecondStepsThenTheOutputsAreTheHandWorkedTustinSamples) {
  ImpedanceParameters parameters;
  parameters.mass = Vector3(1.0, 2.0, 25.0);
  parameters.damping = Vector3(2.0, 1.0, 100.0);
  parameters.stiffness = Vector3(4.0, 3.0, 100.0);
  ImpedanceFilter filter(parameters);
  const Vector3 reference(0.5, -1.0, 2.0);
  const Vector3 force_reference(3.0, 1.0, 0.0), force(2.0, 0.0, 0.0);  // e = (1, 1, 0)
  const double expected_x[] = {1.0 / 28.0, 108.0 / 784.0, 5392.0 / 21952.0};
  const double expected_y[] = {1.0 / 39.0, 175.0 / 1521.0, 15025.0 / 59319.0};
  for (int n = 0; n < 3; ++n) {
    const Result<Vector3, ControlCode> result = filter.update(reference, force_reference, force, 0.5);
    ASSERT_TRUE(result.ok());
    EXPECT_NEAR(result.value().x() - reference.x(), expected_x[n], 1e-15) << n;
    EXPECT_NEAR(result.value().y() - reference.y(), expected_y[n], 1e-15) << n;
    EXPECT_EQ(result.value().z(), reference.z()) << n;
  }
}

TEST(ImpedanceFilterTest, GivenReferenceImpedanceAt100HzWhenErrorStepsThenMatchesContinuousResponse) {
  // M = 25, B = 100, K = 100: critically damped, double pole at -2 rad/s. The
  // bilinear map's error is of order (w dt)^2 / 12 = 3e-5; allow 2e-4 of 1/K.
  EXPECT_LT(worstStepError(ImpedanceParameters{}, kDt), 2e-4);
}

TEST(ImpedanceFilterTest, GivenLightlyDampedImpedanceAt100HzWhenErrorStepsThenMatchesContinuousResponse) {
  // w_n = 10 rad/s, zeta = 0.1: Tustin shifts the resonance by (w dt)^2 / 12 =
  // 0.08 %, and that phase error builds up over the ~8 visible cycles: 0.5 %.
  ImpedanceParameters parameters;
  parameters.mass = Vector3::Constant(1.0);
  parameters.damping = Vector3::Constant(2.0);
  parameters.stiffness = Vector3::Constant(100.0);
  EXPECT_LT(worstStepError(parameters, kDt), 5e-3);
}

TEST(ImpedanceFilterTest, GivenNewDtWhenUpdatedThenCoefficientsFollowIt) {
  // Run at 100 Hz, then at 500 Hz: it settles to the same 1/K, and a 500 Hz
  // filter matches the continuous step (error (w dt)^2 / 12 = 1.3e-6 there).
  ImpedanceFilter filter(ImpedanceParameters{});
  for (int n = 0; n < 100; ++n) {
    ASSERT_TRUE(filter.update(Vector3::Zero(), Vector3(2.0, 0.0, 0.0), Vector3::Zero(), kDt).ok());
  }
  Result<Vector3, ControlCode> result;
  for (int n = 0; n < 20000; ++n) {
    result = filter.update(Vector3::Zero(), Vector3(2.0, 0.0, 0.0), Vector3::Zero(), 0.002);
  }
  EXPECT_NEAR(result.value().x(), 2.0 / 100.0, 1e-9);
  EXPECT_LT(worstStepError(ImpedanceParameters{}, 0.002), 2e-5);
}

TEST(ImpedanceFilterTest, GivenErrorGainWhenUpdatedThenErrorIsScaledBeforeFilter) {
  ImpedanceFilter scaled(ImpedanceParameters{});
  ImpedanceFilter plain(ImpedanceParameters{});
  for (int n = 0; n < 300; ++n) {
    const Vector3 force(std::sin(0.05 * n), 0.0, 1.0);
    const Vector3 x_scaled =
        scaled.update(Vector3::Zero(), Vector3(2.0, 0.0, 3.0), force, kDt, Vector3(0.25, 1.0, 0.0)).value();
    const Vector3 x_plain = plain.update(Vector3::Zero(), Vector3(2.0, 0.0, 3.0), force, kDt).value();
    EXPECT_NEAR(x_scaled.x(), 0.25 * x_plain.x(), 1e-15);
    EXPECT_EQ(x_scaled.z(), 0.0);
  }
  EXPECT_EQ(scaled.forceError(), plain.forceError());  // the reported error is the unscaled one
}

TEST(ImpedanceFilterTest, GivenNonFiniteInputOrBadDtWhenUpdatedThenRejectedAndStateUnchanged) {
  ImpedanceFilter filter(ImpedanceParameters{});
  ImpedanceFilter twin(ImpedanceParameters{});
  const Vector3 f_r(3.0, 0.0, 1.0), f(1.0, 0.0, 0.0);
  Vector3 last;
  for (int n = 0; n < 20; ++n) {
    last = filter.update(Vector3::Zero(), f_r, f, kDt).value();
    ASSERT_TRUE(twin.update(Vector3::Zero(), f_r, f, kDt).ok());
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Vector3 bad(nan, 0.0, 0.0);
  EXPECT_EQ(filter.update(bad, f_r, f, kDt).code(), ControlCode::non_finite_input);
  EXPECT_EQ(filter.update(Vector3::Zero(), bad, f, kDt).code(), ControlCode::non_finite_input);
  EXPECT_EQ(filter.update(Vector3::Zero(), f_r, bad, kDt).code(), ControlCode::non_finite_input);
  EXPECT_EQ(filter.update(Vector3::Zero(), f_r, f, kDt, bad).code(), ControlCode::non_finite_input);
  EXPECT_EQ(filter.update(Vector3::Zero(), f_r, f, 0.0).code(), ControlCode::non_positive_dt);
  const Result<Vector3, ControlCode> rejected = filter.update(Vector3::Zero(), f_r, f, -kDt);
  EXPECT_EQ(rejected.code(), ControlCode::non_positive_dt);
  EXPECT_EQ(rejected.value(), last);  // the previous command comes back
  EXPECT_EQ(filter.forceError(), twin.forceError());
  for (int n = 0; n < 20; ++n) {
    EXPECT_EQ(filter.update(Vector3::Zero(), f_r, f, kDt).value(), twin.update(Vector3::Zero(), f_r, f, kDt).value());
  }
}

TEST(ImpedanceFilterTest, GivenHistoryWhenResetThenBehavesLikeNewFilter) {
  ImpedanceFilter used(ImpedanceParameters{});
  for (int n = 0; n < 200; ++n) {
    ASSERT_TRUE(used.update(Vector3::Zero(), Vector3(4.0, -1.0, 2.0), Vector3::Zero(), kDt).ok());
  }
  used.reset();
  ImpedanceFilter fresh(ImpedanceParameters{});
  EXPECT_EQ(used.forceError(), Vector3::Zero());
  for (int n = 0; n < 50; ++n) {
    EXPECT_EQ(used.update(Vector3::Ones(), Vector3(1.0, 0.0, 0.0), Vector3::Zero(), kDt).value(),
              fresh.update(Vector3::Ones(), Vector3(1.0, 0.0, 0.0), Vector3::Zero(), kDt).value());
  }
}

// 1-DoF contact along x: a surface at x_e = 0 of stiffness k_e, pushed by a
// tool that follows the command exactly or through a first-order lag. The
// force is read before the command is applied: one sample of delay, as on hardware.
class ImpedanceContactLoopTest : public ::testing::TestWithParam<std::tuple<double, double>> {};

TEST_P(ImpedanceContactLoopTest, GivenFixedReferenceAtSurfaceWhenPressingThenSettlesAtEquation14) {
  const auto [surface_stiffness, lag] = GetParam();
  const ImpedanceParameters parameters;
  ImpedanceFilter filter(parameters);
  const double force_reference = 5.0;
  double position = 0.0, error = 0.0;
  for (int n = 0; n < 3000; ++n) {  // 30 s; the slowest case (1e3 N/m, lagged) is within 1e-4 N by 10 s
    const double force = surface_stiffness * std::max(0.0, position);
    const Result<Vector3, ControlCode> command = filter.update(Vector3::Zero(), Vector3(force_reference, 0.0, 0.0),
                                                               Vector3(force, 0.0, 0.0), kDt);
    ASSERT_TRUE(command.ok());
    position = lag > 0.0 ? position + (1.0 - std::exp(-kDt / lag)) * (command.value().x() - position)
                         : command.value().x();
    error = filter.forceError().x();
  }
  // Eq. (14) with x_r = x_e: e = f_r k / (k + k_e), the force f_r k_e / (k + k_e).
  const double k = parameters.stiffness.x();
  EXPECT_NEAR(error, force_reference * k / (k + surface_stiffness), 1e-6);
  EXPECT_NEAR(surface_stiffness * position, force_reference * surface_stiffness / (k + surface_stiffness), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(SoftAndMediumSurfaces, ImpedanceContactLoopTest,
                         ::testing::Combine(::testing::Values(1e2, 1e3), ::testing::Values(0.0, 0.05)));

}  // namespace
}  // namespace bondline::control
