#pragma once
// Errors as values for the behaviors layer. Inputs from outside (times, snapshots,
// mission specs, operator commands) are checked and answered with a message that
// says what was wrong; programming errors while building a state table throw
// std::logic_error, because no caller could recover from them.
#include <optional>
#include <string>
#include <utility>

namespace bondline::behaviors {

class BehaviorStatus {
 public:
  static BehaviorStatus success() { return BehaviorStatus(); }
  static BehaviorStatus failure(std::string message) { return BehaviorStatus(std::move(message)); }

  bool ok() const { return !message_.has_value(); }
  explicit operator bool() const { return ok(); }
  // Empty when ok.
  const std::string& message() const {
    static const std::string empty;
    return message_ ? *message_ : empty;
  }

 private:
  BehaviorStatus() = default;
  explicit BehaviorStatus(std::string message) : message_(std::move(message)) {}
  std::optional<std::string> message_;
};

template <class Value>
class BehaviorResult {
 public:
  static BehaviorResult success(Value value) { return BehaviorResult(std::move(value), {}); }
  static BehaviorResult failure(std::string message) { return BehaviorResult(std::nullopt, std::move(message)); }

  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  Value& value() { return *value_; }
  const Value& value() const { return *value_; }
  const std::string& message() const { return message_; }

 private:
  BehaviorResult(std::optional<Value> value, std::string message)
      : value_(std::move(value)), message_(std::move(message)) {}
  std::optional<Value> value_;
  std::string message_;
};

}  // namespace bondline::behaviors
