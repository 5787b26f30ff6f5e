#include "bondline/bus/agent_bus_link.hpp"

#include "bondline/bus/bus_participant.hpp"
#include "bondline/bus/bus_reader.hpp"

namespace bondline::bus {

struct AgentBusLink::Implementation {
  Implementation(const BusDomain& domain, const std::string& vehicle_id)
      : participant(domain, ParticipantOptions{"bondline-agent-" + vehicle_id}),
        goals(participant, ReaderOptions{vehicle_id}),
        statuses(participant),
        states(participant),
        detections(participant) {}
  BusParticipant participant;
  BusReader<SkillGoal> goals;
  SkillStatusWriter statuses;
  VehicleStateWriter states;
  DetectionWriter detections;
};

AgentBusLink::AgentBusLink(const BusDomain& domain, const std::string& vehicle_id)
    : implementation_(std::make_unique<Implementation>(domain, vehicle_id)) {}

AgentBusLink::~AgentBusLink() = default;

std::vector<SkillGoal> AgentBusLink::takeGoals() { return implementation_->goals.takeAll(); }
Status<BusCode> AgentBusLink::publish(const SkillStatus& status) { return implementation_->statuses.publish(status); }
Status<BusCode> AgentBusLink::publish(const VehicleStateMessage& state) { return implementation_->states.publish(state); }
Status<BusCode> AgentBusLink::publish(const DetectionMessage& detection) {
  return implementation_->detections.publish(detection);
}

bool AgentBusLink::connected() const {
  return implementation_->goals.matchedWriterCount() > 0 && implementation_->statuses.matchedReaderCount() > 0 &&
         implementation_->states.matchedReaderCount() > 0 && implementation_->detections.matchedReaderCount() > 0;
}

bool AgentBusLink::orchestratorPresent() const { return implementation_->goals.aliveWriterCount() > 0; }

}  // namespace bondline::bus
