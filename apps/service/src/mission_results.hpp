#pragma once
// The embedded service's measurements of its missions, from the simulation's
// truth, with the same definitions as the `bondline run` report
// (runner/mission_measurement.hpp): the tool force over the cure, and once a
// mission has finished and the world has settled, the bond, the sensor's
// placement and orientation. Follows the desk's typed event log (no second
// view of the orchestrator), takes the manipulator and the surface normal from
// the typed mission, and posts each result with MissionDesk::setResult. Runs
// on the simulation thread, between fleet steps.
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "bondline/orchestrator/mission_desk.hpp"
#include "bondline/scenario/scenario_parameters.hpp"
#include "bondline/runner/mission_measurement.hpp"

namespace bondline::runner {
class SimulatedFleet;
}

namespace bondline::service {

class MissionResults {
 public:
  // How long the world is left to settle after a mission finished before its
  // truth is measured (as `bondline run` waits before its report).
  static constexpr double kSettleAfterFinish = 2.0;  // s of mission time

  // Events up to `after_event_id` (the journal's, from before this run) are not followed.
  MissionResults(orchestrator::MissionDesk& desk, runner::SimulatedFleet& fleet, const ScenarioParameters& scenario,
                 std::uint64_t after_event_id);

  // After each exchange: follow the new events, sample the cures, post the
  // results that are due. `dt_s` is the exchange period.
  void update(double now_s, double dt_s);
  std::size_t posted() const { return posted_; }
  // A cure is being sampled or a finished mission waits for its measurement:
  // the world must go on being simulated for it.
  bool measuring() const;

 private:
  struct Followed {
    std::string manipulator_id;
    Vector3 normal = -Vector3::UnitX();
    bool curing = false;
    std::optional<behaviors::MissionPhase> surface_phase;  // where the mission works at the surface, if it does
    runner::CureForceStatistics cure;
    runner::ImpactWatch impact;
    // Taken when the mission leaves the queue: what of the world is its own.
    std::optional<runner::MissionTruthWindow> window;
    std::optional<double> finished_s;
  };
  Followed& follow(const std::string& mission_id);
  void post(const std::string& mission_id, Followed& followed);

  orchestrator::MissionDesk& desk_;
  runner::SimulatedFleet& fleet_;
  const ScenarioParameters& scenario_;
  std::uint64_t last_event_id_;
  std::map<std::string, Followed> missions_;
  std::size_t posted_ = 0;
};

}  // namespace bondline::service
