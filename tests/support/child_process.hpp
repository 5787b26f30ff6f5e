#pragma once
// The tests' one way to start another process: the built bondline executable
// (BONDLINE_BINARY, defined for every test executable by tests/CMakeLists.txt),
// the bus and fleet peers, a shell command line, or a fork of the test itself.
//
// stdout is a pipe the test reads lines from (the one-line start-up
// announcements of `serve` and `sim`), or the test's own, or /dev/null;
// stderr a log file (in a ScratchDirectory of the child's, printed by the tests
// when they fail), merged into stdout, the test's own, or /dev/null. stdin is
// /dev/null. Every wait is bounded; the destructor kills (SIGKILL) and reaps a
// child that is still running, so a failing test never leaves a process behind.
#include <sys/types.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "support/scratch_directory.hpp"

namespace bondline::testing {

struct ChildOptions {
  enum class Stdout { pipe, inherit, discard };
  enum class Stderr { log_file, into_stdout, inherit, discard };

  std::string name = "child";  // labels the stderr log and the messages
  Stdout stdout_to = Stdout::pipe;
  Stderr stderr_to = Stderr::log_file;
  // Variables set (or replaced) in the child's environment, on top of this process's.
  std::vector<std::pair<std::string, std::string>> environment;
  // The child's working directory; empty: this process's.
  std::filesystem::path working_directory;
};

class ChildProcess {
 public:
  // Starts `executable arguments...` (no shell: each argument is one argv
  // entry); throws std::runtime_error when it cannot be started.
  ChildProcess(const std::string& executable, const std::vector<std::string>& arguments, ChildOptions options = {});
  // Forks this test process (output not redirected). In the parent, the child;
  // in the child, an object whose inChild() is true: the caller runs the
  // child's part there and ends it with _exit(). Throws when fork fails.
  static ChildProcess fork();
  ~ChildProcess();
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ChildProcess& operator=(ChildProcess&&) = delete;

  bool inChild() const { return in_child_; }
  pid_t pid() const { return pid_; }

  // The next stdout line (without its '\n') that starts with `prefix` (earlier
  // lines stay in stdoutText()), or nothing when stdout ends or `timeout_s`
  // passes first.
  std::optional<std::string> waitForLine(const std::string& prefix, double timeout_s);

  void sendSignal(int signal_number);
  // SIGKILL, then reaps it.
  void killAndReap();
  // Reaps the process if it ends within `timeout_s` (reading its stdout
  // meanwhile, so a full pipe never stalls it); true when it has ended.
  bool waitForExit(double timeout_s);
  bool running();

  // After waitForExit: how it ended.
  bool exitedWith(int code) const;
  bool killedBy(int signal_number) const;
  std::optional<int> exitCode() const;  // nothing while running or when killed by a signal
  int waitStatus() const { return status_; }  // waitpid's status
  std::string describeExit() const;

  // Every byte read from stdout so far (all of it once waitForExit returned true).
  const std::string& stdoutText() const { return stdout_text_; }
  // Everything the process wrote to its stderr log so far.
  std::string stderrText() const;
  const std::string& stderrPath() const { return stderr_path_; }

 private:
  ChildProcess() = default;
  // Reads what stdout has, waiting up to `wait_ms` for it; false at the end of stdout.
  bool readStdout(int wait_ms);
  void closeStdout();

  pid_t pid_ = -1;
  bool in_child_ = false;
  int stdout_descriptor_ = -1;
  int status_ = 0;
  bool reaped_ = false;
  std::string stdout_text_;   // every byte read from stdout
  std::size_t consumed_ = 0;  // how much of it waitForLine has handed out
  std::unique_ptr<ScratchDirectory> log_directory_;
  std::string stderr_path_;
};

// What a command printed and how it ended; exit_code is -1 when it did not
// exit by itself (a signal, or killed after the timeout).
struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout, and stderr unless told otherwise
};

// Bounds a command run to its end, under ctest's own 600 s per test.
inline constexpr double kCommandTimeout_s = 540.0;

// Runs `/bin/sh -c shell_command` to its end, as a user at a terminal would
// (quoting, redirections); killed after `timeout_s` (the shell: start the
// command with `exec` so that this is the command itself).
CommandResult runCommand(const std::string& shell_command, bool with_stderr = true,
                         double timeout_s = kCommandTimeout_s);

#ifdef BONDLINE_BINARY
// `bondline <arguments>` (one string, split by the shell) run to its end.
inline CommandResult runBondline(const std::string& arguments, bool with_stderr = true,
                                 double timeout_s = kCommandTimeout_s) {
  return runCommand("exec " + std::string(BONDLINE_BINARY) + " " + arguments, with_stderr, timeout_s);
}

// `bondline <arguments...>` as a child process; `name` labels its stderr log.
class BondlineProcess : public ChildProcess {
 public:
  BondlineProcess(const std::string& name, const std::vector<std::string>& arguments, ChildOptions options = {})
      : ChildProcess(BONDLINE_BINARY, arguments, named(std::move(options), name)) {}

 private:
  static ChildOptions named(ChildOptions options, const std::string& name) {
    options.name = name;
    return options;
  }
};
#endif

}  // namespace bondline::testing
