#pragma once
// The central orchestrator: a queue of sensor-mount missions, each run by its
// own hierarchical state machine (behaviors/), over one link to the agents.
// Missions start in the order they were submitted, as soon as both of their
// vehicles are free; goal ids are unique and increasing across all of them.
// Time is an argument: the mission clock of whoever calls update().
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "bondline/behaviors/mission_policy.hpp"
#include "bondline/behaviors/mission_state.hpp"
#include "bondline/behaviors/sensor_mount_mission.hpp"
#include "bondline/orchestrator/fleet_registry.hpp"
#include "bondline/core/vehicle_link.hpp"

namespace bondline::orchestrator {

// Why the orchestrator refused a mission or a command (core/result.hpp).
enum class OrchestratorCode {
  ok,
  invalid_input,  // a snapshot that does not restore
  not_found,      // no mission of that id
  conflict,       // the id exists, a vehicle is taken, or the mission's state refuses the command
  machine_refused,  // a mission's machine refused to start or advance at this time (e.g. before its own)
};

struct MissionTransitionEvent {
  std::string mission_id;
  double time_s = 0.0;
  behaviors::MissionStatePath from;
  behaviors::MissionStatePath to;
};

class Orchestrator {
 public:
  Orchestrator(VehicleLink& link, behaviors::MissionPolicy policy, std::uint64_t first_goal_id = 1);
  ~Orchestrator();
  Orchestrator(const Orchestrator&) = delete;
  Orchestrator& operator=(const Orchestrator&) = delete;

  // Validates (every bad field named; nothing changes then) and queues.
  [[nodiscard]] std::vector<FieldIssue> submit(const MissionSpec& spec, double now_s);
  // Takes over a mission from its journaled snapshot after a restart
  // (SensorMountMission::restore; the goal ids given to this orchestrator must
  // lie above the snapshot's), started, with its vehicles allocated to it
  // again. Refused when the snapshot does not restore, the id exists, or a
  // vehicle it holds is allocated to another mission. Mission time must go on
  // from the snapshot's (update() with an earlier time is refused by the machine).
  Status<OrchestratorCode> adopt(const nlohmann::json& snapshot, double submitted_s);
  // Polls the link, feeds the running missions, starts queued ones. A mission
  // whose machine refuses the time (not finite, before the machine's own: an
  // adopted mission's clock is its snapshot's) stays where it is and still
  // takes the messages; the update goes on for the others and then answers
  // machine_refused, naming each such mission and the machine's reason (a
  // refused start during submit() is reported by the next update()).
  Status<OrchestratorCode> update(double now_s);

  // An operator's command. A queued mission can only be aborted (it never
  // starts then); the machine decides for a started one.
  Status<OrchestratorCode> command(const std::string& mission_id, const behaviors::MissionCommand& command);

  std::vector<std::string> missionIds() const;
  // Counts the missions that left the queue (started, or aborted there): a
  // caller that sees it unchanged knows every queued mission is still queued
  // without asking each one (the desk, with thousands queued).
  std::uint64_t leftQueueCount() const { return left_queue_count_; }
  bool queued(const std::string& mission_id) const;
  std::optional<behaviors::MissionReport> report(const std::string& mission_id) const;
  // The mission machine's snapshot (SensorMountMission::snapshot()) for the
  // journal; nullopt for an unknown id or a mission still queued.
  std::optional<nlohmann::json> snapshot(const std::string& mission_id) const;
  // Every mission ended and its vehicles flown home (or lost).
  bool allFinished() const;
  const FleetRegistry& fleet() const { return fleet_; }
  std::uint64_t lastGoalId() const { return next_goal_id_ - 1; }
  void setTransitionListener(std::function<void(const MissionTransitionEvent&)> listener) {
    transition_listener_ = std::move(listener);
  }

 private:
  class Dispatcher;
  struct MissionSlot {
    MissionSpec spec;
    std::unique_ptr<behaviors::SensorMountMission> mission;
    bool started = false;
    bool released = false;
    std::string cancelled_reason;  // aborted while still queued
    double submitted_s = 0.0;
  };
  MissionSlot* find(const std::string& mission_id);
  const MissionSlot* find(const std::string& mission_id) const;
  void startQueued(double now_s);  // a refused start goes to refusals_
  behaviors::MissionReport waitingReport(const MissionSlot& slot) const;

  VehicleLink& link_;
  behaviors::MissionPolicy policy_;
  std::uint64_t next_goal_id_;
  std::unique_ptr<Dispatcher> dispatcher_;
  FleetRegistry fleet_;
  std::vector<std::unique_ptr<MissionSlot>> missions_;  // in submission order
  std::unordered_map<std::string, MissionSlot*> by_id_;  // the same slots: a lookup is not a scan
  std::uint64_t left_queue_count_ = 0;
  std::function<void(const MissionTransitionEvent&)> transition_listener_;
  std::vector<std::string> refusals_;  // what the machines refused since the last update() answered
  double now_s_ = 0.0;
};

}  // namespace bondline::orchestrator
