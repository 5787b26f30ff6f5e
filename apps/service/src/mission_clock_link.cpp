#include "bondline/service/mission_clock_link.hpp"

#include <cmath>
#include <optional>

namespace bondline::service {

std::optional<double> MissionClockLink::latestAgentTime() const {
  if (!heard_.load()) return std::nullopt;
  return latest_agent_s_.load();
}

void MissionClockLink::send(const SkillGoal& goal) {
  if (stamp_) stamp_(now_s_.load());
  inner_.send(goal);
}

LinkInbox MissionClockLink::poll() {
  if (stamp_) stamp_(now_s_.load());
  LinkInbox inbox = inner_.poll();
  // The newest stamp of this poll, not of all time: a restarted sim reads lower
  // again, and the mission clock must see that to take a new offset.
  std::optional<double> newest;
  for (const VehicleStateMessage& state : inbox.states) {
    if (std::isfinite(state.time_s) && (!newest || state.time_s > *newest)) newest = state.time_s;
  }
  if (newest) {
    latest_agent_s_.store(*newest);
    heard_.store(true);
  }
  return inbox;
}

}  // namespace bondline::service
