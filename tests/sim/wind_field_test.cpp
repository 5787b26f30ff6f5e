// The wind (sim/wind_field.hpp): a steady part plus per-axis first-order
// Gauss-Markov gusts, and the drag it puts on a vehicle in the world.
#include "bondline/sim/wind_field.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "bondline/sim/world.hpp"
#include "bondline/scenario/scenario_parameters.hpp"

namespace bondline::sim {
namespace {

struct AxisStatistics {
  Vector3 mean = Vector3::Zero();
  Vector3 standard_deviation = Vector3::Zero();
  Vector3 autocorrelation_at_lag = Vector3::Zero();  // of the gust, at `lag_steps`
};

// Runs the field `steps` times at `dt` after a warm-up of `warm_up_steps`
// (the gust starts at zero, not in its stationary distribution).
AxisStatistics measure(const WindParameters& parameters, std::uint64_t seed, double dt, int warm_up_steps, int steps,
                       int lag_steps) {
  WindField wind(parameters, seed);
  for (int i = 0; i < warm_up_steps; ++i) wind.update(dt);
  std::vector<Vector3> samples;
  samples.reserve(static_cast<std::size_t>(steps));
  for (int i = 0; i < steps; ++i) {
    wind.update(dt);
    samples.push_back(wind.velocity());
  }
  AxisStatistics statistics;
  for (const Vector3& sample : samples) statistics.mean += sample;
  statistics.mean /= static_cast<double>(steps);
  Vector3 variance = Vector3::Zero();
  Vector3 covariance = Vector3::Zero();
  for (int i = 0; i < steps; ++i) {
    const Vector3 deviation = samples[i] - statistics.mean;
    variance += deviation.cwiseProduct(deviation);
    if (i + lag_steps < steps) covariance += deviation.cwiseProduct(samples[i + lag_steps] - statistics.mean);
  }
  variance /= static_cast<double>(steps);
  covariance /= static_cast<double>(steps - lag_steps);
  statistics.standard_deviation = variance.cwiseSqrt();
  statistics.autocorrelation_at_lag = covariance.cwiseQuotient(variance);
  return statistics;
}

TEST(WindFieldTest, GivenNoGustsThenTheVelocityIsTheSteadyWindExactlyAtEveryStep) {
  WindParameters parameters;
  parameters.steady = Vector3(3.0, -1.5, 0.25);
  parameters.gust_standard_deviation = 0.0;
  WindField wind(parameters, 7);
  for (int i = 0; i < 1000; ++i) {
    wind.update(0.001);
    ASSERT_EQ(wind.velocity(), parameters.steady) << "step " << i;
  }
}

// 10 000 s of wind at 100 Hz (5000 correlation times, ~2500 independent
// samples per axis): the mean's standard error is sigma / 50 = 0.016 m/s,
// the standard deviation's ~1.4 %, the lag-tau autocorrelation's ~0.02.
// Margins are about four standard errors. Measured with seed 11:
// mean error <= 0.008 m/s, sigma within 0.8 %, autocorrelation 0.357-0.380.
TEST(WindFieldTest, GivenGustsOverASeededLongRunThenMeanSigmaAndCorrelationTimeAreTheConfiguredOnes) {
  WindParameters parameters;
  parameters.steady = Vector3(4.0, -2.0, 0.0);
  parameters.gust_standard_deviation = 0.8;
  parameters.gust_time_constant = 2.0;
  constexpr double kDt = 0.01;
  const int lag_steps = static_cast<int>(std::lround(parameters.gust_time_constant / kDt));
  const AxisStatistics statistics = measure(parameters, 11, kDt, 2000, 1'000'000, lag_steps);
  for (int axis = 0; axis < 3; ++axis) {
    SCOPED_TRACE("axis " + std::to_string(axis));
    EXPECT_NEAR(statistics.mean[axis], parameters.steady[axis], 0.06);
    EXPECT_NEAR(statistics.standard_deviation[axis], parameters.gust_standard_deviation,
                0.05 * parameters.gust_standard_deviation);
    // A first-order Gauss-Markov process decorrelates as exp(-lag / tau).
    EXPECT_NEAR(statistics.autocorrelation_at_lag[axis], std::exp(-1.0), 0.06);
  }
}

TEST(WindFieldTest, GivenAFiftyTimesLongerStepThenTheGustSigmaStaysTheConfiguredOne) {
  // The drive is scaled with the step (sigma sqrt(1 - exp(-2 dt / tau))), so
  // the gusts' spread does not depend on the physics rate.
  WindParameters parameters;
  parameters.gust_standard_deviation = 1.2;
  parameters.gust_time_constant = 0.5;
  for (const double dt : {0.001, 0.05}) {
    SCOPED_TRACE("dt " + std::to_string(dt));
    const int steps = static_cast<int>(std::lround(2500.0 / dt));  // 5000 correlation times
    const AxisStatistics statistics = measure(parameters, 3, dt, static_cast<int>(5.0 / dt), steps, 1);
    for (int axis = 0; axis < 3; ++axis) {
      // Measured 1.191-1.215 m/s over both steps and three axes.
      EXPECT_NEAR(statistics.standard_deviation[axis], 1.2, 0.05 * 1.2) << "axis " << axis;
    }
  }
}

TEST(WindFieldTest, GivenTheSameSeedThenTheSameGustsAndAnotherSeedOthers) {
  WindParameters parameters;
  parameters.gust_standard_deviation = 0.5;
  WindField first(parameters, 42);
  WindField again(parameters, 42);
  WindField other(parameters, 43);
  double largest_difference = 0.0;
  for (int i = 0; i < 500; ++i) {
    first.update(0.01);
    again.update(0.01);
    other.update(0.01);
    ASSERT_EQ(first.velocity(), again.velocity()) << "step " << i;
    largest_difference = std::max(largest_difference, (first.velocity() - other.velocity()).norm());
  }
  EXPECT_GT(largest_difference, 0.1);
}

// A bare airframe (no arm, no canister, rotors still) dropped in a steady
// wind: the only horizontal force is the body drag -D (v - w) in the body
// frame, so m dv/dt = D_x (w - v) and v(t) = w (1 - exp(-D_x t / m)).
VehicleParameters bareAirframe() {
  VehicleParameters vehicle;
  vehicle.id = "bare";
  vehicle.type = VehicleType::sprayer;  // without a sprayer payload: nothing but the airframe
  vehicle.airframe.rotors = makeRotorLayout("plus", 4, 0.314);
  vehicle.camera.reset();
  return vehicle;
}

double horizontalSpeedAfterDrop(const VehicleParameters& airframe, const Vector3& steady_wind, double yaw, double seconds,
                                Vector3* velocity_out) {
  WorldParameters parameters;
  parameters.bridge.clear();
  parameters.wind.steady = steady_wind;
  parameters.wind.gust_standard_deviation = 0.0;
  World world(parameters, 1);
  SimulatedVehicle& vehicle = world.addVehicle(airframe, Vector3(0.0, 0.0, 30.0), yaw);
  ActuatorCommand idle;
  idle.rotor_speeds.assign(4, 0.0);
  const int steps = static_cast<int>(std::lround(seconds / world.stepSeconds()));
  for (int i = 0; i < steps; ++i) {
    vehicle.write(idle);
    world.step();
  }
  *velocity_out = vehicle.truth().linear_velocity;
  EXPECT_FALSE(vehicle.truth().feet_on_ground);
  return velocity_out->head<2>().norm();
}

TEST(WindFieldTest, GivenASteadyWindOnAFallingAirframeThenItIsPushedDownwindByTheBodyDrag) {
  const VehicleParameters vehicle = bareAirframe();
  const double mass = vehicle.airframe.mass;
  const double drag_x = vehicle.airframe.linear_drag.x();
  constexpr double kWind = 5.0;   // m/s along world x
  constexpr double kSeconds = 1.5;
  Vector3 velocity;
  horizontalSpeedAfterDrop(vehicle, Vector3(kWind, 0.0, 0.0), 0.0, kSeconds, &velocity);
  const double expected = kWind * (1.0 - std::exp(-drag_x * kSeconds / mass));  // 1.251 m/s
  // ODE's semi-implicit Euler at 1 ms against the closed form: measured
  // 0.012 % apart (1.25152 m/s); a 0.2 % margin.
  EXPECT_NEAR(velocity.x(), expected, 0.002 * expected);
  EXPECT_NEAR(velocity.y(), 0.0, 1e-9);
}

TEST(WindFieldTest, GivenNoWindThenTheFallingAirframeGainsNoHorizontalSpeed) {
  Vector3 velocity;
  EXPECT_NEAR(horizontalSpeedAfterDrop(bareAirframe(), Vector3::Zero(), 0.0, 1.0, &velocity), 0.0, 1e-9);
  EXPECT_LT(velocity.z(), -5.0);  // it did fall: ~9.8 m/s less its vertical drag
}

TEST(WindFieldTest, GivenTheAirframeTurnedAcrossTheWindThenTheSideDragCoefficientActs) {
  VehicleParameters vehicle = bareAirframe();
  vehicle.airframe.linear_drag = Vector3(0.25, 0.6, 0.35);  // side drag unlike the front's, so a swap shows
  const double mass = vehicle.airframe.mass;
  const double drag_y = vehicle.airframe.linear_drag.y();
  constexpr double kWind = 5.0;
  constexpr double kSeconds = 1.0;
  Vector3 velocity;
  // Heading +y: the world x wind comes from the body's -y side.
  horizontalSpeedAfterDrop(vehicle, Vector3(kWind, 0.0, 0.0), M_PI / 2.0, kSeconds, &velocity);
  const double expected = kWind * (1.0 - std::exp(-drag_y * kSeconds / mass));  // 0.824 m/s
  // Measured 0.006 % apart (0.823814 m/s); with the front coefficient it would be 0.57 m/s.
  EXPECT_NEAR(velocity.x(), expected, 0.002 * expected);
  EXPECT_NEAR(velocity.y(), 0.0, 1e-6);
}

}  // namespace
}  // namespace bondline::sim
