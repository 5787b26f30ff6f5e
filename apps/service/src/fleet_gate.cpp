#include "bondline/service/fleet_gate.hpp"

#include <algorithm>

namespace bondline::service {

bool FleetGate::update(const std::vector<std::string>& expected, const std::vector<orchestrator::FleetEntry>& fleet,
                       std::size_t matched_goal_readers) {
  if (open_.load()) return true;
  std::string missing;
  for (const std::string& id : expected) {
    const auto entry = std::find_if(fleet.begin(), fleet.end(),
                                    [&](const orchestrator::FleetEntry& candidate) { return candidate.vehicle_id == id; });
    std::string why;
    if (entry == fleet.end()) {
      why = "not heard from";
    } else if (entry->health != orchestrator::VehicleHealth::alive) {
      why = orchestrator::vehicleHealthName(entry->health);
    } else if (!entry->state) {
      why = "no state yet";
    }
    if (!why.empty()) missing += (missing.empty() ? "" : ", ") + id + " (" + why + ")";
  }
  if (matched_goal_readers < expected.size()) {
    missing += (missing.empty() ? "" : "; ") + std::to_string(matched_goal_readers) + " of " +
               std::to_string(expected.size()) + " goal readers matched";
  }
  if (missing.empty() && !expected.empty()) {
    open();
    return true;
  }
  std::lock_guard lock(mutex_);
  waiting_for_ = expected.empty() ? "the scenario names no vehicle" : "waiting for the fleet: " + missing;
  return false;
}

void FleetGate::open() { open_.store(true); }

std::string FleetGate::waitingFor() const {
  std::lock_guard lock(mutex_);
  return waiting_for_;
}

api::ServiceReply FleetGate::submit(const nlohmann::json& request) {
  if (!open_.load()) {
    return api::ServiceReply::failure(api::ServiceStatus::unavailable,
                                      "the fleet is not connected yet (" + waitingFor() + "); try again shortly");
  }
  return inner_.submit(request);
}

api::ServiceReply FleetGate::health() {
  if (!open_.load()) {
    return api::ServiceReply::failure(api::ServiceStatus::unavailable, "starting: " + waitingFor());
  }
  return inner_.health();
}

}  // namespace bondline::service
