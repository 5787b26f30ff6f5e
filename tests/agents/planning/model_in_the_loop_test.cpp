// Model-in-the-loop correction (paper section 5.3) on the real simulated
// vehicle: an aggressive plan pitches the body; the corrected joint plan keeps
// the end-effector where the plan put it.
#include <gtest/gtest.h>

#include <limits>

#include "bondline/agents/planning/cubic_spline_path.hpp"
#include "bondline/agents/planning/dof_roles.hpp"
#include "bondline/agents/planning/model_in_the_loop.hpp"
#include "bondline/agents/planning/toppra.hpp"
#include "bondline/core/arm_kinematics.hpp"
#include "bondline/scenario/scenario_parameters.hpp"
#include "bondline/sim/vehicle_copy.hpp"

namespace bondline::planning {
namespace {

const std::vector<std::string> kNames{"x", "y", "z", "roll", "pitch", "yaw", "q1", "q2", "q3"};

struct Fixture {
  VehicleParameters vehicle;
  ControllerParameters controller;
};

Fixture manipulator() {
  const ScenarioParameters scenario = loadScenarioFile(std::string(BONDLINE_SOURCE_DIR) + "/configs/scenarios/contact_wall.yaml");
  for (const VehicleSetup& setup : scenario.vehicles) {
    if (setup.vehicle.arm) return Fixture{setup.vehicle, setup.controller};
  }
  throw std::runtime_error("contact_wall.yaml has no manipulator");
}

// A dash of `distance` metres forward at the optimal arm pose for delta = 0.
SampledTrajectory dash(const ArmParameters& arm, double distance, double speed, double acceleration) {
  const Vector3 joints = ArmKinematics(arm).optimalPose(0.0).joints;
  Eigen::MatrixXd waypoints(3, 9);
  waypoints.row(0) << 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, joints.x(), joints.y(), joints.z();
  waypoints.row(1) << distance / 2, 0.0, 2.0, 0.0, 0.0, 0.0, joints.x(), joints.y(), joints.z();
  waypoints.row(2) << distance, 0.0, 2.0, 0.0, 0.0, 0.0, joints.x(), joints.y(), joints.z();
  const auto path = CubicSplinePath::fromWaypoints(waypoints);
  EXPECT_TRUE(path.ok()) << path.message();
  ToppraLimits given;
  given.velocity.resize(9);
  given.acceleration.resize(9);
  given.velocity << speed, speed, 0.35, 1.0, 1.0, 0.5, 0.5, 0.5, 0.5;
  given.acceleration << acceleration, acceleration, 0.4, 1.0, 1.0, 0.3, 0.5, 0.5, 0.5;
  const ToppraLimits limits = plannedLimits(given, dofRoles(kNames, {}));
  const auto solution = solveToppra(path.value(), limits);
  EXPECT_TRUE(solution.ok()) << solution.message();
  const auto trajectory = sampleTrajectory(path.value(), solution.value());
  EXPECT_TRUE(trajectory.ok()) << trajectory.message();
  return trajectory.value();
}

TEST(ModelInTheLoop, GivenAnAggressiveDashWhenCorrectedThenTheEndEffectorTracksItsPlanBetter) {
  const Fixture fixture = manipulator();
  const sim::SimulatedVehicleCopyFactory copies(0.001, 9.80665, 7);
  const ModelInTheLoopCorrector corrector(fixture.vehicle, fixture.controller, 9.80665, copies);
  const auto columns = manipulatorDofColumns(kNames);
  ASSERT_TRUE(columns.ok());
  // 1.5 m/s^2 forward: the body pitches by up to ~0.26 rad.
  const SampledTrajectory plan = dash(*fixture.vehicle.arm, 4.0, 1.5, 1.5);

  const auto result = corrector.correct(plan, columns.value());
  ASSERT_TRUE(result.ok()) << result.message();
  const ModelCorrection& correction = result.value();
  const RehearsalTrace& before = correction.initial_flight;
  ASSERT_TRUE(correction.corrected_flight.has_value());
  const RehearsalTrace& after = *correction.corrected_flight;
  double max_pitch = 0.0;
  for (double pitch : before.pitch) max_pitch = std::max(max_pitch, std::abs(pitch));
  std::printf("max |pitch| %.3f rad; end-effector orientation rms %.4f -> %.4f rad (max %.4f -> %.4f), "
              "position rms %.4f -> %.4f m (max %.4f -> %.4f); closest IK %d; settle %.2f s\n",
              max_pitch, before.error.rms_orientation_rad, after.error.rms_orientation_rad,
              before.error.max_orientation_rad, after.error.max_orientation_rad, before.error.rms_position_m,
              after.error.rms_position_m, before.error.max_position_m, after.error.max_position_m,
              correction.closest_solutions, before.settle_time_s);

  // GIVEN a dash that really pitches the body
  EXPECT_GT(max_pitch, 0.15);
  EXPECT_TRUE(before.settled);
  // THEN the corrected flight's tool axis stays much closer to the plan's
  // (measured: rms 0.149 -> 0.064 rad; what is left is where the target lies
  // beyond the arm's reach and the closest solution is flown)
  EXPECT_LT(after.error.rms_orientation_rad, 0.6 * before.error.rms_orientation_rad);
  EXPECT_LT(after.error.max_orientation_rad, before.error.max_orientation_rad);
  // AND its position as well (measured: rms 0.091 -> 0.041 m)
  EXPECT_LT(after.error.rms_position_m, 0.6 * before.error.rms_position_m);
  // AND the corrected plan carries the recorded attitude and changed joints
  const int pitch_column = columns.value().pitch;
  EXPECT_GT(correction.corrected.position.col(pitch_column).cwiseAbs().maxCoeff(), 0.15);
  EXPECT_GT((correction.corrected.position.col(columns.value().q1) - plan.position.col(columns.value().q1))
                .cwiseAbs()
                .maxCoeff(),
            0.05);
}

TEST(ModelInTheLoop, GivenASecondPassWhenCorrectedThenTheAttitudeUnderTheCorrectionIsUsedAndTheErrorShrinks) {
  const Fixture fixture = manipulator();
  const sim::SimulatedVehicleCopyFactory copies(0.001, 9.80665, 7);
  const auto columns = manipulatorDofColumns(kNames).value();
  const SampledTrajectory plan = dash(*fixture.vehicle.arm, 4.0, 1.5, 1.5);
  RehearsalOptions one_pass;
  RehearsalOptions two_passes;
  two_passes.passes = 2;
  const auto once = ModelInTheLoopCorrector(fixture.vehicle, fixture.controller, 9.80665, copies, one_pass).correct(plan, columns);
  const auto twice =
      ModelInTheLoopCorrector(fixture.vehicle, fixture.controller, 9.80665, copies, two_passes).correct(plan, columns);
  ASSERT_TRUE(once.ok() && twice.ok());
  EXPECT_DOUBLE_EQ(once.value().initial_flight.error.rms_orientation_rad,
                   twice.value().initial_flight.error.rms_orientation_rad);  // the copies replay exactly
  ASSERT_TRUE(once.value().corrected_flight && twice.value().corrected_flight);
  EXPECT_LT(twice.value().corrected_flight->error.rms_orientation_rad,
            once.value().corrected_flight->error.rms_orientation_rad);
}

// Counts the physics steps of every copy it makes: the rehearsal's cost.
class CountingCopies final : public VehicleSimulationFactory {
 public:
  explicit CountingCopies(const VehicleSimulationFactory& copies) : copies_(copies) {}
  std::unique_ptr<VehicleSimulation> create(const VehicleParameters& vehicle, const Vector3& feet_position,
                                            double yaw) const override {
    return std::make_unique<Counted>(copies_.create(vehicle, feet_position, yaw), steps_);
  }
  long steps() const { return steps_; }

 private:
  class Counted final : public VehicleSimulation {
   public:
    Counted(std::unique_ptr<VehicleSimulation> copy, long& steps) : copy_(std::move(copy)), steps_(steps) {}
    VehicleHardware& hardware() override { return copy_->hardware(); }
    void step() override {
      ++steps_;
      copy_->step();
    }
    double timeSeconds() const override { return copy_->timeSeconds(); }
    double stepSeconds() const override { return copy_->stepSeconds(); }
    Pose trueBodyPose() const override { return copy_->trueBodyPose(); }
    Vector3 trueJointPositions() const override { return copy_->trueJointPositions(); }

   private:
    std::unique_ptr<VehicleSimulation> copy_;
    long& steps_;
  };
  const VehicleSimulationFactory& copies_;
  mutable long steps_ = 0;
};

void expectSameTrajectory(const SampledTrajectory& a, const SampledTrajectory& b) {
  ASSERT_EQ(a.time, b.time);
  EXPECT_TRUE(a.position == b.position);  // bit for bit, not within a tolerance
  EXPECT_TRUE(a.velocity == b.velocity);
  EXPECT_TRUE(a.acceleration == b.acceleration);
}

// The correction reads only the attitude at the plan's samples: without the
// settling after the plan and without the corrected plan's flight (what the
// approach skill asks for) it is the same plan, for less than half the steps.
TEST(ModelInTheLoop, GivenTheMeasurementsOffWhenCorrectedThenThePlanIsTheSameBitForBitInUnderHalfTheSteps) {
  const Fixture fixture = manipulator();
  const sim::SimulatedVehicleCopyFactory real_copies(0.001, 9.80665, 7);
  const CountingCopies full_copies(real_copies);
  const CountingCopies lean_copies(real_copies);
  const auto columns = manipulatorDofColumns(kNames).value();
  const SampledTrajectory plan = dash(*fixture.vehicle.arm, 4.0, 1.5, 1.5);
  RehearsalOptions lean;
  lean.measure_settling = false;
  lean.fly_corrected_plan = false;
  const auto full = ModelInTheLoopCorrector(fixture.vehicle, fixture.controller, 9.80665, full_copies).correct(plan, columns);
  const auto cheap =
      ModelInTheLoopCorrector(fixture.vehicle, fixture.controller, 9.80665, lean_copies, lean).correct(plan, columns);
  ASSERT_TRUE(full.ok() && cheap.ok());

  expectSameTrajectory(cheap.value().corrected, full.value().corrected);
  EXPECT_EQ(cheap.value().closest_solutions, full.value().closest_solutions);
  // AND the initial flight's samples are the same; only its settling is not measured
  const RehearsalTrace& lean_flight = cheap.value().initial_flight;
  const RehearsalTrace& full_flight = full.value().initial_flight;
  EXPECT_EQ(lean_flight.roll, full_flight.roll);
  EXPECT_EQ(lean_flight.pitch, full_flight.pitch);
  EXPECT_EQ(lean_flight.end_effector_position_error, full_flight.end_effector_position_error);
  EXPECT_DOUBLE_EQ(lean_flight.error.rms_orientation_rad, full_flight.error.rms_orientation_rad);
  EXPECT_TRUE(full_flight.settled);
  EXPECT_FALSE(lean_flight.settled);
  EXPECT_TRUE(full.value().corrected_flight.has_value());
  EXPECT_FALSE(cheap.value().corrected_flight.has_value());
  // AND it costs less than half the physics steps (one flight, no settling hold of 2 s)
  std::printf("copy steps: full %ld, lean %ld\n", full_copies.steps(), lean_copies.steps());
  EXPECT_LT(lean_copies.steps(), full_copies.steps() / 2);
}

// With two passes the first corrected plan's flight does feed the second
// correction: only the last flight is skipped, and the plan is the same.
TEST(ModelInTheLoop, GivenTwoPassesWithoutTheCorrectedFlightWhenCorrectedThenThePlanIsTheSameAsWithIt) {
  const Fixture fixture = manipulator();
  const sim::SimulatedVehicleCopyFactory copies(0.001, 9.80665, 7);
  const auto columns = manipulatorDofColumns(kNames).value();
  const SampledTrajectory plan = dash(*fixture.vehicle.arm, 4.0, 1.5, 1.5);
  RehearsalOptions full;
  full.passes = 2;
  RehearsalOptions lean = full;
  lean.measure_settling = false;
  lean.fly_corrected_plan = false;
  const auto with_flight = ModelInTheLoopCorrector(fixture.vehicle, fixture.controller, 9.80665, copies, full).correct(plan, columns);
  const auto without =
      ModelInTheLoopCorrector(fixture.vehicle, fixture.controller, 9.80665, copies, lean).correct(plan, columns);
  ASSERT_TRUE(with_flight.ok() && without.ok());
  expectSameTrajectory(without.value().corrected, with_flight.value().corrected);
  RehearsalOptions one_pass;
  const auto once = ModelInTheLoopCorrector(fixture.vehicle, fixture.controller, 9.80665, copies, one_pass).correct(plan, columns);
  ASSERT_TRUE(once.ok());
  // (and the second pass did change the plan: the flight it kept was needed)
  EXPECT_FALSE(once.value().corrected.position == without.value().corrected.position);
}

TEST(ModelInTheLoop, GivenAPlanWithoutJointsWhenColumnsAreResolvedThenTheMissingDofsAreNamed) {
  const auto columns = manipulatorDofColumns({"x", "y", "z", "yaw"});
  ASSERT_FALSE(columns.ok());
  EXPECT_NE(columns.message().find("q1, q2, q3"), std::string::npos) << columns.message();
}

TEST(ModelInTheLoop, GivenAPlanStartingOnTheGroundWhenRehearsedThenItIsRejected) {
  const Fixture fixture = manipulator();
  const sim::SimulatedVehicleCopyFactory copies(0.001, 9.80665, 7);
  const ModelInTheLoopCorrector corrector(fixture.vehicle, fixture.controller, 9.80665, copies);
  SampledTrajectory plan = dash(*fixture.vehicle.arm, 1.0, 0.5, 0.5);
  plan.position.col(2).setConstant(0.1);
  const auto result = corrector.rehearse(plan, manipulatorDofColumns(kNames).value());
  EXPECT_EQ(result.code(), PlanningCode::invalid_input);
}

// A sample the control stack refuses (not finite) is a plan that cannot be
// flown: the rehearsal says which sample instead of flying the one before it.
TEST(ModelInTheLoop, GivenAPlanWithANonFiniteSampleWhenRehearsedThenItIsRejectedNamingTheSample) {
  const Fixture fixture = manipulator();
  const sim::SimulatedVehicleCopyFactory copies(0.001, 9.80665, 7);
  const ModelInTheLoopCorrector corrector(fixture.vehicle, fixture.controller, 9.80665, copies);
  SampledTrajectory plan = dash(*fixture.vehicle.arm, 1.0, 0.5, 0.5);
  const auto columns = manipulatorDofColumns(kNames).value();
  plan.position(3, columns.x) = std::numeric_limits<double>::quiet_NaN();
  const auto result = corrector.rehearse(plan, columns);
  EXPECT_EQ(result.code(), PlanningCode::invalid_input);
  EXPECT_NE(result.message().find("sample 3 is not finite"), std::string::npos) << result.message();
}

}  // namespace
}  // namespace bondline::planning
