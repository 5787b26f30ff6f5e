#pragma once
// The simulated side of every run: the shared ODE world, one skill agent per
// vehicle of the scenario (the one on-board runtime), and what drives the
// agents: either their scripted goal sequences in this process (a scripted
// scenario: routes and contact tasks, no bus), or an orchestrator over the bus,
// each agent with its own DDS participant (`bondline run` with missions,
// `bondline serve` embedded, `bondline sim`). All see the same physics, the
// same control stacks and the same exchange timing.
//
// The fleet has no clock of its own: step() advances the world by one fixed
// step, and every exchange period of simulation time the agents trade goals,
// statuses, states and detections with their drivers. Pacing against a wall
// clock is the run loop's business (run_loop.hpp).
//
// Planning runs off the agents' control ticks on a worker per agent; the
// fleet waits before a tick for any plan due by then (compute_worker.hpp),
// so runs replay exactly. Each tick's wall time is measured for the report.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bondline/core/duration_histogram.hpp"
#include "bondline/scenario/scenario_parameters.hpp"

namespace bondline::bus {
class BusDomain;
}
namespace bondline::sim {
class World;
}
namespace bondline::skills {
class GoalSequence;
class SkillAgent;
}  // namespace bondline::skills

namespace bondline::runner {

struct SimulatedFleetOptions {
  double exchange_period_s = 0.01;  // simulation time between exchanges
  double state_rate_hz = 20.0;      // vehicle state on the bus
  // The ground crew: a manipulator that has released its sensor gets a new
  // one once it stands landed and disarmed, so queued missions each mount one.
  bool reload_sensor_when_landed = true;
};

// The agents run their scripted goal sequences, in this process.
struct ScriptedAgents {};

class SimulatedFleet {
 public:
  SimulatedFleet(const ScenarioParameters& scenario, ScriptedAgents, SimulatedFleetOptions options = {});
  // Each agent joins `domain` (which must outlive the fleet).
  SimulatedFleet(const ScenarioParameters& scenario, const bus::BusDomain& domain, SimulatedFleetOptions options = {});
  ~SimulatedFleet();
  SimulatedFleet(const SimulatedFleet&) = delete;
  SimulatedFleet& operator=(const SimulatedFleet&) = delete;

  // Agents update at the current time, then the world takes one step. Returns
  // true when this step ended an exchange period and the agents exchanged
  // with their drivers (at the new time).
  bool step();
  double timeSeconds() const;
  std::int64_t timeNanoseconds() const;
  double exchangePeriodSeconds() const { return options_.exchange_period_s; }

  // Bus: discovery is asynchronous; true once every agent has matched an
  // orchestrator's goal writer and its status, state and detection readers.
  // Scripted: always true.
  bool agentsConnected() const;
  // Scripted: every sequence has ended. Bus: false (the orchestrator decides).
  bool scriptsFinished() const;

  // Inline: the run's observers call these for every vehicle after every step.
  sim::World& world() { return *world_; }
  const sim::World& world() const { return *world_; }
  std::size_t agentCount() const { return agents_.size(); }
  skills::SkillAgent& agent(std::size_t index) { return *agents_.at(index); }
  const skills::SkillAgent& agent(std::size_t index) const { return *agents_.at(index); }
  // The agent's scripted sequence; null on the bus.
  const skills::GoalSequence* script(std::size_t index) const;
  // Wall time of each of the agent's control ticks so far.
  DurationSummary agentTickTimes(std::size_t index) const;
  // The index of the vehicle with this id, or agentCount() when there is none.
  std::size_t indexOf(const std::string& vehicle_id) const;

 private:
  struct Implementation;
  SimulatedFleet(const ScenarioParameters& scenario, const bus::BusDomain* domain, SimulatedFleetOptions options);
  std::unique_ptr<Implementation> implementation_;
  SimulatedFleetOptions options_;
  // Owned by implementation_, reachable without it for the inline accessors.
  sim::World* world_ = nullptr;
  std::vector<skills::SkillAgent*> agents_;
  std::int64_t exchange_steps_ = 1;
  // Counts down to the next exchange: a compare per step, not a 64-bit division.
  std::int64_t steps_to_exchange_ = 1;
};

}  // namespace bondline::runner
