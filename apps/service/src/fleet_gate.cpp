#include "bondline/service/fleet_gate.hpp"

namespace bondline::service {

bool FleetGate::update(const std::vector<std::string>& expected, const nlohmann::json& fleet_reply,
                       std::size_t matched_goal_readers) {
  if (open_.load()) return true;
  std::string missing;
  for (const std::string& id : expected) {
    std::string health = "not heard from";
    if (fleet_reply.contains("vehicles") && fleet_reply["vehicles"].is_array()) {
      for (const nlohmann::json& vehicle : fleet_reply["vehicles"]) {
        if (vehicle.value("vehicle_id", "") != id) continue;
        health = vehicle.value("health", "unknown");
        if (health == "alive" && vehicle.contains("state") && vehicle["state"].is_null()) health = "no state yet";
      }
    }
    if (health != "alive") missing += (missing.empty() ? "" : ", ") + id + " (" + health + ")";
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
