#include "bondline/bus/vehicle_health_monitor.hpp"

#include <cmath>
#include <utility>

namespace bondline::bus {
namespace {

VehicleHealth healthOf(InstanceState state) {
  switch (state) {
    case InstanceState::alive: return VehicleHealth::alive;
    case InstanceState::no_writers: return VehicleHealth::lost;
    case InstanceState::disposed: return VehicleHealth::departed;
  }
  return VehicleHealth::lost;
}

}  // namespace

const char* vehicleHealthName(VehicleHealth health) {
  switch (health) {
    case VehicleHealth::alive: return "alive";
    case VehicleHealth::lost: return "lost";
    case VehicleHealth::departed: return "departed";
  }
  return "unknown";
}

VehicleHealthMonitor::VehicleHealthMonitor(const BusParticipant& participant)
    : reader_(participant), status_reader_(participant) {}

Result<HealthUpdate, BusCode> VehicleHealthMonitor::update(double now_s) {
  if (!std::isfinite(now_s)) return failure(BusCode::invalid_time, "vehicle health: the time is not finite");
  HealthUpdate result;
  // Every sample of one take reports its instance's current state, so the
  // last one per vehicle decides; a state taken together with a lost instance
  // (the writer died right after it) still counts as the last state.
  for (ReceivedSample<VehicleStateMessage>& sample : reader_.takeSamples()) {
    const VehicleHealth health = healthOf(sample.instance_state);
    // The state's "no writers" after a departure is the same clean exit, seen
    // again once the lease ran out (its dispose was lost on the way).
    const auto known = records_.find(sample.vehicle_id);
    const bool departed = known != records_.end() && known->second.health == VehicleHealth::departed;
    if (!(departed && health == VehicleHealth::lost)) apply(sample.vehicle_id, health, now_s, result);
    if (sample.message) {
      VehicleHealthRecord& record = records_.at(sample.vehicle_id);
      record.last_state = std::move(sample.message);
      record.last_state_received_s = now_s;
    }
  }
  for (const ReceivedSample<SkillStatus>& sample : status_reader_.takeSamples()) {
    if (sample.instance_state == InstanceState::disposed) apply(sample.vehicle_id, VehicleHealth::departed, now_s, result);
  }
  return result;
}

void VehicleHealthMonitor::apply(const std::string& vehicle_id, VehicleHealth health, double now_s,
                                 HealthUpdate& update) {
  auto [position, inserted] = records_.try_emplace(vehicle_id);
  VehicleHealthRecord& record = position->second;
  if (!inserted && record.health == health) return;
  record.vehicle_id = vehicle_id;
  record.health = health;
  record.since_s = now_s;
  update.changes.push_back({vehicle_id, health, now_s});
}

std::optional<VehicleHealthRecord> VehicleHealthMonitor::record(const std::string& vehicle_id) const {
  const auto position = records_.find(vehicle_id);
  if (position == records_.end()) return std::nullopt;
  return position->second;
}

std::vector<VehicleHealthRecord> VehicleHealthMonitor::records() const {
  std::vector<VehicleHealthRecord> all;
  all.reserve(records_.size());
  for (const auto& [vehicle_id, record] : records_) all.push_back(record);
  return all;
}

bool VehicleHealthMonitor::isAlive(const std::string& vehicle_id) const {
  const auto found = record(vehicle_id);
  return found && found->health == VehicleHealth::alive;
}

}  // namespace bondline::bus
