#include "bondline/agents/skills/approach_skill.hpp"

#include <algorithm>
#include <cmath>

#include "bondline/agents/contact/approach_geometry.hpp"
#include "bondline/agents/planning/cubic_spline_path.hpp"
#include "bondline/agents/planning/dof_roles.hpp"
#include "bondline/agents/planning/model_in_the_loop.hpp"
#include "bondline/agents/planning/toppra.hpp"

namespace bondline::skills {
namespace {

enum Column { kX, kY, kZ, kRoll, kPitch, kYaw, kQ1, kQ2, kQ3, kColumns };
const std::vector<std::string> kNames{"x", "y", "z", "roll", "pitch", "yaw", "q1", "q2", "q3"};

Vector3 columns3(const planning::TrajectoryMatrix& matrix, int row, int first) {
  return Vector3(matrix(row, first), matrix(row, first + 1), matrix(row, first + 2));
}

}  // namespace

ApproachPlan planApproach(const ApproachProblem& problem) {
  ApproachPlan plan;
  const auto fail = [&](std::string reason) {
    plan.trajectory.reset();
    plan.failure = std::move(reason);
    return plan;
  };
  if (!problem.vehicle.arm || !problem.kinematics) return fail("the vehicle has no arm");
  const Vector3 normal = problem.normal.normalized();
  const double start_yaw = eulerFromQuaternion(problem.start_pose.orientation).yaw;
  const contact::ApproachGeometry geometry = contact::approachGeometry(*problem.kinematics, normal, start_yaw);
  const Vector3 standoff = problem.target + problem.parameters.contact.standoff_m * normal;
  const Vector3 body_end =
      standoff - Quaternion(Eigen::AngleAxisd(geometry.yaw, Vector3::UnitZ())) * geometry.end_effector_in_body;
  const Vector3& start = problem.start_pose.position;
  const Vector3& joints = problem.start_joints;
  const double end_yaw = start_yaw + wrapAngle(geometry.yaw - start_yaw);

  Eigen::MatrixXd waypoints(3, kColumns);
  const auto row = [&](int index, const Vector3& position, double yaw, const Vector3& q) {
    waypoints.row(index) << position.x(), position.y(), position.z(), 0.0, 0.0, yaw, q.x(), q.y(), q.z();
  };
  row(0, start, start_yaw, joints);
  row(1, 0.5 * (start + body_end), 0.5 * (start_yaw + end_yaw), geometry.joints);
  row(2, body_end, end_yaw, geometry.joints);
  const auto path = planning::CubicSplinePath::fromWaypoints(waypoints);
  if (!path.ok()) return fail("approach path: " + path.message());
  const ApproachSkillParameters& limits = problem.parameters.approach;
  planning::ToppraLimits given;
  given.velocity.resize(kColumns);
  given.acceleration.resize(kColumns);
  given.velocity << limits.linear_speed, limits.linear_speed, limits.vertical_speed, 1.0, 1.0, limits.yaw_rate,
      limits.joint_rate, limits.joint_rate, limits.joint_rate;
  given.acceleration << limits.linear_acceleration, limits.linear_acceleration, limits.vertical_acceleration, 1.0, 1.0,
      limits.yaw_acceleration, limits.joint_acceleration, limits.joint_acceleration, limits.joint_acceleration;
  const auto solution = planning::solveToppra(path.value(), planning::plannedLimits(given, planning::dofRoles(kNames, {})));
  if (!solution.ok()) return fail("approach time parametrisation: " + solution.message());
  auto sampled = planning::sampleTrajectory(path.value(), solution.value());
  if (!sampled.ok()) return fail("approach sampling: " + sampled.message());
  plan.trajectory = std::move(sampled.value());
  if (problem.copies && limits.model_correction) {
    // The skill flies the corrected plan and reports the initial rehearsal's
    // errors only: the settling after the plan and a flight of the corrected
    // plan would change nothing it flies (see model_in_the_loop.hpp).
    planning::RehearsalOptions rehearsal;
    rehearsal.measure_settling = false;
    rehearsal.fly_corrected_plan = false;
    const planning::ModelInTheLoopCorrector corrector(problem.vehicle, problem.controller, problem.gravity,
                                                      *problem.copies, rehearsal);
    const auto columns = planning::manipulatorDofColumns(kNames);
    const auto correction = corrector.correct(*plan.trajectory, columns.value());
    if (!correction.ok()) return fail("model-in-the-loop correction: " + correction.message());
    plan.trajectory = correction.value().corrected;
    plan.report.corrected = true;
    plan.report.initial_rms_orientation_rad = correction.value().initial_flight.error.rms_orientation_rad;
    plan.report.initial_rms_position_m = correction.value().initial_flight.error.rms_position_m;
  }
  plan.report.duration_s = plan.trajectory->duration;
  return plan;
}

ApproachSkill::ApproachSkill(const VehicleParameters& vehicle, std::shared_ptr<const ArmKinematics> kinematics,
                             const ControllerParameters& controller, double gravity,
                             const VehicleSimulationFactory* copies, const Vector3& target, const Vector3& normal,
                             const SkillParameters& parameters, ComputeWorker& worker)
    : vehicle_(vehicle), kinematics_(std::move(kinematics)), controller_(controller), gravity_(gravity), copies_(copies), target_(target),
      normal_(normal.normalized()), parameters_(parameters), worker_(worker) {}

SkillTick ApproachSkill::holdWhilePlanning() const {
  SkillTick tick;
  tick.command.setpoint.translation.position = hold_pose_.position;
  tick.command.setpoint.yaw = eulerFromQuaternion(hold_pose_.orientation).yaw;
  tick.command.armed = true;
  tick.command.tracking = true;
  if (vehicle_.arm) tick.command.joints = hold_joints_;
  return tick;
}

SkillTick ApproachSkill::update(const SkillInputs& inputs) {
  if (!ticket_.valid()) {
    // The plan leaves from where the vehicle is; meanwhile it keeps flying its last setpoint.
    hold_pose_ = inputs.estimate.pose;
    if (inputs.flown) {
      hold_pose_.position = inputs.flown->translation.position;
      hold_pose_.orientation = Quaternion(Eigen::AngleAxisd(inputs.flown->yaw, Vector3::UnitZ()));
    }
    hold_joints_ = inputs.estimate.joint_positions;
    if (!vehicle_.arm) {
      fail(SkillFailure::rejected, "the vehicle has no arm");
      return holdWhilePlanning();
    }
    auto problem = std::make_shared<ApproachProblem>(ApproachProblem{vehicle_, kinematics_, controller_, gravity_, copies_,
                                                                     parameters_, target_, normal_, inputs.estimate.pose,
                                                                     hold_joints_});
    result_ = std::make_shared<ApproachPlan>();
    ticket_ = worker_.start(inputs.time_s, [problem, result = result_] { *result = planApproach(*problem); });
  }
  if (!trajectory_) {
    if (phase() != SkillPhase::running || !worker_.ready(ticket_, inputs.time_s)) return holdWhilePlanning();
    report_ = result_->report;
    if (!result_->trajectory) {
      fail(SkillFailure::planning, result_->failure);
      return holdWhilePlanning();
    }
    trajectory_ = std::move(result_->trajectory);
    result_.reset();
    start_s_ = inputs.time_s;
  }
  SkillTick tick;
  const planning::SampledTrajectory& trajectory = *trajectory_;
  const double elapsed = inputs.time_s - start_s_;
  const int samples = static_cast<int>(trajectory.time.size());
  const double sample_time = samples > 1 ? trajectory.time[1] - trajectory.time[0] : 0.01;
  const int row = std::clamp(static_cast<int>(std::floor(elapsed / sample_time + 1e-9)), 0, samples - 1);
  const bool ended = elapsed >= trajectory.duration;
  tick.command.armed = true;
  tick.command.tracking = true;
  tick.command.setpoint.translation.position = columns3(trajectory.position, row, kX);
  if (!ended) {
    tick.command.setpoint.translation.velocity = columns3(trajectory.velocity, row, kX);
    tick.command.setpoint.translation.acceleration = columns3(trajectory.acceleration, row, kX);
    tick.joint_rates = columns3(trajectory.velocity, row, kQ1);
  }
  tick.command.setpoint.yaw = trajectory.position(row, kYaw);
  tick.command.joints = columns3(trajectory.position, row, kQ1);
  const double total = trajectory.duration + parameters_.approach.settle_s;
  report(std::min(1.0, elapsed / total), std::max(0.0, total - elapsed));
  if (elapsed >= total) succeed();
  return tick;
}

}  // namespace bondline::skills
