#pragma once
// Scripted fake agents for the mission machine's tests. The dispatcher records
// every goal; the fleet executes each vehicle's latest goal for a fixed time
// per skill and answers with statuses, vehicle states and (while surveying)
// locked detections of the blob. Knobs inject failures, stuck skills, missing
// detections and gaps in contact.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "bondline/behaviors/sensor_mount_mission.hpp"

namespace bondline::behaviors {

// gtest and the failure messages print states and duties by name.
inline std::ostream& operator<<(std::ostream& os, MissionStatePath path) { return os << '"' << path.text() << '"'; }
inline void PrintTo(DutyStage stage, std::ostream* os) { *os << dutyStageName(stage); }

}  // namespace bondline::behaviors

namespace bondline::behaviors::testing {

class RecordingDispatcher : public SkillDispatcher {
 public:
  std::uint64_t nextGoalId() override { return ++last_id; }
  void send(const SkillGoal& goal) override { goals.push_back(goal); }

  std::uint64_t last_id = 100;
  std::vector<SkillGoal> goals;
};

// "sprayer go_to", "manipulator cancel survey", ...
std::string describe(const SkillGoal& goal);
std::vector<std::string> describe(const std::vector<SkillGoal>& goals, std::size_t from = 0);

// The pier wall of the reference bridge: face at x = 6 m facing -x. Cure 30 s
// so that a whole mission runs in about 90 s of mission time.
MissionSpec testSpec();
MissionPolicy testPolicy();

struct FakeVehicle {
  std::string id;
  Vector3 position = Vector3::Zero();
  bool armed = false;
  bool in_contact = false;
  double remaining_flight_time_s = 1500.0;
  std::optional<SkillGoal> goal;
  double started_at_s = 0.0;
  bool contact_loss_reported = false;
  double outside_window_s = 0.0;  // hold: what the agent counted, at each step
};

class ScriptedFleet {
 public:
  explicit ScriptedFleet(const MissionSpec& spec);

  // Executes new goals, then sends both states and every live goal's status.
  void step(SensorMountMission& mission, RecordingDispatcher& dispatcher, double now);

  std::map<SkillKind, double> durations;      // spray and hold use the goal's duration
  std::map<SkillKind, std::string> failures;  // the skill fails at its end with this reason
  // The skill fails at its end this many times with this failure, then works.
  struct TransientFailure {
    SkillFailure failure = SkillFailure::no_contact;
    std::string reason;
    int times = 1;
  };
  std::map<SkillKind, TransientFailure> transient_failures;
  std::set<SkillKind> stuck;                  // the skill runs forever
  bool detections = true;
  double detection_delay_s = 3.0;  // after a survey starts
  double survey_pass_s = 20.0;     // a pass ends (succeeded) after this long
  Vector3 blob_position;
  Vector3 blob_normal;
  // Mission-time windows [from, to) in which the sensor is off the surface.
  std::vector<std::pair<double, double>> contact_gaps;
  bool hold_fails_on_contact_loss = true;
  // The pressing force the manipulator's wrist sensor reads (state's
  // filtered_force_world along the site normal) at a mission time while in
  // contact; unset: the force of its contact or hold goal.
  std::function<double(double now)> pressing_n;
  // What the agent's hold reads at its own rate (for its window account);
  // unset: as the states (pressing_n, or the goal's force).
  std::function<double(double now)> agent_pressing_n;
  // The glued face's fraction over the blob as the agent estimates it at
  // the detach: below the goal's required_overlap the detach keeps the
  // sensor and fails off_resin. Unset: on the blob's centre (0.79).
  std::optional<double> detach_face_overlap;
  double contact_loss_report_delay_s = 0.3;
  bool send_states = true;
  FakeVehicle sprayer;
  FakeVehicle manipulator;

 private:
  void receive(SensorMountMission& mission, const SkillGoal& goal, double now);
  void execute(SensorMountMission& mission, FakeVehicle& vehicle, double now);
  void report(SensorMountMission& mission, const FakeVehicle& vehicle, SkillState state, double now,
              double remaining_s = 0.0, SkillFailure failure = SkillFailure::none, const std::string& reason = {});
  bool inGap(double now) const;
  FakeVehicle* vehicleById(const std::string& id);

  std::size_t consumed_ = 0;
  double last_detection_at_ = -1e9;
  int detection_count_ = 0;
};

// A mission, its dispatcher and its fleet, stepped together every 0.1 s.
class MissionHarness {
 public:
  explicit MissionHarness(MissionSpec spec = testSpec(), MissionPolicy policy = testPolicy(), bool start = true);
  // A second harness continuing from `other`'s snapshot with copies of its fleet
  // and dispatcher: the restored mission must then behave like the original.
  static std::unique_ptr<MissionHarness> restoredFrom(const MissionHarness& other);
  MissionHarness(const MissionHarness&) = delete;
  MissionHarness& operator=(const MissionHarness&) = delete;

  void step();
  // Steps until `done` holds (checked after every step); false if max_s passed first.
  bool runUntil(const std::function<bool()>& done, double max_s = 1000.0);
  bool runUntilState(MissionStatePath path, double max_s = 1000.0);
  bool runToEnd(double max_s = 1000.0);
  // Runs on after the end until both vehicles are landed or idle.
  bool runUntilVehiclesHome(double max_s = 200.0);
  std::vector<std::string> goalsSince(std::size_t index) const { return describe(dispatcher.goals, index); }
  DutyStage duty(VehicleType role) const;

  RecordingDispatcher dispatcher;
  ScriptedFleet fleet;
  std::unique_ptr<SensorMountMission> mission;
  std::vector<MissionStatePath> visited;  // every state entered, in order
  double now = 0.0;
  long tick = 0;
  static constexpr double kStep = 0.1;

 private:
  struct Restoring {};
  MissionHarness(Restoring, const MissionHarness& other);
  void listen();
};

}  // namespace bondline::behaviors::testing
