#include "apps/service/bondline_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace bondline::testing {
namespace {

using SteadyTime = std::chrono::steady_clock;

double secondsSince(SteadyTime::time_point start) {
  return std::chrono::duration<double>(SteadyTime::now() - start).count();
}

}  // namespace

BondlineProcess::BondlineProcess(const std::string& name, const std::vector<std::string>& arguments) {
  int pipe_ends[2];
  // Close-on-exec: a child started later must not hold this pipe open.
  if (pipe2(pipe_ends, O_CLOEXEC) != 0) throw std::runtime_error("pipe2 failed");
  static int sequence = 0;
  stderr_path_ = (std::filesystem::temp_directory_path() /
                  (name + "-" + std::to_string(getpid()) + "-" + std::to_string(++sequence) + ".log"))
                     .string();

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_ends[1], STDOUT_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, stderr_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);

  std::vector<std::string> storage{BONDLINE_BINARY};
  storage.insert(storage.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& argument : storage) argv.push_back(argument.data());
  argv.push_back(nullptr);
  const int spawned = posix_spawn(&pid_, BONDLINE_BINARY, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(pipe_ends[1]);
  if (spawned != 0) {
    close(pipe_ends[0]);
    throw std::runtime_error(std::string("posix_spawn failed for ") + BONDLINE_BINARY);
  }
  stdout_descriptor_ = pipe_ends[0];
  fcntl(stdout_descriptor_, F_SETFL, fcntl(stdout_descriptor_, F_GETFL) | O_NONBLOCK);
}

BondlineProcess::~BondlineProcess() {
  if (running()) {
    kill(pid_, SIGKILL);
    waitpid(pid_, &status_, 0);
    reaped_ = true;
  }
  if (stdout_descriptor_ >= 0) close(stdout_descriptor_);
}

std::optional<std::string> BondlineProcess::waitForLine(const std::string& prefix, double timeout_s) {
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
    pollfd descriptor{stdout_descriptor_, POLLIN, 0};
    const int ready = poll(&descriptor, 1, static_cast<int>(std::min(left_s, 0.1) * 1000.0) + 1);
    if (ready <= 0) continue;
    char buffer[4096];
    const ssize_t count = read(stdout_descriptor_, buffer, sizeof buffer);
    if (count > 0) {
      stdout_text_.append(buffer, static_cast<std::size_t>(count));
    } else if (count == 0) {  // the child closed stdout: it ended
      close(stdout_descriptor_);
      stdout_descriptor_ = -1;
    }
  }
}

void BondlineProcess::sendSignal(int signal_number) {
  if (!reaped_) kill(pid_, signal_number);
}

bool BondlineProcess::running() {
  if (reaped_) return false;
  if (waitpid(pid_, &status_, WNOHANG) == pid_) reaped_ = true;
  return !reaped_;
}

bool BondlineProcess::waitForExit(double timeout_s) {
  const auto start = SteadyTime::now();
  while (running()) {
    if (secondsSince(start) >= timeout_s) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

bool BondlineProcess::exitedWith(int code) const {
  return reaped_ && WIFEXITED(status_) && WEXITSTATUS(status_) == code;
}

bool BondlineProcess::killedBy(int signal_number) const {
  return reaped_ && WIFSIGNALED(status_) && WTERMSIG(status_) == signal_number;
}

std::string BondlineProcess::describeExit() const {
  if (!reaped_) return "still running";
  if (WIFEXITED(status_)) return "exit code " + std::to_string(WEXITSTATUS(status_));
  if (WIFSIGNALED(status_)) return std::string("killed by signal ") + strsignal(WTERMSIG(status_));
  return "status " + std::to_string(status_);
}

std::string BondlineProcess::stderrText() const {
  std::ifstream file(stderr_path_);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

}  // namespace bondline::testing
