#include "agent_bus_host.hpp"

#include <cstdio>

#include "bondline/bus/bus_participant.hpp"
#include "bondline/bus/bus_reader.hpp"
#include "bondline/bus/bus_writer.hpp"

namespace bondline::runner {

struct AgentBusHost::Implementation {
  Implementation(const bus::BusDomain& domain, const std::string& vehicle_id)
      : participant(domain, bus::ParticipantOptions{"bondline-agent-" + vehicle_id}),
        goals(participant, bus::ReaderOptions{vehicle_id}),
        statuses(participant),
        states(participant),
        detections(participant) {}
  bus::BusParticipant participant;
  bus::BusReader<SkillGoal> goals;
  bus::SkillStatusWriter statuses;
  bus::VehicleStateWriter states;
  bus::DetectionWriter detections;
};

namespace {

void report(const bus::PublishResult& result, const char* what) {
  if (!result.ok()) std::fprintf(stderr, "bondline: %s not published: %s\n", what, result.message.c_str());
}

}  // namespace

AgentBusHost::AgentBusHost(const bus::BusDomain& domain, skills::SkillAgent& agent, double state_rate_hz)
    : implementation_(std::make_unique<Implementation>(domain, agent.id())),
      agent_(agent),
      state_period_s_(1.0 / state_rate_hz) {}

AgentBusHost::~AgentBusHost() = default;

void AgentBusHost::exchange(double time_s) {
  for (const SkillGoal& goal : implementation_->goals.takeAll()) {
    ++goals_received_;
    agent_.submit(goal, time_s);
  }
  for (const SkillStatus& status : agent_.takeStatusUpdates()) report(implementation_->statuses.publish(status), "status");
  for (const DetectionMessage& detection : agent_.takeDetections()) publishDetection(detection);
  if (agent_.ready() && (!last_state_s_ || time_s - *last_state_s_ >= state_period_s_ - 1e-9)) {
    report(implementation_->states.publish(agent_.state(time_s)), "state");
    last_state_s_ = time_s;
  }
}

bool AgentBusHost::connected() const {
  return implementation_->goals.matchedWriterCount() > 0 && implementation_->statuses.matchedReaderCount() > 0 &&
         implementation_->states.matchedReaderCount() > 0 && implementation_->detections.matchedReaderCount() > 0;
}

void AgentBusHost::publishDetection(const DetectionMessage& detection) {
  report(implementation_->detections.publish(detection), "detection");
}

}  // namespace bondline::runner
