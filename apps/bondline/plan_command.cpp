#include "plan_command.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "bondline/agents/planning/cubic_spline_path.hpp"
#include "bondline/agents/planning/dof_roles.hpp"
#include "bondline/agents/planning/model_in_the_loop.hpp"
#include "bondline/agents/planning/toppra.hpp"
#include "bondline/agents/planning/trajectory_sampler.hpp"
#include "bondline/sim/vehicle_copy.hpp"

namespace bondline::apps {
namespace {

using namespace bondline::planning;

constexpr int kExitPlanned = 0;
constexpr int kExitNoPlan = 1;
constexpr int kExitBadInput = 2;

// Bad input, with the message that says where.
struct InputError {
  std::string message;
};

std::string formatNumber(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);  // shortest round-trip form
  return std::string(buffer, result.ptr);
}

std::string trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t\r");
  return std::string(text.substr(first, last - first + 1));
}

std::vector<std::string> splitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(
        trim(std::string_view(line).substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) return cells;
    start = comma + 1;
  }
}

// Rows are numbered as an editor shows the file's lines: the header is row 1.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<int> row_numbers;
};

std::string where(const std::string& path, int row, std::size_t column, const std::vector<std::string>& header) {
  std::string text = path + " row " + std::to_string(row) + ", column " + std::to_string(column + 1);
  if (column < header.size() && !header[column].empty()) text += " (" + header[column] + ")";
  return text;
}

std::optional<double> parseNumber(const std::string& cell) {
  const char* begin = cell.data() + (!cell.empty() && cell.front() == '+' ? 1 : 0);
  const char* end = cell.data() + cell.size();
  double value = 0.0;
  const auto [stop, error] = std::from_chars(begin, end, value);
  if (error != std::errc{} || stop != end || begin == end) return std::nullopt;
  return value;
}

CsvTable readCsv(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw InputError{path + ": cannot open the file"};
  CsvTable table;
  std::string line;
  int row = 0;
  while (std::getline(file, line)) {
    ++row;
    if (trim(line).empty()) continue;
    std::vector<std::string> cells = splitCells(line);
    if (table.header.empty()) {
      for (std::size_t column = 0; column < cells.size(); ++column) {
        if (cells[column].empty()) throw InputError{where(path, row, column, {}) + ": empty DoF name"};
        for (std::size_t other = 0; other < column; ++other) {
          if (cells[other] == cells[column]) {
            throw InputError{where(path, row, column, {}) + ": DoF '" + cells[column] + "' appears twice"};
          }
        }
      }
      table.header = std::move(cells);
      continue;
    }
    if (cells.size() != table.header.size()) {
      const std::size_t column = std::min(cells.size(), table.header.size());
      throw InputError{where(path, row, column, table.header) + ": " + std::to_string(cells.size()) +
                       " values, the header has " + std::to_string(table.header.size())};
    }
    std::vector<double> values;
    for (std::size_t column = 0; column < cells.size(); ++column) {
      const std::optional<double> value = parseNumber(cells[column]);
      if (!value)
        throw InputError{where(path, row, column, table.header) + ": '" + cells[column] + "' is not a number"};
      if (!std::isfinite(*value)) {
        throw InputError{where(path, row, column, table.header) + ": '" + cells[column] + "' is not finite"};
      }
      values.push_back(*value);
    }
    table.rows.push_back(std::move(values));
    table.row_numbers.push_back(row);
  }
  if (table.header.empty()) throw InputError{path + " row 1: no header row (the file is empty)"};
  return table;
}

struct PlanInput {
  std::vector<std::string> names;
  Eigen::MatrixXd waypoints;
  ToppraLimits given;  // as read
  std::vector<DofRole> roles;
  ToppraLimits limits;  // as planned: +infinity for carried and step DoFs
};

std::vector<std::string> namesWithRole(const PlanInput& input, DofRole role) {
  std::vector<std::string> names;
  for (const int dof : dofsWithRole(input.roles, role)) names.push_back(input.names[static_cast<std::size_t>(dof)]);
  return names;
}

PlanInput readInput(const PlanOptions& options) {
  if (options.waypoints_path.empty()) throw InputError{"--waypoints: required"};
  if (options.limits_path.empty()) throw InputError{"--limits: required"};
  if (!(options.sample_time > 0.0) || !std::isfinite(options.sample_time)) {
    throw InputError{"--ts: must be > 0, got " + formatNumber(options.sample_time)};
  }
  if (options.gridpoints != 0 && options.gridpoints < 3) {
    throw InputError{"--gridpoints: must be >= 3, got " + std::to_string(options.gridpoints)};
  }
  const CsvTable waypoints = readCsv(options.waypoints_path);
  if (waypoints.rows.size() < 2) {
    throw InputError{options.waypoints_path + ": needs at least 2 waypoint rows, found " +
                     std::to_string(waypoints.rows.size())};
  }
  const CsvTable limits = readCsv(options.limits_path);
  for (std::size_t column = 0; column < std::max(limits.header.size(), waypoints.header.size()); ++column) {
    const std::string got = column < limits.header.size() ? limits.header[column] : "(nothing)";
    const std::string wanted = column < waypoints.header.size() ? waypoints.header[column] : "(nothing)";
    if (got != wanted) {
      throw InputError{where(options.limits_path, 1, column, {}) + ": header '" + got + "' does not match '" + wanted +
                       "' in " + options.waypoints_path};
    }
  }
  if (limits.rows.size() != 2) {
    // The first extra row, or where the missing one should be.
    const int row = limits.rows.size() > 2 ? limits.row_numbers[2]
                    : limits.rows.empty()  ? 2
                                           : limits.row_numbers.back() + 1;
    throw InputError{options.limits_path + " row " + std::to_string(row) +
                     ": needs exactly 2 rows (velocity limits, then acceleration limits), found " +
                     std::to_string(limits.rows.size())};
  }
  PlanInput input;
  input.names = waypoints.header;
  const auto dofs = static_cast<Eigen::Index>(input.names.size());
  input.waypoints.resize(static_cast<Eigen::Index>(waypoints.rows.size()), dofs);
  for (std::size_t i = 0; i < waypoints.rows.size(); ++i) {
    for (Eigen::Index j = 0; j < dofs; ++j) {
      input.waypoints(static_cast<Eigen::Index>(i), j) = waypoints.rows[i][static_cast<std::size_t>(j)];
    }
  }
  input.given = {Eigen::VectorXd(dofs), Eigen::VectorXd(dofs)};
  for (Eigen::Index j = 0; j < dofs; ++j) {
    const auto column = static_cast<std::size_t>(j);
    for (int kind = 0; kind < 2; ++kind) {
      const double value = limits.rows[static_cast<std::size_t>(kind)][column];
      if (!(value > 0.0)) {
        throw InputError{
            where(options.limits_path, limits.row_numbers[static_cast<std::size_t>(kind)], column, limits.header) +
            ": " + (kind == 0 ? "velocity" : "acceleration") + " limit must be > 0, got " + formatNumber(value)};
      }
      (kind == 0 ? input.given.velocity : input.given.acceleration)[j] = value;
    }
  }
  for (const std::string& name : options.step_dofs) {
    const auto found = std::find(input.names.begin(), input.names.end(), name);
    if (found == input.names.end()) {
      std::string known;
      for (const auto& other : input.names) known += (known.empty() ? "" : ", ") + other;
      throw InputError{"--step-dofs: no DoF '" + name + "' in " + options.waypoints_path + " row 1 (DoFs: " + known +
                       ")"};
    }
    // A step moves only between the last two waypoints: no force before contact.
    const auto column = static_cast<std::size_t>(found - input.names.begin());
    for (std::size_t i = 1; i + 1 < waypoints.rows.size(); ++i) {
      if (waypoints.rows[i][column] != waypoints.rows[0][column]) {
        throw InputError{where(options.waypoints_path, waypoints.row_numbers[i], column, waypoints.header) +
                         ": step DoF changes before the final waypoint (from " +
                         formatNumber(waypoints.rows[0][column]) + " to " + formatNumber(waypoints.rows[i][column]) +
                         "); a step moves only between the last two waypoints"};
      }
    }
  }
  input.roles = dofRoles(input.names, options.step_dofs);
  input.limits = plannedLimits(input.given, input.roles);
  return input;
}

void appendNumber(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

bool writeTrajectory(const std::string& path, const std::vector<std::string>& names, const SampledTrajectory& t) {
  std::string text = "t";
  for (const char* suffix : {"", "_d", "_dd"}) {
    for (const auto& name : names) text += "," + name + suffix;
  }
  text += "\n";
  for (Eigen::Index k = 0; k < t.position.rows(); ++k) {
    appendNumber(text, t.time[static_cast<std::size_t>(k)]);
    for (const TrajectoryMatrix* matrix : {&t.position, &t.velocity, &t.acceleration}) {
      for (Eigen::Index j = 0; j < matrix->cols(); ++j) {
        text += ',';
        appendNumber(text, (*matrix)(k, j));
      }
    }
    text += '\n';
  }
  std::ofstream file(path, std::ios::binary);
  file << text;
  return static_cast<bool>(file);
}

nlohmann::ordered_json flightSummary(const RehearsalTrace& trace) {
  double max_pitch = 0.0;
  double max_roll = 0.0;
  for (std::size_t k = 0; k < trace.pitch.size(); ++k) {
    max_pitch = std::max(max_pitch, std::abs(trace.pitch[k]));
    max_roll = std::max(max_roll, std::abs(trace.roll[k]));
  }
  nlohmann::ordered_json summary;
  summary["end_effector_rms_position_m"] = trace.error.rms_position_m;
  summary["end_effector_max_position_m"] = trace.error.max_position_m;
  summary["end_effector_rms_orientation_rad"] = trace.error.rms_orientation_rad;
  summary["end_effector_max_orientation_rad"] = trace.error.max_orientation_rad;
  summary["max_abs_pitch_rad"] = max_pitch;
  summary["max_abs_roll_rad"] = max_roll;
  summary["max_joint_tracking_error_rad"] = trace.max_joint_tracking_error_rad;
  summary["attitude_settled"] = trace.settled;
  summary["settle_time_s"] = trace.settle_time_s;
  return summary;
}

}  // namespace

int runPlanCommand(const PlanOptions& options) {
  PlanInput input;
  try {
    input = readInput(options);
  } catch (const InputError& error) {
    std::cerr << "error: " << error.message << "\n";
    return kExitBadInput;
  }
  const auto path = CubicSplinePath::fromWaypoints(input.waypoints);
  if (!path.ok()) {
    std::cerr << "error: " << options.waypoints_path << ": " << path.message() << "\n";
    return kExitBadInput;
  }
  // The parametrisation alone is timed: not the files, not the sampling.
  const auto started = std::chrono::steady_clock::now();
  const auto solution = solveToppra(path.value(), input.limits, {options.gridpoints});
  const double solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  if (!solution.ok()) {
    std::cerr << "error: no trajectory: " << solution.message() << "\n";
    return solution.code() == PlanningCode::invalid_input ? kExitBadInput : kExitNoPlan;
  }
  const auto trajectory = sampleTrajectory(
      path.value(), solution.value(), {options.sample_time, kDefaultStepRate, dofsWithRole(input.roles, DofRole::step)});
  if (!trajectory.ok()) {
    std::cerr << "error: " << trajectory.message() << "\n";
    return trajectory.code() == PlanningCode::invalid_input ? kExitBadInput : kExitNoPlan;
  }
  std::optional<ModelCorrection> correction;
  if (options.model_correction) {
    const ModelCorrectionOptions& model = *options.model_correction;
    const auto columns = manipulatorDofColumns(input.names);
    if (!columns.ok()) {
      std::cerr << "error: --model-correct: " << options.waypoints_path << ": " << columns.message() << "\n";
      return kExitBadInput;
    }
    const sim::SimulatedVehicleCopyFactory copies(model.step_s, model.gravity, model.seed);
    RehearsalOptions rehearsal;
    rehearsal.passes = model.passes;
    const auto corrected =
        ModelInTheLoopCorrector(model.vehicle, model.controller, model.gravity, copies, rehearsal)
            .correct(trajectory.value(), columns.value());
    if (!corrected.ok()) {
      std::cerr << "error: --model-correct: " << corrected.message() << "\n";
      return corrected.code() == PlanningCode::invalid_input ? kExitBadInput : kExitNoPlan;
    }
    correction = corrected.value();
  }
  const SampledTrajectory& written = correction ? correction->corrected : trajectory.value();
  if (!options.output_path.empty() && !writeTrajectory(options.output_path, input.names, written)) {
    std::cerr << "error: --out " << options.output_path << ": cannot write the file\n";
    return kExitBadInput;
  }
  const LimitRatios ratios = maxLimitRatios(trajectory.value(), input.limits);
  nlohmann::ordered_json report;
  report["duration_s"] = trajectory.value().duration;
  report["path_duration_s"] = trajectory.value().path_duration;
  report["gridpoints"] = solution.value().gridpointCount();
  report["solve_time_ms"] = solve_ms;
  report["samples"] = trajectory.value().time.size();
  report["sample_time_s"] = options.sample_time;
  report["max_velocity_ratio"] = ratios.velocity;
  report["max_acceleration_ratio"] = ratios.acceleration;
  report["slowdown"] = solution.value().slowdown;
  report["dofs"] = input.names;
  report["planned_dofs"] = namesWithRole(input, DofRole::planned);
  report["carried_dofs"] = namesWithRole(input, DofRole::carried);
  report["step_dofs"] = namesWithRole(input, DofRole::step);
  report["output"] =
      options.output_path.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(options.output_path);
  if (correction) {
    nlohmann::ordered_json model;
    model["vehicle"] = options.model_correction->vehicle.id;
    model["passes"] = options.model_correction->passes;
    model["closest_solutions"] = correction->closest_solutions;
    model["initial_flight"] = flightSummary(correction->initial_flight);
    model["corrected_flight"] = flightSummary(*correction->corrected_flight);  // flown: the default options
    report["model_correction"] = model;
  }
  std::cout << report.dump(2) << "\n";
  return kExitPlanned;
}

}  // namespace bondline::apps
