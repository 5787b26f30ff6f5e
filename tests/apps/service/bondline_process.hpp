#pragma once
// The end-to-end tests' harness: the built bondline executable (BONDLINE_BINARY)
// as a child process, the way a user or a service manager runs it. stdout is a
// pipe the test reads lines from (the one-line start-up announcements of
// `serve` and `sim`); stderr goes to a log file the test prints when it fails.
//
// Every wait is bounded; the destructor kills (SIGKILL) and reaps a child that
// is still running, so a failing test never leaves a process behind.
#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace bondline::testing {

class BondlineProcess {
 public:
  // Starts `bondline <arguments...>`; throws std::runtime_error when it cannot
  // be spawned. `name` labels the stderr log (<temp dir>/<name>-<pid>.log).
  BondlineProcess(const std::string& name, const std::vector<std::string>& arguments);
  ~BondlineProcess();
  BondlineProcess(const BondlineProcess&) = delete;
  BondlineProcess& operator=(const BondlineProcess&) = delete;

  // The next stdout line that starts with `prefix` (earlier lines are kept in
  // stdoutText()), or nothing when the process ends or `timeout_s` passes first.
  std::optional<std::string> waitForLine(const std::string& prefix, double timeout_s);

  void sendSignal(int signal_number);
  // Reaps the process if it ends within `timeout_s`; true when it has ended.
  bool waitForExit(double timeout_s);
  bool running();

  // After waitForExit: how it ended.
  bool exitedWith(int code) const;
  bool killedBy(int signal_number) const;
  std::string describeExit() const;

  pid_t pid() const { return pid_; }
  const std::string& stdoutText() const { return stdout_text_; }
  // Everything the process wrote to stderr so far (its log file).
  std::string stderrText() const;
  const std::string& stderrPath() const { return stderr_path_; }

 private:
  pid_t pid_ = -1;
  int stdout_descriptor_ = -1;
  int status_ = 0;
  bool reaped_ = false;
  std::string stdout_text_;   // every byte read from stdout
  std::size_t consumed_ = 0;  // how much of it waitForLine has handed out
  std::string stderr_path_;
};

}  // namespace bondline::testing
