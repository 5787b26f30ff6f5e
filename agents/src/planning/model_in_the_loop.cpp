#include "bondline/agents/planning/model_in_the_loop.hpp"

#include <algorithm>
#include <cmath>

#include "bondline/agents/control/flight_control_stack.hpp"
#include "bondline/core/arm_kinematics.hpp"

namespace bondline::planning {
namespace {

constexpr double kStartSpeedTolerance = 0.05;  // m/s: the hover at the start counts as still

Vector3 rowVector(const TrajectoryMatrix& matrix, int row, int a, int b, int c) {
  return Vector3(matrix(row, a), matrix(row, b), matrix(row, c));
}

double columnOrZero(const TrajectoryMatrix& matrix, int row, int column) {
  return column >= 0 ? matrix(row, column) : 0.0;
}

// The body pose the plan intends at a sample: its position and yaw, with the
// given roll and pitch (the plan's own carried values, or recorded ones).
Pose bodyPose(const SampledTrajectory& plan, const ManipulatorDofColumns& c, int row, double roll, double pitch) {
  return Pose{rowVector(plan.position, row, c.x, c.y, c.z), quaternionFromEuler(roll, pitch, plan.position(row, c.yaw))};
}

Pose plannedBodyPose(const SampledTrajectory& plan, const ManipulatorDofColumns& c, int row) {
  return bodyPose(plan, c, row, columnOrZero(plan.position, row, c.roll), columnOrZero(plan.position, row, c.pitch));
}

Vector3 plannedJoints(const SampledTrajectory& plan, const ManipulatorDofColumns& c, int row) {
  return rowVector(plan.position, row, c.q1, c.q2, c.q3);
}

double angleBetween(const Vector3& a, const Vector3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

EndEffectorError summarise(const std::vector<double>& position_errors, const std::vector<double>& orientation_errors) {
  EndEffectorError error;
  if (position_errors.empty()) return error;
  double position_squares = 0.0;
  double orientation_squares = 0.0;
  for (std::size_t i = 0; i < position_errors.size(); ++i) {
    position_squares += position_errors[i] * position_errors[i];
    orientation_squares += orientation_errors[i] * orientation_errors[i];
    error.max_position_m = std::max(error.max_position_m, position_errors[i]);
    error.max_orientation_rad = std::max(error.max_orientation_rad, orientation_errors[i]);
  }
  const double count = static_cast<double>(position_errors.size());
  error.rms_position_m = std::sqrt(position_squares / count);
  error.rms_orientation_rad = std::sqrt(orientation_squares / count);
  return error;
}

// Central differences inside, one-sided at the ends; the sample time is uniform.
void differentiate(const TrajectoryMatrix& position, int column, double dt, TrajectoryMatrix& derivative) {
  const int rows = static_cast<int>(position.rows());
  for (int k = 0; k < rows; ++k) {
    const int before = std::max(0, k - 1);
    const int after = std::min(rows - 1, k + 1);
    derivative(k, column) = after > before ? (position(after, column) - position(before, column)) /
                                                 (dt * static_cast<double>(after - before))
                                           : 0.0;
  }
}

}  // namespace

Result<ManipulatorDofColumns, PlanningCode> manipulatorDofColumns(const std::vector<std::string>& names) {
  ManipulatorDofColumns columns;
  const std::pair<const char*, int*> wanted[] = {
      {"x", &columns.x},         {"y", &columns.y},         {"z", &columns.z},
      {"roll", &columns.roll},   {"pitch", &columns.pitch}, {"yaw", &columns.yaw},
      {"q1", &columns.q1},       {"q2", &columns.q2},       {"q3", &columns.q3}};
  for (const auto& [name, column] : wanted) {
    const auto found = std::find(names.begin(), names.end(), name);
    if (found != names.end()) *column = static_cast<int>(found - names.begin());
  }
  std::string missing;
  for (const auto& [name, column] : wanted) {
    const bool optional = std::string_view(name) == "roll" || std::string_view(name) == "pitch";
    if (*column < 0 && !optional) missing += std::string(missing.empty() ? "" : ", ") + name;
  }
  if (!missing.empty()) {
    return failure(PlanningCode::invalid_input,
                   "model-in-the-loop correction needs the DoFs x, y, z, yaw, q1, q2, q3; missing: " + missing);
  }
  return columns;
}

ModelInTheLoopCorrector::ModelInTheLoopCorrector(const VehicleParameters& vehicle,
                                                 const ControllerParameters& controller, double gravity,
                                                 const VehicleSimulationFactory& copies, RehearsalOptions options)
    : vehicle_(vehicle), controller_(controller), gravity_(gravity), copies_(copies), options_(options) {}

Result<RehearsalTrace, PlanningCode> ModelInTheLoopCorrector::rehearse(const SampledTrajectory& plan,
                                                                       const ManipulatorDofColumns& columns) const {
  return fly(plan, plan, columns);
}

Result<RehearsalTrace, PlanningCode> ModelInTheLoopCorrector::fly(const SampledTrajectory& plan,
                                                                  const SampledTrajectory& intent,
                                                                  const ManipulatorDofColumns& columns) const {
  if (!vehicle_.arm) return failure(PlanningCode::invalid_input, "the vehicle has no arm to correct");
  const int samples = static_cast<int>(plan.time.size());
  if (samples < 2) return failure(PlanningCode::invalid_input, "the plan has fewer than 2 samples");
  if (intent.time.size() != plan.time.size()) {
    return failure(PlanningCode::invalid_input, "the intended and the flown plans differ in length");
  }
  const double sample_time = plan.time[1] - plan.time[0];
  const ArmKinematics kinematics(*vehicle_.arm);

  const Vector3 start = rowVector(plan.position, 0, columns.x, columns.y, columns.z);
  const double start_yaw = plan.position(0, columns.yaw);
  const double gear = vehicle_.airframe.landing_gear_height;
  if (start.z() < gear + 0.2) {
    return failure(PlanningCode::invalid_input, "the plan starts less than 0.2 m above the ground clearance");
  }
  std::unique_ptr<VehicleSimulation> copy = copies_.create(vehicle_, Vector3(start.x(), start.y(), 0.0), start_yaw);
  control::FlightControlStack stack(vehicle_, controller_, gravity_);
  control::VehicleEstimate estimate;
  // A setpoint the stack refuses (not finite) means a plan that cannot be flown: no rehearsal of it.
  if (!stack.setJointSetpoint(plannedJoints(plan, columns, 0))) {
    return failure(PlanningCode::invalid_input, "the plan's first joint positions are not finite");
  }
  stack.resetIntegrators();
  stack.arm();

  // Climb and settle at the start.
  const double climb_start = copy->timeSeconds();
  const double climb_duration = (start.z() - gear) / options_.climb_speed;
  double still_since = -1.0;
  while (true) {
    const double now = copy->timeSeconds();
    if (now - climb_start > options_.max_start_s) {
      return failure(PlanningCode::infeasible, "the simulated copy did not settle at the plan's start");
    }
    control::absorbReadings(estimate, copy->hardware().read());
    const double progress = std::clamp((now - climb_start) / climb_duration, 0.0, 1.0);
    control::FlightSetpoint setpoint;
    setpoint.translation.position = Vector3(start.x(), start.y(), gear + progress * (start.z() - gear));
    setpoint.translation.velocity = Vector3(0.0, 0.0, progress < 1.0 ? options_.climb_speed : 0.0);
    setpoint.yaw = start_yaw;
    if (!stack.setFlightSetpoint(setpoint)) {
      return failure(PlanningCode::invalid_input, "the plan's start pose is not finite");
    }
    copy->hardware().write(stack.update(now, estimate));
    copy->step();
    const Pose body = copy->trueBodyPose();
    const bool still = progress >= 1.0 && (body.position - start).norm() < options_.start_tolerance_m &&
                       estimate.linear_velocity.norm() < kStartSpeedTolerance;
    if (!still) {
      still_since = -1.0;
    } else if (still_since < 0.0) {
      still_since = now;
    } else if (now - still_since >= options_.start_hold_s) {
      break;
    }
  }

  // Fly the plan, recording at every sample.
  RehearsalTrace trace;
  const double plan_start = copy->timeSeconds();
  int recorded = 0;
  double settled_since = -1.0;
  while (true) {
    const double now = copy->timeSeconds();
    const double elapsed = now - plan_start;
    const int row = std::min(samples - 1, static_cast<int>(std::floor(elapsed / sample_time + 1e-9)));
    control::absorbReadings(estimate, copy->hardware().read());
    if (row >= recorded && recorded < samples) {
      // The state at the sample's time, before its setpoint takes effect.
      const Pose body = copy->trueBodyPose();
      const EulerAngles attitude = eulerFromQuaternion(body.orientation);
      const Pose actual = kinematics.endEffectorInWorld(body, copy->trueJointPositions());
      const Pose planned = kinematics.endEffectorInWorld(plannedBodyPose(intent, columns, recorded),
                                                         plannedJoints(intent, columns, recorded));
      trace.time.push_back(plan.time[recorded]);
      trace.roll.push_back(attitude.roll);
      trace.pitch.push_back(attitude.pitch);
      trace.end_effector_position_error.push_back((actual.position - planned.position).norm());
      trace.end_effector_orientation_error.push_back(
          angleBetween(actual.orientation * Vector3::UnitX(), planned.orientation * Vector3::UnitX()));
      trace.max_joint_tracking_error_rad =
          std::max(trace.max_joint_tracking_error_rad,
                   (copy->trueJointPositions() - plannedJoints(plan, columns, std::max(0, recorded - 1))).cwiseAbs().maxCoeff());
      ++recorded;
      // Every sample is recorded: nothing after this changes the trace's samples.
      if (recorded >= samples && !options_.measure_settling) break;
    }
    control::FlightSetpoint setpoint;
    setpoint.translation.position = rowVector(plan.position, row, columns.x, columns.y, columns.z);
    const bool ended = elapsed >= plan.time.back();
    if (!ended) {
      setpoint.translation.velocity = rowVector(plan.velocity, row, columns.x, columns.y, columns.z);
      setpoint.translation.acceleration = rowVector(plan.acceleration, row, columns.x, columns.y, columns.z);
    }
    setpoint.yaw = plan.position(row, columns.yaw);
    const bool flyable =
        stack.setFlightSetpoint(setpoint).ok() &&
        stack.setJointSetpoint(plannedJoints(plan, columns, row),
                               ended ? Vector3::Zero() : rowVector(plan.velocity, row, columns.q1, columns.q2, columns.q3))
            .ok();
    if (!flyable) return failure(PlanningCode::invalid_input, "the plan's sample " + std::to_string(row) + " is not finite");
    copy->hardware().write(stack.update(now, estimate));
    copy->step();

    if (ended && recorded >= samples) {
      const EulerAngles attitude = eulerFromQuaternion(copy->trueBodyPose().orientation);
      const bool level = std::abs(attitude.roll) < options_.attitude_settle_rad &&
                         std::abs(attitude.pitch) < options_.attitude_settle_rad;
      const double after_end = elapsed - plan.time.back();
      if (!level) {
        settled_since = -1.0;
      } else if (settled_since < 0.0) {
        settled_since = after_end;
      }
      if (settled_since >= 0.0 && after_end - settled_since >= options_.settle_hold_s) {
        trace.settled = true;
        trace.settle_time_s = settled_since;
        break;
      }
      if (after_end > options_.max_settle_s) {
        trace.settle_time_s = after_end;
        break;
      }
    }
  }
  trace.error = summarise(trace.end_effector_position_error, trace.end_effector_orientation_error);
  return trace;
}

SampledTrajectory ModelInTheLoopCorrector::correctedFor(const SampledTrajectory& plan, const RehearsalTrace& flown,
                                                         const ManipulatorDofColumns& columns,
                                                         int& closest_solutions) const {
  const ArmKinematics kinematics(*vehicle_.arm);
  const Pose base_in_body = kinematics.baseInBody();
  SampledTrajectory corrected = plan;
  const int samples = static_cast<int>(plan.time.size());
  Vector3 previous = plannedJoints(plan, columns, 0);
  closest_solutions = 0;
  for (int k = 0; k < samples; ++k) {
    const Pose planned_end_effector =
        kinematics.endEffectorInWorld(plannedBodyPose(plan, columns, k), plannedJoints(plan, columns, k));
    const Pose flown_body = bodyPose(plan, columns, k, flown.roll[k], flown.pitch[k]);
    // Eq. (21).
    const Pose end_effector_in_base = base_in_body.inverse().compose(flown_body.inverse().compose(planned_end_effector));
    const Vector3 axis = end_effector_in_base.orientation * Vector3::UnitX();
    const ArmInverseKinematics solution = kinematics.inverse(
        Vector2(end_effector_in_base.position.x(), end_effector_in_base.position.y()), std::atan2(axis.y(), axis.x()),
        previous);
    if (!solution.exact) ++closest_solutions;
    previous = solution.joints;
    corrected.position(k, columns.q1) = solution.joints.x();
    corrected.position(k, columns.q2) = solution.joints.y();
    corrected.position(k, columns.q3) = solution.joints.z();
    if (columns.roll >= 0) corrected.position(k, columns.roll) = flown.roll[k];
    if (columns.pitch >= 0) corrected.position(k, columns.pitch) = flown.pitch[k];
  }
  const double sample_time = plan.time[1] - plan.time[0];
  for (int column : {columns.q1, columns.q2, columns.q3, columns.roll, columns.pitch}) {
    if (column < 0) continue;
    differentiate(corrected.position, column, sample_time, corrected.velocity);
    differentiate(corrected.velocity, column, sample_time, corrected.acceleration);
  }
  return corrected;
}

Result<ModelCorrection, PlanningCode> ModelInTheLoopCorrector::correct(const SampledTrajectory& plan,
                                                                       const ManipulatorDofColumns& columns) const {
  Result<RehearsalTrace, PlanningCode> flown = rehearse(plan, columns);
  if (!flown.ok()) return flown.status();
  ModelCorrection correction;
  correction.initial_flight = flown.value();
  // Moving the arm moves the vehicle's centre of mass and reacts on the body,
  // so the corrected plan tilts a little differently from the one recorded:
  // each further pass records the attitude under the previous correction.
  const int passes = std::max(1, options_.passes);
  for (int pass = 0; pass < passes; ++pass) {
    correction.corrected = correctedFor(plan, flown.value(), columns, correction.closest_solutions);
    // The last pass's flight feeds no further correction: it only measures.
    if (pass == passes - 1 && !options_.fly_corrected_plan) return correction;
    // Judged against the original intent, not against its own joint columns.
    flown = fly(correction.corrected, plan, columns);
    if (!flown.ok()) return flown.status();
  }
  correction.corrected_flight = std::move(flown.value());
  return correction;
}

}  // namespace bondline::planning
