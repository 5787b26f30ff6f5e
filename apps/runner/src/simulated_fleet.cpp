#include "bondline/runner/simulated_fleet.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "agent_bus_host.hpp"
#include "bondline/agents/skills/skill_agent.hpp"
#include "bondline/sim/vehicle_copy.hpp"
#include "bondline/sim/world.hpp"

namespace bondline::runner {

struct SimulatedFleet::Implementation {
  Implementation(const ScenarioParameters& scenario, const bus::BusDomain& domain, double state_rate_hz)
      : world(scenario.world, scenario.seed),
        copies(scenario.world.step_s, scenario.world.gravity, scenario.seed) {
    for (const VehicleSetup& setup : scenario.vehicles) {
      sim::SimulatedVehicle& vehicle = world.addVehicle(setup.vehicle, setup.start_position, setup.start_yaw);
      agents.push_back(std::make_unique<skills::SkillAgent>(vehicle, setup.controller, scenario.world.gravity,
                                                            setup.skills, &copies));
    }
    for (auto& agent : agents) hosts.push_back(std::make_unique<AgentBusHost>(domain, *agent, state_rate_hz));
  }
  sim::World world;
  // The model-in-the-loop copies the approach skill rehearses on.
  const sim::SimulatedVehicleCopyFactory copies;
  std::vector<std::unique_ptr<skills::SkillAgent>> agents;
  std::vector<std::unique_ptr<AgentBusHost>> hosts;
};

SimulatedFleet::SimulatedFleet(const ScenarioParameters& scenario, const bus::BusDomain& domain,
                               SimulatedFleetOptions options)
    : options_(options) {
  if (!(options_.exchange_period_s > 0.0) || !(options_.state_rate_hz > 0.0)) {
    throw std::invalid_argument("SimulatedFleet: exchange period and state rate must be > 0");
  }
  implementation_ = std::make_unique<Implementation>(scenario, domain, options_.state_rate_hz);
  exchange_steps_ = std::max<std::int64_t>(1, std::llround(options_.exchange_period_s / scenario.world.step_s));
}

SimulatedFleet::~SimulatedFleet() = default;

bool SimulatedFleet::step() {
  const double time_s = implementation_->world.timeSeconds();
  for (auto& agent : implementation_->agents) agent->update(time_s);
  implementation_->world.step();
  if (++step_count_ % exchange_steps_ != 0) return false;
  const double now = implementation_->world.timeSeconds();
  if (options_.reload_sensor_when_landed) {
    for (std::size_t i = 0; i < implementation_->agents.size(); ++i) {
      sim::SimulatedVehicle& vehicle = implementation_->world.vehicle(i);
      const sim::VehicleTruth& truth = vehicle.truth();
      if (truth.payload_released && truth.feet_on_ground && !implementation_->agents[i]->state(now).armed) {
        vehicle.loadSensor();
      }
    }
  }
  for (auto& host : implementation_->hosts) host->exchange(now);
  return true;
}

double SimulatedFleet::timeSeconds() const { return implementation_->world.timeSeconds(); }
std::int64_t SimulatedFleet::timeNanoseconds() const { return implementation_->world.clock().nowNanoseconds(); }

bool SimulatedFleet::agentsConnected() const {
  return std::all_of(implementation_->hosts.begin(), implementation_->hosts.end(),
                     [](const auto& host) { return host->connected(); });
}

sim::World& SimulatedFleet::world() { return implementation_->world; }
const sim::World& SimulatedFleet::world() const { return implementation_->world; }
std::size_t SimulatedFleet::agentCount() const { return implementation_->agents.size(); }
skills::SkillAgent& SimulatedFleet::agent(std::size_t index) { return *implementation_->agents.at(index); }
const skills::SkillAgent& SimulatedFleet::agent(std::size_t index) const { return *implementation_->agents.at(index); }

std::size_t SimulatedFleet::indexOf(const std::string& vehicle_id) const {
  for (std::size_t i = 0; i < implementation_->agents.size(); ++i) {
    if (implementation_->agents[i]->id() == vehicle_id) return i;
  }
  return implementation_->agents.size();
}

}  // namespace bondline::runner
