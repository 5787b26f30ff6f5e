#pragma once
// Configuration problems are collected, not thrown one at a time: a user who
// gets every bad key in one message fixes the file in one pass.
#include <stdexcept>
#include <string>
#include <vector>

namespace bondline {

struct ConfigIssue {
  std::string path;    // e.g. "vehicles.manipulator.airframe.mass"
  std::string reason;  // e.g. "must be > 0, got -2"
  std::string text() const { return path.empty() ? reason : path + ": " + reason; }
};

class ConfigErrors {
 public:
  void add(std::string path, std::string reason) {
    issues_.push_back(ConfigIssue{std::move(path), std::move(reason)});
  }
  bool empty() const { return issues_.empty(); }
  const std::vector<ConfigIssue>& issues() const { return issues_; }
  std::string message() const {
    std::string text;
    for (const ConfigIssue& issue : issues_) text += issue.text() + "\n";
    return text;
  }

 private:
  std::vector<ConfigIssue> issues_;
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
