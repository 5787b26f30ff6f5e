#pragma once
// The service's mission clock, from an agent clock (the simulation's time: the
// embedded world's, or the latest state stamp heard from `bondline sim`), so
// that a slow or busy service neither stretches nor shortens a cure.
//
// Mission time never goes back: it starts at the journal's last mission time
// (a restarted world starts its clock at 0 again: the offset keeps phase
// timelines and event times increasing across restarts), and when the agent
// clock jumps back (the sim process was restarted) the offset is taken again.
// An agent clock that keeps running across a service restart (the sim stayed
// up) is used as it is, so re-attached missions continue on their own times.
#include <optional>

namespace bondline::service {

class MissionClock {
 public:
  // An agent clock more than this far behind its latest reading is a new clock.
  static constexpr double kRestartJump = 1.0;  // s

  explicit MissionClock(double start_s) : now_s_(start_s), start_s_(start_s) {}

  // An agent clock reading (non-finite ones are ignored); returns the mission time.
  double onAgentTime(double agent_s);
  double now() const { return now_s_; }
  // mission time - agent time, once there has been a reading.
  std::optional<double> offset() const { return offset_; }

 private:
  double now_s_;
  double start_s_;
  std::optional<double> offset_;
  double last_agent_s_ = 0.0;
};

}  // namespace bondline::service
