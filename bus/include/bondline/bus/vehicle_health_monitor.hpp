#pragma once
// The orchestrator's view of which vehicles are there, from DDS liveliness and
// nothing home-made: every agent's state writer asserts liveliness with a
// short lease (WriterOptions), and this monitor's state reader sees each
// vehicle's instance state change when the lease expires (process killed or
// hung: `lost`) or when the writer is deleted (clean exit: `departed`). A
// vehicle that publishes again is `alive` again.
//
// A clean exit disposes the vehicle's instances. The state topic is
// best-effort, so its dispose can be lost on a busy machine, and the vehicle
// would then read `lost` once the lease ran out; the monitor therefore also
// takes the departure from the reliable status topic's dispose (an agent that
// ever reported a status), and a departed vehicle stays departed when its
// state instance then reports no writers.
//
// It also keeps each vehicle's latest state, since it reads them anyway.
// update() polls; the time it is given stamps the changes (the caller's clock,
// never read here).
#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bondline/bus/bus_error.hpp"
#include "bondline/bus/bus_reader.hpp"
#include "bondline/core/mission_messages.hpp"

namespace bondline::bus {

enum class VehicleHealth : std::uint8_t {
  alive = 0,
  lost,      // its state writer's liveliness expired: the process died or hangs
  departed,  // its state writer was deleted: a clean exit
};

const char* vehicleHealthName(VehicleHealth health);

struct VehicleHealthChange {
  std::string vehicle_id;
  VehicleHealth health = VehicleHealth::alive;
  double time_s = 0.0;  // the `now_s` of the update() that saw it
};

struct VehicleHealthRecord {
  std::string vehicle_id;
  VehicleHealth health = VehicleHealth::alive;
  double since_s = 0.0;  // when it entered `health`
  std::optional<VehicleStateMessage> last_state;
  double last_state_received_s = 0.0;  // caller's time of the update() that took last_state
};

struct HealthUpdate {
  std::vector<VehicleHealthChange> changes;  // in the order they were seen
};

class VehicleHealthMonitor {
 public:
  // Throws BusError when the reader cannot be created.
  explicit VehicleHealthMonitor(const BusParticipant& participant);

  // Takes every state and instance change received since the last call. A
  // non-finite `now_s` is rejected (invalid_time) and nothing is taken.
  Result<HealthUpdate, BusCode> update(double now_s);

  std::optional<VehicleHealthRecord> record(const std::string& vehicle_id) const;
  std::vector<VehicleHealthRecord> records() const;  // sorted by vehicle id
  bool isAlive(const std::string& vehicle_id) const;

  // Blocks until the state reader has something to take, or `timeout` (wall
  // time, inside DDS). For loops in their own process.
  bool waitForData(std::chrono::nanoseconds timeout) { return reader_.waitForData(timeout); }

 private:
  void apply(const std::string& vehicle_id, VehicleHealth health, double now_s, HealthUpdate& update);

  VehicleStateReader reader_;
  SkillStatusReader status_reader_;  // instance states only: the departures
  std::map<std::string, VehicleHealthRecord> records_;
};

}  // namespace bondline::bus
