#pragma once
// Configuration problems are collected, not thrown one at a time: a user who
// gets every bad key in one message fixes the file in one pass.
#include <stdexcept>
#include <string>
#include <vector>

#include "bondline/core/field_issue.hpp"

namespace bondline {

class ConfigErrors {
 public:
  void add(std::string path, std::string reason) {
    issues_.push_back(FieldIssue{std::move(path), std::move(reason)});
  }
  void add(const std::vector<FieldIssue>& issues) { issues_.insert(issues_.end(), issues.begin(), issues.end()); }
  bool empty() const { return issues_.empty(); }
  const std::vector<FieldIssue>& issues() const { return issues_; }
  std::string message() const {
    std::string text;
    for (const FieldIssue& issue : issues_) text += issue.text() + "\n";
    return text;
  }

 private:
  std::vector<FieldIssue> issues_;
};

// Thrown only at the edge (loading entry points) when a file cannot be used.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(ConfigErrors errors)
      : std::runtime_error(errors.message()), errors_(std::move(errors)) {}
  const ConfigErrors& errors() const { return errors_; }

 private:
  ConfigErrors errors_;
};

}  // namespace bondline
