#include "bondline/bus/bus_vehicle_link.hpp"

#include <string>

#include "bondline/bus/bus_reader.hpp"
#include "bondline/bus/bus_writer.hpp"
#include "bondline/bus/vehicle_health_monitor.hpp"
#include "bondline/core/logging.hpp"

namespace bondline::bus {
namespace {

const logging::Logger kLog(logging::Component::bus);

}  // namespace

struct BusVehicleLink::Implementation {
  explicit Implementation(const BusParticipant& participant)
      : goals(participant), statuses(participant), detections(participant), health(participant) {}
  SkillGoalWriter goals;
  BusReader<SkillStatus> statuses;
  BusReader<DetectionMessage> detections;
  VehicleHealthMonitor health;
  std::map<std::string, double> last_state_time;  // agent clock of the last state passed on, per vehicle
};

BusVehicleLink::BusVehicleLink(const BusParticipant& participant)
    : implementation_(std::make_unique<Implementation>(participant)) {}

BusVehicleLink::~BusVehicleLink() = default;

void BusVehicleLink::send(const SkillGoal& goal) {
  const Status<BusCode> result = implementation_->goals.publish(goal);
  if (!result.ok()) {
    ++rejected_goals_;
    kLog.warn("goal " + std::to_string(goal.goal_id) + " not sent: " + result.message(), {{}, goal.vehicle_id});
  }
}

int BusVehicleLink::matchedAgents() const { return implementation_->goals.matchedReaderCount(); }

LinkInbox BusVehicleLink::poll() {
  LinkInbox inbox;
  inbox.statuses = implementation_->statuses.takeAll();
  inbox.detections = implementation_->detections.takeAll();
  const Result<HealthUpdate, BusCode> update = implementation_->health.update(now_s_);
  if (!update) {
    // The states wait in the reader for a poll with a good time; said once per run of bad ones.
    ++refused_health_updates_;
    if (!health_refused_) kLog.warn(update.message());
  }
  health_refused_ = !update.ok();
  for (const VehicleHealthChange& change : update.value().changes) {
    if (change.health == VehicleHealth::alive) {
      kLog.info("alive", {{}, change.vehicle_id});
      inbox.alive_vehicles.push_back(change.vehicle_id);
    } else {
      kLog.warn("lost: its liveliness lapsed", {{}, change.vehicle_id});
      inbox.lost_vehicles.push_back(change.vehicle_id);
    }
  }
  // The monitor keeps the latest state per vehicle; pass on the new ones.
  for (const VehicleHealthRecord& record : implementation_->health.records()) {
    if (!record.last_state) continue;
    auto [entry, inserted] = implementation_->last_state_time.try_emplace(record.vehicle_id, -1e300);
    if (record.last_state->time_s > entry->second) {
      entry->second = record.last_state->time_s;
      inbox.states.push_back(*record.last_state);
    }
  }
  return inbox;
}

}  // namespace bondline::bus
