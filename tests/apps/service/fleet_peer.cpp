// The far end of the external-agents tests, a stand-in for `bondline sim`:
//   fleet_peer DOMAIN_ID RTF MAX_RUN_S
// The bridge_mission world (with a 5 s resin cure) and its agents on the DDS
// domain, stepped at the real-time factor (0: as fast as possible), until
// MAX_RUN_S of wall time, SIGKILL, or its parent is gone.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "bondline/bus/bus_participant.hpp"
#include "bondline/core/clock.hpp"
#include "bondline/runner/simulated_fleet.hpp"

int main(int argc, char** argv) {
  using namespace bondline;
  if (argc != 4) {
    std::fprintf(stderr, "usage: fleet_peer DOMAIN_ID RTF MAX_RUN_S\n");
    return 2;
  }
  const auto domain_id = static_cast<std::uint32_t>(std::strtoul(argv[1], nullptr, 10));
  const double rtf = std::strtod(argv[2], nullptr);
  const double max_run_s = std::strtod(argv[3], nullptr);
  ScenarioParameters scenario = loadScenarioFile(BONDLINE_SOURCE_DIR "/configs/scenarios/bridge_mission.yaml");
  scenario.world.bond.cure_s = 5.0;
  const bus::BusDomain domain(domain_id);
  runner::SimulatedFleet fleet(scenario, domain);
  const pid_t parent = getppid();
  const SteadyClock wall;
  std::printf("fleet_peer: %zu vehicles on DDS domain %u\n", fleet.agentCount(), domain_id);
  std::fflush(stdout);
  while (wall.nowSeconds() < max_run_s && getppid() == parent) {
    if (!fleet.step() || rtf <= 0.0) continue;
    const double ahead = fleet.timeSeconds() / rtf - wall.nowSeconds();
    if (ahead > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(ahead));
  }
  return 0;
}
