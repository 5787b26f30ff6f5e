#pragma once
// Perception stages return errors as values with a message, like the planner:
// a frame that cannot be used says why (which size, which value), and the
// stage's state is left as it was.
#include <string>
#include <utility>

namespace bondline::perception {

enum class PerceptionStatus {
  ok,
  invalid_input,        // sizes disagree, a non-finite number, bad intrinsics
  insufficient_depth,   // too few depth points inside the blob
  no_plane,             // RANSAC found no plane among the points
};

template <class Value>
struct PerceptionResult {
  PerceptionStatus status = PerceptionStatus::ok;
  std::string message;  // empty when ok
  Value value{};
  bool ok() const { return status == PerceptionStatus::ok; }

  static PerceptionResult success(Value value) { return {PerceptionStatus::ok, {}, std::move(value)}; }
  static PerceptionResult failure(PerceptionStatus status, std::string message) {
    return {status, std::move(message), Value{}};
  }
};

const char* toString(PerceptionStatus status);

}  // namespace bondline::perception
