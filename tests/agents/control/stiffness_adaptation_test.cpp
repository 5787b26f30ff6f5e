#include "bondline/agents/control/stiffness_adaptation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>

#include "bondline/agents/control/impedance_filter.hpp"

namespace bondline::control {
namespace {

constexpr double kDt = 0.01;            // the paper's 100 Hz impedance rate
constexpr double kForceReference = 5.0;  // N
constexpr double kDuration = 60.0;       // s simulated
constexpr double kAllowedSettling = 30.0;  // s; measured 8-13 s, see the loop test

struct LoopOutcome {
  double settling_time = kDuration;  // last time |e| exceeded 1 % of f_r
  double worst_late_error = 0.0;     // max |e| after kAllowedSettling
  double kappa = 0.0;
  double stiffness_estimate = 0.0;
  double gain_scale = 0.0;
  bool all_ok = true;
};

// 1-DoF contact along x as in the impedance test: surface at x_e = 0 of
// stiffness k_e, tool following x_c exactly or through a first-order lag,
// force read one sample before the command. The controller sees only f.
LoopOutcome pressAgainstSurface(double surface_stiffness, double lag, const AdaptationParameters& adaptation,
                                double dt = kDt, double environment_position = 0.0) {
  const ImpedanceParameters impedance;
  StiffnessAdaptation adapter(adaptation, impedance);
  ImpedanceFilter filter(impedance);
  const Vector3 force_reference(kForceReference, 0.0, 0.0);
  LoopOutcome outcome;
  double position = 0.0;
  const Vector3 environment(environment_position, 0.0, 0.0);
  for (int n = 0; n * dt < kDuration; ++n) {
    const double time = n * dt;
    const Vector3 force(surface_stiffness * std::max(0.0, position), 0.0, 0.0);
    const Result<Vector3, ControlCode> reference = adapter.update(environment, force_reference, force, dt);
    const Result<Vector3, ControlCode> command =
        filter.update(reference.value(), force_reference, force, dt, adapter.gainScale());
    outcome.all_ok = outcome.all_ok && reference.ok() && command.ok();
    position = lag > 0.0 ? position + (1.0 - std::exp(-dt / lag)) * (command.value().x() - position)
                         : command.value().x();
    const double error = std::abs(filter.forceError().x());
    if (error > 0.01 * kForceReference) outcome.settling_time = time;
    if (time >= kAllowedSettling) outcome.worst_late_error = std::max(outcome.worst_late_error, error);
  }
  outcome.kappa = adapter.kappa().x();
  outcome.stiffness_estimate = adapter.stiffnessEstimate().x();
  outcome.gain_scale = adapter.gainScale().x();
  return outcome;
}

class AdaptiveContactLoopTest : public ::testing::TestWithParam<std::tuple<double, double>> {};

TEST_P(AdaptiveContactLoopTest, GivenUnknownStiffnessWhenPressingFiveNewtonsThenErrorVanishesAndKappaIsCompliance) {
  const auto [surface_stiffness, lag] = GetParam();
  const AdaptationParameters adaptation;  // the paper's gains, with the default gain scaling
  const LoopOutcome outcome = pressAgainstSurface(surface_stiffness, lag, adaptation);
  RecordProperty("settling_time_s", std::to_string(outcome.settling_time));
  ASSERT_TRUE(outcome.all_ok);
  EXPECT_LT(outcome.settling_time, kAllowedSettling);
  EXPECT_LT(outcome.worst_late_error, 0.01 * kForceReference);
  EXPECT_NEAR(outcome.kappa * surface_stiffness, 1.0, 0.02);
  // The reported figure: finite, and k_e within 2 % when x_e is the undeformed surface.
  ASSERT_TRUE(std::isfinite(outcome.stiffness_estimate));
  EXPECT_NEAR(outcome.stiffness_estimate / surface_stiffness, 1.0, 0.02);
  // Soft surfaces run the paper's law unscaled; stiff ones at g / (k_e gamma2 Wd dt).
  const double fast_gain = adaptation.gamma2 * adaptation.weight_derivative;
  const double expected_scale =
      std::min(1.0, adaptation.scheduled_loop_gain / (surface_stiffness * fast_gain * kDt));
  EXPECT_NEAR(outcome.gain_scale, expected_scale, 0.02 * expected_scale);
}

INSTANTIATE_TEST_SUITE_P(FourDecadesOfStiffness, AdaptiveContactLoopTest,
                         ::testing::Combine(::testing::Values(1e2, 1e3, 1e4, 1e5), ::testing::Values(0.0, 0.05)));

// What 1/kappa means when x_e is not the undeformed surface: kappa settles at
// the compliance that puts the force right, (x_surface - x_e) / f_r + 1/k_e.
// A millimetre of x_e error is 2e-4 m/N at 5 N, twenty times 1/k_e of a
// 1e5 N/m surface: 1/kappa is k_e only while f_r / k_e dominates the error.
class OffsetSurfaceTest : public ::testing::TestWithParam<std::tuple<double, double>> {};

TEST_P(OffsetSurfaceTest, GivenEnvironmentPositionShortOfSurfaceThenKappaIsComplianceThatPutsForceRight) {
  const auto [surface_stiffness, shortfall] = GetParam();  // x_e lies `shortfall` metres before the surface
  const LoopOutcome outcome = pressAgainstSurface(surface_stiffness, 0.0, AdaptationParameters{}, kDt, -shortfall);
  ASSERT_TRUE(outcome.all_ok);
  EXPECT_LT(outcome.worst_late_error, 0.01 * kForceReference);
  const double expected = 1.0 / surface_stiffness + shortfall / kForceReference;
  EXPECT_NEAR(outcome.kappa / expected, 1.0, 0.02);
  ASSERT_TRUE(std::isfinite(outcome.stiffness_estimate));
  EXPECT_NEAR(outcome.stiffness_estimate * expected, 1.0, 0.02);
  EXPECT_LT(outcome.stiffness_estimate, surface_stiffness);  // a shortfall always reads softer
}

INSTANTIATE_TEST_SUITE_P(SoftAndMedium, OffsetSurfaceTest,
                         ::testing::Combine(::testing::Values(1e2, 1e3), ::testing::Values(1e-3, 5e-3)));

// Why the scaling exists: the paper's law as printed (scaling off) at 100 Hz
// settles on 1e3 N/m but not on 1e4 N/m, where the sampled loop is unstable and
// the tool chatters on the surface. This pins the finding; it is not a requirement.
TEST(StiffnessAdaptationTest, GivenPaperLawWithoutScalingWhenSurfaceTooStiffForRateThenContactIsNotHeld) {
  AdaptationParameters unscaled;
  unscaled.max_environment_stiffness = 0.0;
  const LoopOutcome medium = pressAgainstSurface(1e3, 0.0, unscaled);
  EXPECT_LT(medium.worst_late_error, 0.01 * kForceReference);
  EXPECT_NEAR(medium.kappa * 1e3, 1.0, 0.02);
  const LoopOutcome stiff = pressAgainstSurface(1e4, 0.0, unscaled);
  EXPECT_GT(stiff.worst_late_error, 0.5 * kForceReference);
}

TEST(StiffnessAdaptationTest, GivenZeroOrTinyForceReferenceWhenUpdatedThenKappaHeldAndReferenceIsSurface) {
  AdaptationParameters adaptation;
  adaptation.initial_kappa = 2e-3;
  StiffnessAdaptation adapter(adaptation, ImpedanceParameters{});
  const Vector3 surface(1.0, 2.0, 3.0);
  const Vector3 small(0.0, 0.04, -0.049);  // all below min_reference_force = 0.05 N
  for (int n = 0; n < 500; ++n) {
    const Result<Vector3, ControlCode> result = adapter.update(surface, small, Vector3(3.0, -1.0, 0.5), kDt);
    ASSERT_TRUE(result.ok());
    EXPECT_EQ(adapter.kappa(), Vector3::Constant(2e-3));
    EXPECT_EQ(result.value(), surface + 2e-3 * small);
    for (int axis = 0; axis < 3; ++axis) EXPECT_FALSE(adapter.active(axis));
  }
}

TEST(StiffnessAdaptationTest, GivenActiveAxisWhenReferenceDropsAndReturnsThenRestartsLikeFreshAdaptation) {
  const AdaptationParameters adaptation;
  StiffnessAdaptation adapter(adaptation, ImpedanceParameters{});
  const Vector3 reference(2.0, 0.0, 0.0);
  for (int n = 0; n < 300; ++n) {
    ASSERT_TRUE(adapter.update(Vector3::Zero(), reference, Vector3(0.5, 0.0, 0.0), kDt).ok());
  }
  ASSERT_TRUE(adapter.active(0));
  const double adapted = adapter.kappa().x();
  ASSERT_GT(adapted, 0.0);
  for (int n = 0; n < 100; ++n) {
    ASSERT_TRUE(adapter.update(Vector3::Zero(), Vector3::Zero(), Vector3(0.5, 0.0, 0.0), kDt).ok());
  }
  EXPECT_FALSE(adapter.active(0));
  EXPECT_EQ(adapter.kappa().x(), adapted);
  // From re-activation on it must match an adapter that starts at the held kappa with no history.
  AdaptationParameters from_held = adaptation;
  from_held.initial_kappa = adapted;
  StiffnessAdaptation fresh(from_held, ImpedanceParameters{});
  for (int n = 0; n < 300; ++n) {
    const Vector3 force(1.0 + 0.5 * std::sin(0.1 * n), 0.0, 0.0);
    EXPECT_EQ(adapter.update(Vector3::Zero(), reference, force, kDt).value().x(),
              fresh.update(Vector3::Zero(), reference, force, kDt).value().x());
  }
}

TEST(StiffnessAdaptationTest, GivenNonFiniteInputOrBadDtWhenUpdatedThenRejectedAndStateUnchanged) {
  StiffnessAdaptation adapter(AdaptationParameters{}, ImpedanceParameters{});
  StiffnessAdaptation twin(AdaptationParameters{}, ImpedanceParameters{});
  const Vector3 reference(5.0, -3.0, 1.0), force(1.0, -1.0, 0.2);
  Vector3 last;
  for (int n = 0; n < 50; ++n) {
    last = adapter.update(Vector3::Zero(), reference, force, kDt).value();
    ASSERT_TRUE(twin.update(Vector3::Zero(), reference, force, kDt).ok());
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Vector3 bad(0.0, nan, 0.0);
  EXPECT_EQ(adapter.update(bad, reference, force, kDt).code(), ControlCode::non_finite_input);
  EXPECT_EQ(adapter.update(Vector3::Zero(), bad, force, kDt).code(), ControlCode::non_finite_input);
  const Result<Vector3, ControlCode> rejected = adapter.update(Vector3::Zero(), reference, bad, kDt);
  EXPECT_EQ(rejected.code(), ControlCode::non_finite_input);
  EXPECT_EQ(rejected.value(), last);
  EXPECT_EQ(adapter.update(Vector3::Zero(), reference, force, 0.0).code(), ControlCode::non_positive_dt);
  EXPECT_EQ(adapter.update(Vector3::Zero(), reference, force, nan).code(), ControlCode::non_positive_dt);
  EXPECT_EQ(adapter.kappa(), twin.kappa());
  for (int n = 0; n < 50; ++n) {
    EXPECT_EQ(adapter.update(Vector3::Zero(), reference, force, kDt).value(),
              twin.update(Vector3::Zero(), reference, force, kDt).value());
  }
}

TEST(StiffnessAdaptationTest, GivenKappaWhenAskedForStiffnessThenReciprocalOrInfinityWhenNotPositive) {
  AdaptationParameters adaptation;
  StiffnessAdaptation unknown(adaptation, ImpedanceParameters{});  // kappa_0 = 0
  EXPECT_EQ(unknown.stiffnessEstimate(), Vector3::Constant(std::numeric_limits<double>::infinity()));
  adaptation.initial_kappa = 1e-3;
  StiffnessAdaptation known(adaptation, ImpedanceParameters{});
  EXPECT_NEAR((known.stiffnessEstimate() - Vector3::Constant(1e3)).norm(), 0.0, 1e-9);
  adaptation.initial_kappa = -1e-3;  // e.g. x_e placed beyond the surface
  StiffnessAdaptation negative(adaptation, ImpedanceParameters{});
  EXPECT_TRUE(std::isinf(negative.stiffnessEstimate().x()));
}

TEST(StiffnessAdaptationTest, GivenNoKappaYetWhenScalingThenAssumesStiffestAllowedSurface) {
  const AdaptationParameters adaptation;
  StiffnessAdaptation adapter(adaptation, ImpedanceParameters{});
  ASSERT_TRUE(adapter.update(Vector3::Zero(), Vector3(5.0, 0.0, 0.0), Vector3::Zero(), kDt).ok());
  const double fast_gain = adaptation.gamma2 * adaptation.weight_derivative;
  const double floor = adaptation.scheduled_loop_gain / (adaptation.max_environment_stiffness * fast_gain * kDt);
  EXPECT_DOUBLE_EQ(adapter.gainScale().x(), floor);
  AdaptationParameters unscaled = adaptation;
  unscaled.max_environment_stiffness = 0.0;
  StiffnessAdaptation paper(unscaled, ImpedanceParameters{});
  ASSERT_TRUE(paper.update(Vector3::Zero(), Vector3(5.0, 0.0, 0.0), Vector3::Zero(), kDt).ok());
  EXPECT_EQ(paper.gainScale(), Vector3::Ones());
}

}  // namespace
}  // namespace bondline::control
