#pragma once
// An agent's end of the bus: its own participant, the goals for its vehicle
// in; statuses, state and detections out. Plain messages of
// core/mission_messages.hpp only: it knows no agent, so a real vehicle's
// process uses it as the simulated fleet does. The orchestrator's end is
// bus::BusVehicleLink.
#include <memory>
#include <string>
#include <vector>

#include "bondline/bus/bus_writer.hpp"
#include "bondline/core/mission_messages.hpp"

namespace bondline::bus {

class BusDomain;

class AgentBusLink {
 public:
  // The domain must outlive the link.
  AgentBusLink(const BusDomain& domain, const std::string& vehicle_id);
  ~AgentBusLink();
  AgentBusLink(const AgentBusLink&) = delete;
  AgentBusLink& operator=(const AgentBusLink&) = delete;

  // The goals for this vehicle that arrived since the last call, oldest first.
  std::vector<SkillGoal> takeGoals();
  Status<BusCode> publish(const SkillStatus& status);
  Status<BusCode> publish(const VehicleStateMessage& state);
  Status<BusCode> publish(const DetectionMessage& detection);
  // Discovery is asynchronous: true once an orchestrator's goal writer and its
  // status, state and detection readers are matched.
  bool connected() const;
  // An orchestrator's goal writer is alive now (its liveliness lease runs):
  // a killed orchestrator is absent within the lease.
  bool orchestratorPresent() const;

 private:
  struct Implementation;
  std::unique_ptr<Implementation> implementation_;
};

}  // namespace bondline::bus
