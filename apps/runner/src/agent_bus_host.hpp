#pragma once
// Puts one skill agent on the bus: its own participant, goals for its vehicle
// in, statuses, state (at a fixed rate on the agent's clock) and detections
// out. The agent itself knows nothing of DDS.
#include <memory>
#include <optional>

#include "bondline/agents/skills/skill_agent.hpp"

namespace bondline::bus {
class BusDomain;
}

namespace bondline::runner {

class AgentBusHost {
 public:
  AgentBusHost(const bus::BusDomain& domain, skills::SkillAgent& agent, double state_rate_hz);
  ~AgentBusHost();
  AgentBusHost(const AgentBusHost&) = delete;
  AgentBusHost& operator=(const AgentBusHost&) = delete;

  // Takes the goals that arrived, hands them to the agent, publishes what it produced.
  void exchange(double time_s);
  void publishDetection(const DetectionMessage& detection);
  int goalsReceived() const { return goals_received_; }
  // Discovery is asynchronous: true once an orchestrator's goal writer and its
  // status and state readers are matched.
  bool connected() const;

 private:
  struct Implementation;
  std::unique_ptr<Implementation> implementation_;
  skills::SkillAgent& agent_;
  double state_period_s_;
  std::optional<double> last_state_s_;
  int goals_received_ = 0;
};

}  // namespace bondline::runner
