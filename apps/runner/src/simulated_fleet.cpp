#include "bondline/runner/simulated_fleet.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <vector>

#include "bondline/agents/compute_worker.hpp"
#include "bondline/agents/skills/goal_sequence.hpp"
#include "bondline/agents/skills/skill_agent.hpp"
#include "bondline/core/logging.hpp"
#include "bondline/core/tick_stopwatch.hpp"
#include "bondline/bus/agent_bus_link.hpp"
#include "bondline/sim/vehicle_copy.hpp"
#include "bondline/sim/world.hpp"
#include "scripted_goals.hpp"

namespace bondline::runner {
namespace {

void report(const Status<bus::BusCode>& result, const std::string& vehicle_id, const char* what) {
  if (!result.ok()) {
    logging::logger(logging::Component::runner)
        .warn(std::string(what) + " not published: " + result.message(), {{}, vehicle_id});
  }
}

}  // namespace

// One vehicle's on-board side and what drives it.
struct FleetMember {
  std::unique_ptr<ThreadComputeWorker> planner;
  std::unique_ptr<ThreadComputeWorker> perceiver;  // with a camera only
  std::unique_ptr<skills::SkillAgent> agent;
  std::unique_ptr<bus::AgentBusLink> link;     // on the bus, or
  std::optional<skills::GoalSequence> script;  // scripted
  DurationHistogram ticks;
  std::optional<double> last_state_s;
  sim::SimulatedVehicle* vehicle = nullptr;
  const SensorCatalog* sensors = nullptr;
  bool ground_crew = true;  // SimulatedFleetOptions::reload_sensor_when_landed

  // The ground crew reads the goal's sensor before the agent does: a vehicle
  // standing disarmed on its feet gets it mounted (in place of another, or
  // after a release). In the air nothing changes, and the agent refuses a
  // goal for a sensor it does not carry.
  void mountNamedSensor(const SkillGoal& goal, double time_s) {
    if (goal.payload.empty() || goal.cancel || !vehicle->parameters().arm || agent->state(time_s).armed) return;
    const sim::VehicleTruth& truth = vehicle->truth();
    if (!truth.feet_on_ground) return;
    const SensorPayload* wanted = sensors->find(goal.payload);
    if (!wanted || (!truth.payload_released && truth.sensor.name == goal.payload)) return;
    if (truth.payload_released && !ground_crew) return;
    vehicle->mountSensor(*wanted);
  }

  void submit(const SkillGoal& goal, double time_s) {
    mountNamedSensor(goal, time_s);
    agent->submit(goal, time_s);
  }

  void exchange(double time_s, double state_period_s) {
    if (script) {
      script->update(*agent, time_s);
      return;
    }
    // The agent's patience counts only while no orchestrator is there.
    agent->setSupervised(link->orchestratorPresent());
    for (const SkillGoal& goal : link->takeGoals()) submit(goal, time_s);
    for (const SkillStatus& status : agent->takeStatusUpdates()) report(link->publish(status), agent->id(), "status");
    for (const DetectionMessage& detection : agent->takeDetections()) {
      report(link->publish(detection), agent->id(), "detection");
    }
    if (agent->ready() && (!last_state_s || time_s - *last_state_s >= state_period_s - 1e-9)) {
      report(link->publish(agent->state(time_s)), agent->id(), "state");
      last_state_s = time_s;
    }
  }
};

struct SimulatedFleet::Implementation {
  Implementation(const ScenarioParameters& given, const bus::BusDomain* domain)
      : scenario(given),
        world(scenario.world, scenario.seed),
        copies(scenario.world.step_s, scenario.world.gravity, scenario.seed) {
    for (const VehicleSetup& setup : scenario.vehicles) {
      sim::SimulatedVehicle& vehicle = world.addVehicle(setup.vehicle, setup.start_position, setup.start_yaw);
      FleetMember member;
      member.planner = std::make_unique<ThreadComputeWorker>(setup.skills.approach.planning_latency_s);
      const PerceptionParameters& perception = setup.perceptionParameters();
      if (setup.vehicle.camera) member.perceiver = std::make_unique<ThreadComputeWorker>(perception.processing_latency_s);
      member.agent = std::make_unique<skills::SkillAgent>(
          vehicle, setup.controller, scenario.world.gravity, setup.skills, perception,
          skills::AgentServices{&copies, member.planner.get(), member.perceiver.get(), &scenario.sensors});
      member.vehicle = &vehicle;
      member.sensors = &scenario.sensors;
      if (domain) {
        member.link = std::make_unique<bus::AgentBusLink>(*domain, setup.vehicle.id);
      } else {
        member.script.emplace(scriptedSequence(setup));
      }
      members.push_back(std::move(member));
    }
  }
  // A copy: the agents hold references into it for the fleet's lifetime.
  const ScenarioParameters scenario;
  sim::World world;
  // The model-in-the-loop copies the approach skill rehearses on.
  const sim::SimulatedVehicleCopyFactory copies;
  std::vector<FleetMember> members;
  TickStopwatch stopwatch;  // times the agents' ticks
};

SimulatedFleet::SimulatedFleet(const ScenarioParameters& scenario, ScriptedAgents, SimulatedFleetOptions options)
    : SimulatedFleet(scenario, nullptr, options) {}

SimulatedFleet::SimulatedFleet(const ScenarioParameters& scenario, const bus::BusDomain& domain,
                               SimulatedFleetOptions options)
    : SimulatedFleet(scenario, &domain, options) {}

SimulatedFleet::SimulatedFleet(const ScenarioParameters& scenario, const bus::BusDomain* domain,
                               SimulatedFleetOptions options)
    : options_(options) {
  if (!(options_.exchange_period_s > 0.0) || !(options_.state_rate_hz > 0.0)) {
    throw std::invalid_argument("SimulatedFleet: exchange period and state rate must be > 0");
  }
  implementation_ = std::make_unique<Implementation>(scenario, domain);
  exchange_steps_ = std::max<std::int64_t>(1, std::llround(options_.exchange_period_s / scenario.world.step_s));
  steps_to_exchange_ = exchange_steps_;
  world_ = &implementation_->world;
  for (FleetMember& member : implementation_->members) {
    member.ground_crew = options_.reload_sensor_when_landed;
    agents_.push_back(member.agent.get());
  }
}

SimulatedFleet::~SimulatedFleet() = default;

bool SimulatedFleet::step() {
  Implementation& self = *implementation_;
  const double time_s = self.world.timeSeconds();
  // A plan or a frame due now that its worker has not finished holds the world, not the tick.
  for (FleetMember& member : self.members) {
    member.planner->awaitDue(time_s);
    if (member.perceiver) member.perceiver->awaitDue(time_s);
  }
  // One stamp ends a tick and starts the next agent's.
  std::uint64_t start = self.stopwatch.stamp();
  for (FleetMember& member : self.members) {
    member.agent->update(time_s);
    const std::uint64_t end = self.stopwatch.stamp();
    member.ticks.add(self.stopwatch.nanoseconds(start, end));
    start = end;
  }
  self.world.step();
  if (--steps_to_exchange_ > 0) return false;
  steps_to_exchange_ = exchange_steps_;
  const double now = self.world.timeSeconds();
  for (std::size_t i = 0; i < self.members.size(); ++i) {
    if (!options_.reload_sensor_when_landed) break;
    sim::SimulatedVehicle& vehicle = self.world.vehicle(i);
    const sim::VehicleTruth& truth = vehicle.truth();
    if (truth.payload_released && truth.feet_on_ground && !self.members[i].agent->state(now).armed) vehicle.loadSensor();
  }
  const double state_period_s = 1.0 / options_.state_rate_hz;
  for (FleetMember& member : self.members) member.exchange(now, state_period_s);
  return true;
}

double SimulatedFleet::timeSeconds() const { return implementation_->world.timeSeconds(); }
std::int64_t SimulatedFleet::timeNanoseconds() const { return implementation_->world.clock().nowNanoseconds(); }

bool SimulatedFleet::agentsConnected() const {
  return std::all_of(implementation_->members.begin(), implementation_->members.end(),
                     [](const FleetMember& member) { return !member.link || member.link->connected(); });
}

bool SimulatedFleet::scriptsFinished() const {
  return std::all_of(implementation_->members.begin(), implementation_->members.end(),
                     [](const FleetMember& member) { return member.script && member.script->finished(); });
}

const skills::GoalSequence* SimulatedFleet::script(std::size_t index) const {
  const auto& script = implementation_->members.at(index).script;
  return script ? &*script : nullptr;
}
DurationSummary SimulatedFleet::agentTickTimes(std::size_t index) const {
  return implementation_->members.at(index).ticks.summary();
}

std::size_t SimulatedFleet::indexOf(const std::string& vehicle_id) const {
  for (std::size_t i = 0; i < implementation_->members.size(); ++i) {
    if (implementation_->members[i].agent->id() == vehicle_id) return i;
  }
  return implementation_->members.size();
}

}  // namespace bondline::runner
