#pragma once
// The MissionService the HTTP server sees while `bondline serve` starts: it
// answers GET /v1/health with 503 and refuses submissions (503) until the
// fleet is connected (every vehicle of the scenario heard from and alive), so
// that a client waiting for health 200 knows its first mission will reach the
// vehicles. Everything else (reading missions and events, commands on missions
// restored from the journal) passes through at once.
#include <atomic>
#include <mutex>
#include <string>
#include <vector>

#include "bondline/api/mission_service.hpp"
#include "bondline/orchestrator/fleet_registry.hpp"

namespace bondline::service {

class FleetGate final : public api::MissionService {
 public:
  explicit FleetGate(api::MissionService& inner) : inner_(inner) {}

  // Opens the gate once every vehicle in `expected` is in `fleet` (the
  // orchestrator's entries) alive and with a state, and as many agents' goal
  // readers are matched (`matched_goal_readers`: a goal sent before discovery
  // would go nowhere); else records what is missing. Returns whether the gate
  // is open.
  bool update(const std::vector<std::string>& expected, const std::vector<orchestrator::FleetEntry>& fleet,
              std::size_t matched_goal_readers);
  void open();
  bool isOpen() const { return open_.load(); }
  std::string waitingFor() const;

  api::ServiceReply submit(const nlohmann::json& request) override;
  api::ServiceReply list(const std::string& state_filter) override { return inner_.list(state_filter); }
  api::ServiceReply get(const std::string& mission_id) override { return inner_.get(mission_id); }
  api::ServiceReply command(const std::string& mission_id, const behaviors::MissionCommand& command) override {
    return inner_.command(mission_id, command);
  }
  api::EventPage events(const std::string& mission_id, std::uint64_t after_id, std::size_t limit) override {
    return inner_.events(mission_id, after_id, limit);
  }
  api::ServiceReply fleet() override { return inner_.fleet(); }
  api::ServiceReply vehicle(const std::string& vehicle_id) override { return inner_.vehicle(vehicle_id); }
  api::ServiceReply health() override;
  api::ServiceReply world() override { return inner_.world(); }
  api::ServiceReply sensors() override { return inner_.sensors(); }

 private:
  api::MissionService& inner_;
  std::atomic<bool> open_{false};
  mutable std::mutex mutex_;
  std::string waiting_for_ = "the fleet has not reported yet";
};

}  // namespace bondline::service
