#pragma once
// How the orchestrator reaches the agents: goals out; statuses, states,
// detections and health changes in. bus/ implements it over Cyclone DDS
// (BusVehicleLink, beside the agents' end, AgentBusLink); the journal wraps it
// (JournalingVehicleLink); unit tests implement it with scripted agents.
#include <string>
#include <vector>

#include "bondline/core/mission_messages.hpp"

namespace bondline {

struct LinkInbox {
  std::vector<SkillStatus> statuses;
  std::vector<VehicleStateMessage> states;
  std::vector<DetectionMessage> detections;
  std::vector<std::string> lost_vehicles;   // health: liveliness lost since the last poll
  std::vector<std::string> alive_vehicles;  // health: (re)appeared since the last poll
};

class VehicleLink {
 public:
  virtual ~VehicleLink() = default;
  virtual void send(const SkillGoal& goal) = 0;
  // Everything that arrived since the last call, in arrival order per kind.
  virtual LinkInbox poll() = 0;
};

}  // namespace bondline
