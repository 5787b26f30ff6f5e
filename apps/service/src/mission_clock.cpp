#include "bondline/service/mission_clock.hpp"

#include <algorithm>
#include <cmath>

namespace bondline::service {

double MissionClock::onAgentTime(double agent_s) {
  if (!std::isfinite(agent_s)) return now_s_;
  if (!offset_) {
    offset_ = std::max(0.0, start_s_ - agent_s);
  } else if (agent_s < last_agent_s_ - kRestartJump) {
    offset_ = now_s_ - agent_s;
  }
  last_agent_s_ = agent_s;
  now_s_ = std::max(now_s_, agent_s + *offset_);
  return now_s_;
}

}  // namespace bondline::service
