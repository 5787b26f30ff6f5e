#pragma once
// Planners return errors as values, like the controllers (control_status.hpp),
// but a planning error carries a message: the caller is usually a person
// with a CSV file, and "invalid input" alone does not say which number.
#include <string>
#include <utility>

namespace bondline::planning {

enum class PlanningStatus { ok, infeasible, invalid_input };

template <class Value>
struct PlanningResult {
  PlanningStatus status = PlanningStatus::ok;
  std::string message;  // empty when ok
  Value value{};
  bool ok() const { return status == PlanningStatus::ok; }

  static PlanningResult success(Value value) { return {PlanningStatus::ok, {}, std::move(value)}; }
  static PlanningResult failure(PlanningStatus status, std::string message) {
    return {status, std::move(message), Value{}};
  }
};

const char* toString(PlanningStatus status);

}  // namespace bondline::planning
