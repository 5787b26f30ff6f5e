#pragma once
// The simulated side of a mission run: the shared ODE world, one skill agent
// per vehicle of the scenario, and each agent on the bus through its own DDS
// participant. `bondline run` (missions), `bondline serve` (embedded) and
// `bondline sim` (world and agents only, for `serve --external-agents` in
// another process) all drive the world through this one class, so the three
// see the same physics, the same control stacks and the same bus timing.
//
// The fleet has no clock of its own: step() advances the world by one fixed
// step, and every exchange period of simulation time the agents trade goals,
// statuses, states and detections with the bus. Pacing against a wall clock
// (the real-time factor) is the caller's business.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "bondline/core/scenario_parameters.hpp"

namespace bondline::bus {
class BusDomain;
}
namespace bondline::sim {
class World;
}
namespace bondline::skills {
class SkillAgent;
}

namespace bondline::runner {

struct SimulatedFleetOptions {
  double exchange_period_s = 0.01;  // simulation time between bus exchanges
  double state_rate_hz = 20.0;      // vehicle state on the bus
  // The ground crew: a manipulator that has released its sensor gets a new
  // one once it stands landed and disarmed, so queued missions each mount one.
  bool reload_sensor_when_landed = true;
};

class SimulatedFleet {
 public:
  // Builds the world of `scenario` and its agents; each agent joins `domain`
  // (which must outlive the fleet).
  SimulatedFleet(const ScenarioParameters& scenario, const bus::BusDomain& domain,
                 SimulatedFleetOptions options = {});
  ~SimulatedFleet();
  SimulatedFleet(const SimulatedFleet&) = delete;
  SimulatedFleet& operator=(const SimulatedFleet&) = delete;

  // Agents update at the current time, then the world takes one step. Returns
  // true when this step ended an exchange period and the agents exchanged
  // with the bus (at the new time).
  bool step();
  double timeSeconds() const;
  std::int64_t timeNanoseconds() const;
  double exchangePeriodSeconds() const { return options_.exchange_period_s; }

  // Discovery is asynchronous: true once every agent has matched an
  // orchestrator's goal writer and its status, state and detection readers.
  bool agentsConnected() const;

  sim::World& world();
  const sim::World& world() const;
  std::size_t agentCount() const;
  skills::SkillAgent& agent(std::size_t index);
  const skills::SkillAgent& agent(std::size_t index) const;
  // The index of the vehicle with this id, or agentCount() when there is none.
  std::size_t indexOf(const std::string& vehicle_id) const;

 private:
  struct Implementation;
  std::unique_ptr<Implementation> implementation_;
  SimulatedFleetOptions options_;
  std::int64_t exchange_steps_ = 1;
  std::int64_t step_count_ = 0;
};

}  // namespace bondline::runner
