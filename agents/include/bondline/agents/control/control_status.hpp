#pragma once
// Controllers return errors as values. A rejected input leaves the controller's
// state untouched, so the caller can keep flying on the previous output.
namespace bondline::control {

enum class ControlStatus { ok, non_finite_input, non_positive_dt };

template <class Output>
struct StepResult {
  ControlStatus status = ControlStatus::ok;
  Output output{};
  bool ok() const { return status == ControlStatus::ok; }
};

const char* toString(ControlStatus status);

}  // namespace bondline::control
