#pragma once
// The sim process's truth record for reports (issue 15): each sensor a
// manipulator releases is measured once the world has had `settle_s` to
// settle after the release, with the `bondline run` report's definitions
// (measureMissionTruth), and handed out once as a SensorTruthMessage for the
// bondline_sensor_truth topic. The resin it is scored against is what was
// first deposited since that vehicle's previous release (the sim knows no
// missions; one sensor per mission makes that the mission's own spray).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bondline/core/truth_messages.hpp"

namespace bondline::runner {

class SimulatedFleet;

class SensorTruthRecorder {
 public:
  static constexpr double kSettle_s = 2.0;  // s of simulation time, as the embedded service waits

  explicit SensorTruthRecorder(double settle_s = kSettle_s) : settle_s_(settle_s) {}

  // After an exchange: the releases that have settled since the last call, measured now.
  std::vector<SensorTruthMessage> update(SimulatedFleet& fleet);

 private:
  struct Pending {
    std::string vehicle_id;
    std::uint32_t release_index = 0;
    double released_s = 0.0;
    std::optional<double> paint_since_s;
  };
  double settle_s_;
  std::map<std::string, std::uint32_t> noticed_;  // releases noticed per vehicle
  std::map<std::string, double> last_release_s_;
  std::vector<Pending> pending_;
};

}  // namespace bondline::runner
