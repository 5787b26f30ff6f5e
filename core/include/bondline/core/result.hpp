#pragma once
// Errors as values, in one shape for every layer: `Status<Code>` for a call
// that gives nothing back, `Result<Value, Code>` for one that does.
//
// Why values: a controller at 500 Hz-1 kHz that is handed a NaN must reject it
// and keep flying on what it had (PX4's update(state, setpoint, dt)); a planner
// that finds no trajectory, a request with a bad field, a mission command that
// does not fit the mission's state are ordinary answers the caller acts on
// (exit 2, HTTP 409, keep the previous setpoint), not something to unwind past
// (ruckig's errors as values). Exceptions remain for what nothing can run
// without (ConfigError, BusError) and for programming errors (std::logic_error).
//
// Why one template with a code per layer: what can go wrong differs per layer
// (a controller's non-finite input, a planner's infeasible path, the desk's
// conflict), so each layer has its own enum; how a failure is carried, tested,
// passed up and printed does not, so that is written once, here. A code enum
// has an `ok` enumerator; every other enumerator is a failure.
//
// Why [[nodiscard]] on the types: every function that returns one is then
// nodiscard without saying so, and dropping a failure is a compiler warning.
// A caller that really has nothing to do with one says so where it drops it:
// `std::ignore = call(); // why`.
//
// Why the message sits behind a pointer: the success path is the controllers'
// hot path. An ok Status is one enum and a null pointer: nothing to allocate,
// fill or free, and the message is empty by construction. A failure allocates
// its detail (message, field issues) only when it has one, so a controller
// rejecting NaN at 1 kHz with a bare code allocates nothing either.
//
// Why a failed Result may still hold a value: a rejecting controller returns
// its previous output with the rejection, so a caller that has to write the
// actuators this tick has something to write. Elsewhere the value of a failure
// is value-initialised; read it only where the layer documents what it holds.
#include <concepts>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "bondline/core/field_issue.hpp"

namespace bondline {

template <class Code>
concept ResultCode = std::is_enum_v<Code> && requires { Code::ok; };

template <ResultCode Code>
class [[nodiscard]] Status {
 public:
  Status() noexcept = default;  // ok
  static Status success() noexcept { return Status(); }
  // `issues`: the fields at fault, when the failure is about a request's or
  // a configuration's fields (core/field_issue.hpp).
  static Status failure(Code code, std::string message = {}, std::vector<FieldIssue> issues = {}) {
    if (code == Code::ok) throw std::logic_error("Status::failure with the ok code");
    Status status;
    status.code_ = code;
    if (!message.empty() || !issues.empty()) {
      status.detail_ = std::make_unique<Detail>(Detail{std::move(message), std::move(issues)});
    }
    return status;
  }

  Status(const Status& other) : code_(other.code_), detail_(other.detail_ ? std::make_unique<Detail>(*other.detail_) : nullptr) {}
  Status& operator=(const Status& other) {
    if (this != &other) *this = Status(other);
    return *this;
  }
  Status(Status&&) noexcept = default;
  Status& operator=(Status&&) noexcept = default;

  bool ok() const noexcept { return code_ == Code::ok; }
  explicit operator bool() const noexcept { return ok(); }
  Code code() const noexcept { return code_; }
  // Empty when ok.
  const std::string& message() const noexcept { return detail_ ? detail_->message : emptyMessage(); }
  const std::vector<FieldIssue>& issues() const noexcept { return detail_ ? detail_->issues : emptyIssues(); }

 private:
  struct Detail {
    std::string message;
    std::vector<FieldIssue> issues;
  };
  static const std::string& emptyMessage() noexcept {
    static const std::string empty;
    return empty;
  }
  static const std::vector<FieldIssue>& emptyIssues() noexcept {
    static const std::vector<FieldIssue> empty;
    return empty;
  }

  Code code_ = Code::ok;
  std::unique_ptr<Detail> detail_;
};

// `return failure(PlanningCode::invalid_input, "...");` in a function that
// returns a Status<PlanningCode> or a Result<Value, PlanningCode>.
template <ResultCode Code>
Status<Code> failure(Code code, std::string message = {}, std::vector<FieldIssue> issues = {}) {
  return Status<Code>::failure(code, std::move(message), std::move(issues));
}

template <class Value, ResultCode Code>
class [[nodiscard]] Result {
 public:
  // Success with a value-initialised value, as std::expected.
  Result()
    requires std::default_initializable<Value>
      : value_() {}
  // Success: `return value;`.
  Result(Value value) : value_(std::move(value)) {}  // NOLINT(google-explicit-constructor): like std::expected
  // A failure, passed on or made with failure(): `return failure(code, "...")`,
  // `if (!step) return step.status();`. The value is value-initialised.
  Result(Status<Code> failed)  // NOLINT(google-explicit-constructor)
    requires std::default_initializable<Value>
      : value_(), status_(checkedFailure(std::move(failed))) {}
  // A failure that still carries a value (a rejecting controller's previous output).
  Result(Status<Code> failed, Value fallback) : value_(std::move(fallback)), status_(checkedFailure(std::move(failed))) {}

  static Result success(Value value) { return Result(std::move(value)); }

  bool ok() const noexcept { return status_.ok(); }
  explicit operator bool() const noexcept { return ok(); }
  Code code() const noexcept { return status_.code(); }
  const std::string& message() const noexcept { return status_.message(); }
  const std::vector<FieldIssue>& issues() const noexcept { return status_.issues(); }
  const Status<Code>& status() const& noexcept { return status_; }
  Status<Code> status() && noexcept { return std::move(status_); }

  Value& value() & noexcept { return value_; }
  const Value& value() const& noexcept { return value_; }
  // By value, so `for (auto& x : make().value())` does not dangle.
  Value value() && { return std::move(value_); }

 private:
  static Status<Code> checkedFailure(Status<Code> status) {
    if (status.ok()) throw std::logic_error("Result built from an ok Status without a value");
    return status;
  }

  Value value_;
  Status<Code> status_;
};

}  // namespace bondline
