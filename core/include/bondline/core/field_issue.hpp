#pragma once
// One problem with one field of a configuration or a request: the same value
// for a scenario file, a mission request's 400 body, a mission's or a policy's
// validation and a snapshot that does not restore, so every layer reports a
// bad field the same way and the layers above can pass the list on unchanged.
#include <string>
#include <vector>

namespace bondline {

struct FieldIssue {
  std::string field;   // dotted path, e.g. "vehicles.manipulator.airframe.mass", "hints.detect_standoff_m"
  std::string reason;  // e.g. "must be within [0.1, 50] N, got 80"
  // "field: reason", or the reason alone when the problem belongs to no field.
  std::string text() const { return field.empty() ? reason : field + ": " + reason; }
};

// "a: x; b: y", for messages that name every problem on one line.
std::string joinFieldIssues(const std::vector<FieldIssue>& issues);

// The same issues with `prefix.` before each field (the section they were read from).
std::vector<FieldIssue> prefixFieldIssues(std::vector<FieldIssue> issues, const std::string& prefix);

}  // namespace bondline
