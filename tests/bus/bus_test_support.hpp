#pragma once
// Shared by the bus tests: a domain id of this process's own, waiting with a
// bound, and the peer process the two-process tests start.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <optional>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "bondline/bus/domain_claim.hpp"

extern char** environ;

namespace bondline::bus::testing {

// Tests run concurrently (ctest -j, and other worktrees on this machine), and
// two tests in one domain would see each other's samples. Each test process
// takes an exclusive lock on one id of 100..229 (a file in /tmp) and keeps it
// until it exits; the peers it starts are handed the id.
inline std::uint32_t testDomainId() {
  static const std::optional<DomainClaim> claim = DomainClaim::claim(kPrivateDomainFirst, kPrivateDomainCount);
  if (!claim) throw std::runtime_error("no free DDS test domain id in 100..229");
  return claim->id();
}

using SteadyTime = std::chrono::steady_clock;

inline double secondsSince(SteadyTime::time_point start) {
  return std::chrono::duration<double>(SteadyTime::now() - start).count();
}

// Polls `done` every `period` until it holds or `timeout_s` passes; true when it held.
inline bool pollUntil(const std::function<bool()>& done, double timeout_s,
                      std::chrono::milliseconds period = std::chrono::milliseconds(5)) {
  const auto start = SteadyTime::now();
  while (secondsSince(start) < timeout_s) {
    if (done()) return true;
    std::this_thread::sleep_for(period);
  }
  return done();
}

// tests/bus/bus_peer.cpp as a child process; killed and reaped on destruction
// if still running, so a failing test leaves nothing behind.
class PeerProcess {
 public:
  explicit PeerProcess(const std::vector<std::string>& arguments) {
    std::vector<std::string> storage{BONDLINE_BUS_PEER};
    storage.insert(storage.end(), arguments.begin(), arguments.end());
    std::vector<char*> argv;
    for (std::string& argument : storage) argv.push_back(argument.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, BONDLINE_BUS_PEER, nullptr, nullptr, argv.data(), environ) != 0) {
      throw std::runtime_error(std::string("posix_spawn failed for ") + BONDLINE_BUS_PEER);
    }
  }
  ~PeerProcess() {
    if (running()) {
      kill(pid_, SIGKILL);
      waitpid(pid_, &status_, 0);
    }
  }
  PeerProcess(const PeerProcess&) = delete;
  PeerProcess& operator=(const PeerProcess&) = delete;

  pid_t pid() const { return pid_; }
  void killHard() { kill(pid_, SIGKILL); }

  // Reaps the process if it ended within `timeout_s`; true when it did.
  bool waitForExit(double timeout_s) {
    return pollUntil([this] { return !running(); }, timeout_s, std::chrono::milliseconds(10));
  }
  bool exitedCleanly() const { return reaped_ && WIFEXITED(status_) && WEXITSTATUS(status_) == 0; }
  bool killedBy(int signal_number) const {
    return reaped_ && WIFSIGNALED(status_) && WTERMSIG(status_) == signal_number;
  }

 private:
  bool running() {
    if (reaped_) return false;
    if (waitpid(pid_, &status_, WNOHANG) == pid_) reaped_ = true;
    return !reaped_;
  }

  pid_t pid_ = -1;
  int status_ = 0;
  bool reaped_ = false;
};

}  // namespace bondline::bus::testing
