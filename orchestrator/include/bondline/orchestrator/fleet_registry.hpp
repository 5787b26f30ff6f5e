#pragma once
// What the orchestrator knows of each vehicle: its latest state, when it was
// heard from (mission time), and its health as the bus reports it.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bondline/core/mission_messages.hpp"

namespace bondline::orchestrator {

enum class VehicleHealth { unknown, alive, lost };
const char* vehicleHealthName(VehicleHealth health);

struct FleetEntry {
  std::string vehicle_id;
  VehicleHealth health = VehicleHealth::unknown;
  std::optional<VehicleStateMessage> state;
  double last_heard_s = -1.0;       // mission time of the latest state
  std::string allocated_to;         // mission id, empty when free
};

class FleetRegistry {
 public:
  void onState(const VehicleStateMessage& state, double now_s);
  void onLost(const std::string& vehicle_id);
  void onAlive(const std::string& vehicle_id);
  void allocate(const std::string& vehicle_id, const std::string& mission_id);
  void release(const std::string& mission_id);

  const FleetEntry* find(const std::string& vehicle_id) const;
  bool isFree(const std::string& vehicle_id) const;
  std::vector<FleetEntry> entries() const;

 private:
  FleetEntry& entry(const std::string& vehicle_id);
  std::map<std::string, FleetEntry> entries_;
};

}  // namespace bondline::orchestrator
