#include "support/child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace bondline::testing {
namespace {

using SteadyTime = std::chrono::steady_clock;

double secondsSince(SteadyTime::time_point start) {
  return std::chrono::duration<double>(SteadyTime::now() - start).count();
}

// This process's environment with `overrides` set (or replaced), as "KEY=value" strings.
std::vector<std::string> environmentWith(const std::vector<std::pair<std::string, std::string>>& overrides) {
  std::vector<std::string> entries;
  for (char** entry = environ; *entry != nullptr; ++entry) {
    const std::string text(*entry);
    const std::string key = text.substr(0, text.find('='));
    const bool replaced = std::any_of(overrides.begin(), overrides.end(),
                                      [&](const auto& override) { return override.first == key; });
    if (!replaced) entries.push_back(text);
  }
  for (const auto& [key, value] : overrides) entries.push_back(key + "=" + value);
  return entries;
}

std::vector<char*> pointersTo(std::vector<std::string>& strings) {
  std::vector<char*> pointers;
  for (std::string& text : strings) pointers.push_back(text.data());
  pointers.push_back(nullptr);
  return pointers;
}

// posix_spawn_file_actions_t, destroyed on every way out.
class FileActions {
 public:
  FileActions() { posix_spawn_file_actions_init(&actions_); }
  ~FileActions() { posix_spawn_file_actions_destroy(&actions_); }
  FileActions(const FileActions&) = delete;
  FileActions& operator=(const FileActions&) = delete;
  posix_spawn_file_actions_t* get() { return &actions_; }

 private:
  posix_spawn_file_actions_t actions_;
};

}  // namespace

ChildProcess::ChildProcess(const std::string& executable, const std::vector<std::string>& arguments,
                           ChildOptions options) {
  using Stdout = ChildOptions::Stdout;
  using Stderr = ChildOptions::Stderr;
  FileActions actions;
  posix_spawn_file_actions_addopen(actions.get(), STDIN_FILENO, "/dev/null", O_RDONLY, 0);

  int pipe_ends[2] = {-1, -1};
  if (options.stdout_to == Stdout::pipe) {
    // Close-on-exec: a child started later must not hold this pipe open.
    if (pipe2(pipe_ends, O_CLOEXEC) != 0) throw std::runtime_error("pipe2 failed");
    posix_spawn_file_actions_adddup2(actions.get(), pipe_ends[1], STDOUT_FILENO);
  } else if (options.stdout_to == Stdout::discard) {
    posix_spawn_file_actions_addopen(actions.get(), STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  }

  switch (options.stderr_to) {
    case Stderr::log_file:
      log_directory_ = std::make_unique<ScratchDirectory>(options.name);
      stderr_path_ = log_directory_->path(options.name + ".stderr.log");
      posix_spawn_file_actions_addopen(actions.get(), STDERR_FILENO, stderr_path_.c_str(),
                                       O_WRONLY | O_CREAT | O_TRUNC, 0644);
      break;
    case Stderr::into_stdout:
      posix_spawn_file_actions_adddup2(actions.get(), STDOUT_FILENO, STDERR_FILENO);
      break;
    case Stderr::discard:
      posix_spawn_file_actions_addopen(actions.get(), STDERR_FILENO, "/dev/null", O_WRONLY, 0);
      break;
    case Stderr::inherit:
      break;
  }
  if (!options.working_directory.empty()) {
    posix_spawn_file_actions_addchdir_np(actions.get(), options.working_directory.c_str());
  }

  std::vector<std::string> argument_storage{executable};
  argument_storage.insert(argument_storage.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv = pointersTo(argument_storage);
  std::vector<std::string> environment_storage = environmentWith(options.environment);
  std::vector<char*> envp = pointersTo(environment_storage);

  const int spawned = posix_spawn(&pid_, executable.c_str(), actions.get(), nullptr, argv.data(),
                                  options.environment.empty() ? environ : envp.data());
  if (pipe_ends[1] >= 0) close(pipe_ends[1]);
  if (spawned != 0) {
    if (pipe_ends[0] >= 0) close(pipe_ends[0]);
    pid_ = -1;
    throw std::runtime_error("posix_spawn failed for " + executable + ": " + std::strerror(spawned));
  }
  stdout_descriptor_ = pipe_ends[0];
  if (stdout_descriptor_ >= 0) {
    fcntl(stdout_descriptor_, F_SETFL, fcntl(stdout_descriptor_, F_GETFL) | O_NONBLOCK);
  }
}

ChildProcess ChildProcess::fork() {
  ChildProcess child;
  child.pid_ = ::fork();
  if (child.pid_ < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (child.pid_ == 0) {
    child.in_child_ = true;
    child.pid_ = -1;  // nothing to signal or reap from inside
  }
  return child;
}

ChildProcess::ChildProcess(ChildProcess&& other) noexcept
    : pid_(std::exchange(other.pid_, -1)),
      in_child_(other.in_child_),
      stdout_descriptor_(std::exchange(other.stdout_descriptor_, -1)),
      status_(other.status_),
      reaped_(other.reaped_),
      stdout_text_(std::move(other.stdout_text_)),
      consumed_(other.consumed_),
      log_directory_(std::move(other.log_directory_)),
      stderr_path_(std::move(other.stderr_path_)) {}

ChildProcess::~ChildProcess() {
  if (running()) killAndReap();
  closeStdout();
}

void ChildProcess::closeStdout() {
  if (stdout_descriptor_ >= 0) close(stdout_descriptor_);
  stdout_descriptor_ = -1;
}

bool ChildProcess::readStdout(int wait_ms) {
  if (stdout_descriptor_ < 0) return false;
  pollfd descriptor{stdout_descriptor_, POLLIN, 0};
  if (poll(&descriptor, 1, wait_ms) <= 0) return true;
  char buffer[4096];
  const ssize_t count = read(stdout_descriptor_, buffer, sizeof buffer);
  if (count > 0) {
    stdout_text_.append(buffer, static_cast<std::size_t>(count));
  } else if (count == 0 || (errno != EAGAIN && errno != EINTR)) {  // the child closed stdout: it ended
    closeStdout();
    return false;
  }
  return true;
}

std::optional<std::string> ChildProcess::waitForLine(const std::string& prefix, double timeout_s) {
  const auto start = SteadyTime::now();
  while (true) {
    // Hand out complete lines already read.
    for (std::size_t end; (end = stdout_text_.find('\n', consumed_)) != std::string::npos;) {
      std::string line = stdout_text_.substr(consumed_, end - consumed_);
      consumed_ = end + 1;
      if (line.rfind(prefix, 0) == 0) return line;
    }
    const double left_s = timeout_s - secondsSince(start);
    if (left_s <= 0.0 || stdout_descriptor_ < 0) return std::nullopt;
    readStdout(static_cast<int>(std::min(left_s, 0.1) * 1000.0) + 1);
  }
}

void ChildProcess::sendSignal(int signal_number) {
  if (pid_ > 0 && !reaped_) ::kill(pid_, signal_number);
}

void ChildProcess::killAndReap() {
  if (pid_ <= 0 || reaped_) return;
  ::kill(pid_, SIGKILL);
  while (waitpid(pid_, &status_, 0) < 0 && errno == EINTR) {
  }
  reaped_ = true;
}

bool ChildProcess::running() {
  if (pid_ <= 0 || reaped_) return false;
  if (waitpid(pid_, &status_, WNOHANG) == pid_) reaped_ = true;
  return !reaped_;
}

bool ChildProcess::waitForExit(double timeout_s) {
  const auto start = SteadyTime::now();
  while (running()) {
    if (secondsSince(start) >= timeout_s) return false;
    // Reading stdout is the 10 ms wait between two looks (a sleep without a pipe).
    if (stdout_descriptor_ >= 0) {
      readStdout(10);
    } else {
      poll(nullptr, 0, 10);
    }
  }
  // What it wrote before it ended (a process it started might still hold the pipe: no waiting for that).
  while (stdout_descriptor_ >= 0) {
    pollfd descriptor{stdout_descriptor_, POLLIN, 0};
    if (poll(&descriptor, 1, 0) <= 0) break;
    if (!readStdout(0)) break;
  }
  return true;
}

bool ChildProcess::exitedWith(int code) const { return exitCode() == code; }

bool ChildProcess::killedBy(int signal_number) const {
  return reaped_ && WIFSIGNALED(status_) && WTERMSIG(status_) == signal_number;
}

std::optional<int> ChildProcess::exitCode() const {
  if (!reaped_ || !WIFEXITED(status_)) return std::nullopt;
  return WEXITSTATUS(status_);
}

std::string ChildProcess::describeExit() const {
  if (!reaped_) return "still running";
  if (WIFEXITED(status_)) return "exit code " + std::to_string(WEXITSTATUS(status_));
  if (WIFSIGNALED(status_)) return std::string("killed by signal ") + strsignal(WTERMSIG(status_));
  return "status " + std::to_string(status_);
}

std::string ChildProcess::stderrText() const {
  if (stderr_path_.empty()) return {};
  std::ifstream file(stderr_path_);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

CommandResult runCommand(const std::string& shell_command, bool with_stderr, double timeout_s) {
  ChildOptions options;
  options.name = "command";
  options.stderr_to = with_stderr ? ChildOptions::Stderr::into_stdout : ChildOptions::Stderr::discard;
  ChildProcess command("/bin/sh", {"-c", shell_command}, options);
  CommandResult result;
  const bool ended = command.waitForExit(timeout_s);
  result.output = command.stdoutText();
  if (!ended) {
    command.killAndReap();
    result.output += "\n[runCommand: still running after " + std::to_string(timeout_s) + " s, killed: " +
                     shell_command + "]\n";
  }
  result.exit_code = command.exitCode().value_or(-1);
  return result;
}

}  // namespace bondline::testing
