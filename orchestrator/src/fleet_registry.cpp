#include "bondline/orchestrator/fleet_registry.hpp"

namespace bondline::orchestrator {

const char* vehicleHealthName(VehicleHealth health) {
  switch (health) {
    case VehicleHealth::unknown: return "unknown";
    case VehicleHealth::alive: return "alive";
    case VehicleHealth::lost: return "lost";
  }
  return "unknown";
}

FleetEntry& FleetRegistry::entry(const std::string& vehicle_id) {
  FleetEntry& found = entries_[vehicle_id];
  found.vehicle_id = vehicle_id;
  return found;
}

void FleetRegistry::onState(const VehicleStateMessage& state, double now_s) {
  FleetEntry& found = entry(state.vehicle_id);
  found.state = state;
  found.last_heard_s = now_s;
  // A state is proof of life; loss is only ever reported by the bus's liveliness.
  if (found.health == VehicleHealth::unknown) found.health = VehicleHealth::alive;
}

void FleetRegistry::onLost(const std::string& vehicle_id) { entry(vehicle_id).health = VehicleHealth::lost; }
void FleetRegistry::onAlive(const std::string& vehicle_id) { entry(vehicle_id).health = VehicleHealth::alive; }

void FleetRegistry::allocate(const std::string& vehicle_id, const std::string& mission_id) {
  entry(vehicle_id).allocated_to = mission_id;
}

void FleetRegistry::release(const std::string& mission_id) {
  for (auto& [id, found] : entries_) {
    if (found.allocated_to == mission_id) found.allocated_to.clear();
  }
}

const FleetEntry* FleetRegistry::find(const std::string& vehicle_id) const {
  const auto found = entries_.find(vehicle_id);
  return found == entries_.end() ? nullptr : &found->second;
}

bool FleetRegistry::isFree(const std::string& vehicle_id) const {
  const FleetEntry* found = find(vehicle_id);
  return !found || found->allocated_to.empty();
}

std::vector<FleetEntry> FleetRegistry::entries() const {
  std::vector<FleetEntry> list;
  for (const auto& [id, found] : entries_) list.push_back(found);
  return list;
}

}  // namespace bondline::orchestrator
