#pragma once
// `serve --external-agents`'s measurements of its missions: serve has no
// world of its own, so it takes the truth record `bondline sim` publishes for
// reports (bondline_sensor_truth, core/truth_messages.hpp) and posts, per
// finished mission, the truth of the sensor its manipulator released: bond,
// bond reason, sensor position and face, placement error and depth,
// orientation (also against the mission's given normal), with the embedded
// result's names. The mission's sensor is the first its manipulator released
// after the mission left the queue. What two processes cannot share (the
// force on the tool over the cure, the impacts: per-step physics) is left
// out, not filled with zeros. Missions re-attached after a service restart
// are not followed (the events of their start are from before it).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "bondline/core/truth_messages.hpp"
#include "bondline/orchestrator/mission_desk.hpp"

namespace bondline::service {

class TruthRecordResults {
 public:
  // How long after a mission finished a missing record is waited for (the sim
  // measures 2 s after a release; the rest is the bus).
  static constexpr double kWaitForRecord = 10.0;  // s of mission time

  TruthRecordResults(orchestrator::MissionDesk& desk, std::uint64_t after_event_id);

  void onRecord(const SensorTruthMessage& record);
  // After each step: follow the new events, post the results that are due.
  void update(double now_s);
  std::size_t posted() const { return posted_; }

 private:
  struct Followed {
    std::string manipulator_id;
    Vector3 normal = -Vector3::UnitX();
    std::optional<std::uint32_t> release_index;  // the mission's sensor: this vehicle's release number
    std::optional<double> finished_s;
  };
  Followed& follow(const std::string& mission_id);
  void post(const std::string& mission_id, const Followed& followed, const SensorTruthMessage* record);

  orchestrator::MissionDesk& desk_;
  std::uint64_t last_event_id_;
  std::map<std::string, Followed> missions_;
  std::map<std::pair<std::string, std::uint32_t>, SensorTruthMessage> records_;
  std::map<std::string, std::uint32_t> releases_heard_;  // per vehicle: the highest release index + 1
  std::size_t posted_ = 0;
};

}  // namespace bondline::service
