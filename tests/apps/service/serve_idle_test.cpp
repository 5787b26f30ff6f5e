// An idle `bondline serve --rtf 0` (no mission, the vehicles on the ground)
// does not keep a core busy: its world is paced at real time while there is
// nothing to simulate. Measured as the process's CPU time (/proc/PID/stat,
// every thread: the world, the agents, DDS, HTTP) over a few seconds of wall time.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <thread>

#include "apps/service/service_test_support.hpp"

namespace bondline::testing {
namespace {

using nlohmann::json;

// utime + stime of the process, in seconds.
double processCpuSeconds(pid_t pid) {
  std::ifstream file("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(file)), {});
  const std::size_t name_end = text.rfind(')');
  if (name_end == std::string::npos) return -1.0;
  std::istringstream fields(text.substr(name_end + 2));  // from field 3 (state) on
  std::string field;
  for (int index = 3; index < 14 && fields >> field; ++index) {
  }
  unsigned long long user_ticks = 0;
  unsigned long long system_ticks = 0;
  if (!(fields >> user_ticks >> system_ticks)) return -1.0;
  return static_cast<double>(user_ticks + system_ticks) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

double missionTime(const ServeProcess& serve) {
  const json health = serve.getJson("/v1/health");
  return health.is_object() ? health.value("time_s", -1.0) : -1.0;
}

// Measured on the 2-core VM while other builds loaded it: idle at --rtf 0 the
// process took 0.26 s of CPU per wall second before (the world raced, 220x
// real time, on the share of a core the load left it; ~1 s alone) and 0.013 s
// after. The bound leaves a margin of 7x over the measured value and stays
// well under what a racing world takes even on a loaded machine.
constexpr double kMaxIdleCpuShare = 0.1;
constexpr double kMeasure_s = 4.0;

TEST(ServeIdle, GivenNoMissionAtRtfZeroThenTheProcessUsesLittleCpuAndMissionTimeFollowsTheWallClock) {
  ScratchDirectory directory("serve-idle");
  ServeProcess serve(directory.path("journal.sqlite"), {"--rtf", "0", "--quiet"});
  ASSERT_TRUE(serve.ready()) << serve.failure();
  // Settle: the fleet connected, the first states in, the vehicles at rest.
  std::this_thread::sleep_for(std::chrono::seconds(1));

  const pid_t pid = serve.process().pid();
  const double time_before = missionTime(serve);
  const double cpu_before = processCpuSeconds(pid);
  const auto start = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(kMeasure_s));
  const double cpu_after = processCpuSeconds(pid);
  const double wall_s = secondsSince(start);
  const double time_after = missionTime(serve);
  ASSERT_GE(cpu_before, 0.0);
  ASSERT_GE(time_before, 0.0);

  const double cpu_share = (cpu_after - cpu_before) / wall_s;
  EXPECT_LT(cpu_share, kMaxIdleCpuShare) << "an idle serve --rtf 0 used " << cpu_share << " s of CPU per second";
  // Still simulated (the world lives), but not raced: at most real time, with
  // a slice of slack for the health reads around the wall window.
  EXPECT_GT(time_after, time_before);
  EXPECT_LT(time_after - time_before, wall_s + 0.5) << "mission time ran ahead of the wall clock while idle";
}

}  // namespace
}  // namespace bondline::testing
