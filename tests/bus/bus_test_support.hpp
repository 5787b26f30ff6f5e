#pragma once
// Shared by the bus tests: a domain id of this process's own, waiting with a
// bound, and the peer process the two-process tests start.
#include <signal.h>

#include <chrono>
#include <optional>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "bondline/bus/domain_claim.hpp"
#include "support/child_process.hpp"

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

// tests/bus/bus_peer.cpp as a child process (bondline::testing::ChildProcess),
// its output in the test's; killed and reaped on destruction if still running,
// so a failing test leaves nothing behind.
class PeerProcess : public bondline::testing::ChildProcess {
 public:
  explicit PeerProcess(const std::vector<std::string>& arguments)
      : ChildProcess(BONDLINE_BUS_PEER, arguments, inheritedOutput()) {}

  // SIGKILL; waitForExit reaps it.
  void killHard() { sendSignal(SIGKILL); }
  bool exitedCleanly() const { return exitedWith(0); }

 private:
  static bondline::testing::ChildOptions inheritedOutput() {
    bondline::testing::ChildOptions options;
    options.name = "bus-peer";
    options.stdout_to = bondline::testing::ChildOptions::Stdout::inherit;
    options.stderr_to = bondline::testing::ChildOptions::Stderr::inherit;
    return options;
  }
};

}  // namespace bondline::bus::testing
