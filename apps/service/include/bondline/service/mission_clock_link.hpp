#pragma once
// Between the orchestrator and the links below it (journaling, bus): hands them
// the mission time before each poll and send, and notes the latest agent clock
// seen in a vehicle state. The run loop sets the time from its own thread; the
// links read it only inside orchestrator calls, which run under the mission
// service's lock, so they never race with it.
#include <atomic>
#include <functional>
#include <optional>

#include "bondline/core/vehicle_link.hpp"

namespace bondline::service {

class MissionClockLink final : public VehicleLink {
 public:
  // `stamp` gives the links below the mission time (their setTime); `inner` must outlive this.
  MissionClockLink(VehicleLink& inner, std::function<void(double now_s)> stamp)
      : inner_(inner), stamp_(std::move(stamp)) {}

  void setMissionTime(double now_s) { now_s_.store(now_s); }
  double missionTime() const { return now_s_.load(); }
  // The newest VehicleStateMessage::time_s of the latest poll that had states
  // (the agents' clock); none before the first.
  std::optional<double> latestAgentTime() const;

  void send(const SkillGoal& goal) override;
  LinkInbox poll() override;

 private:
  VehicleLink& inner_;
  std::function<void(double)> stamp_;
  std::atomic<double> now_s_{0.0};
  std::atomic<bool> heard_{false};
  std::atomic<double> latest_agent_s_{0.0};
};

}  // namespace bondline::service
