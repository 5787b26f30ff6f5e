// The control stack flying a simulated vehicle in the ODE world, closed loop.
#include <gtest/gtest.h>

#include <cmath>

#include "bondline/agents/control/flight_control_stack.hpp"
#include "bondline/core/units.hpp"
#include "bondline/sim/world.hpp"

namespace bondline {
namespace {

VehicleParameters vehicleOfType(VehicleType type) {
  VehicleParameters vehicle;
  vehicle.id = type == VehicleType::manipulator ? "manipulator" : "sprayer";
  vehicle.type = type;
  vehicle.airframe.rotors = makeRotorLayout("plus", 4, 0.314);
  if (type == VehicleType::manipulator) vehicle.arm = ArmParameters{};
  if (type == VehicleType::sprayer) vehicle.sprayer = SprayerPayloadParameters{};
  return vehicle;
}

// One vehicle in an empty world under its control stack.
class ClosedLoop {
 public:
  explicit ClosedLoop(VehicleType type)
      : world_(emptyWorld(), 5),
        vehicle_(world_.addVehicle(vehicleOfType(type), Vector3::Zero(), 0.0)),
        stack_(vehicle_.parameters(), ControllerParameters{}, kStandardGravity) {
    stack_.arm();
  }

  void setSetpoint(const Vector3& position, double yaw) {
    control::FlightSetpoint setpoint;
    setpoint.translation.position = position;
    setpoint.yaw = yaw;
    ASSERT_EQ(stack_.setFlightSetpoint(setpoint).code(), control::ControlCode::ok);
  }

  template <class Observer>
  void run(double seconds, Observer&& observe) {
    const int steps = static_cast<int>(std::lround(seconds / world_.stepSeconds()));
    for (int i = 0; i < steps; ++i) {
      control::absorbReadings(estimate_, vehicle_.read());
      vehicle_.write(stack_.update(world_.timeSeconds(), estimate_));
      world_.step();
      observe(world_.timeSeconds(), vehicle_.truth());
    }
  }
  void run(double seconds) {
    run(seconds, [](double, const sim::VehicleTruth&) {});
  }

 private:
  static WorldParameters emptyWorld() {
    WorldParameters world;
    world.bridge.clear();
    return world;
  }
  sim::World world_;
  sim::SimulatedVehicle& vehicle_;
  control::FlightControlStack stack_;
  control::VehicleEstimate estimate_;
};

class FlightTest : public ::testing::TestWithParam<VehicleType> {};

TEST_P(FlightTest, GivenHoverSetpointWhenSettledThenPositionHoldsWithinTwoCentimetresFor30Seconds) {
  ClosedLoop loop(GetParam());
  const Vector3 hover(0.0, 0.0, 2.0);
  loop.setSetpoint(hover, 0.0);
  loop.run(10.0);
  double worst = 0.0;
  loop.run(30.0, [&](double, const sim::VehicleTruth& truth) {
    worst = std::max(worst, (truth.pose.position - hover).norm());
  });
  EXPECT_LT(worst, 0.02);
}

TEST_P(FlightTest, GivenOneMetreStepInXThenSettlesWithinThreeSecondsWithLittleOvershoot) {
  ClosedLoop loop(GetParam());
  loop.setSetpoint(Vector3(0.0, 0.0, 2.0), 0.0);
  loop.run(10.0);
  loop.setSetpoint(Vector3(1.0, 0.0, 2.0), 0.0);
  double peak = 0.0;
  double last_outside_band = 0.0;
  const double start = 10.0;
  loop.run(8.0, [&](double time, const sim::VehicleTruth& truth) {
    peak = std::max(peak, truth.pose.position.x());
    if (std::abs(truth.pose.position.x() - 1.0) > 0.05) last_outside_band = time - start;
  });
  EXPECT_LT((peak - 1.0) / 1.0, 0.10) << "overshoot";
  EXPECT_LT(last_outside_band, 3.0) << "settling time into a 5 cm band";
}

TEST_P(FlightTest, GivenYawStepThenHeadingSettlesAndPositionHolds) {
  ClosedLoop loop(GetParam());
  loop.setSetpoint(Vector3(0.0, 0.0, 2.0), 0.0);
  loop.run(10.0);
  const double target = kPi / 2;
  loop.setSetpoint(Vector3(0.0, 0.0, 2.0), target);
  double worst_drift = 0.0;
  double peak = 0.0;
  double last_outside_band = 0.0;
  loop.run(8.0, [&](double time, const sim::VehicleTruth& truth) {
    const double yaw = eulerFromQuaternion(truth.pose.orientation).yaw;
    peak = std::max(peak, yaw);
    if (std::abs(yaw - target) > 0.05) last_outside_band = time - 10.0;
    worst_drift = std::max(worst_drift, (truth.pose.position - Vector3(0, 0, 2)).norm());
  });
  EXPECT_LT(last_outside_band, 4.0);
  EXPECT_LT(peak - target, 0.1 * target);
  EXPECT_LT(worst_drift, 0.1);
}

INSTANTIATE_TEST_SUITE_P(BothVehicles, FlightTest,
                         ::testing::Values(VehicleType::manipulator, VehicleType::sprayer),
                         [](const auto& info) { return toString(info.param); });

}  // namespace
}  // namespace bondline
