#pragma once
// How the mission machine reaches the vehicles. The orchestrator implements it
// over the bus; unit tests implement it with a recorder. Goal ids come from the
// orchestrator because they must be unique across every mission it runs (and
// keep increasing across a restart from the journal).
#include <cstdint>

#include "bondline/core/mission_messages.hpp"

namespace bondline::behaviors {

class SkillDispatcher {
 public:
  virtual ~SkillDispatcher() = default;
  // A fresh id, greater than every id handed out before.
  virtual std::uint64_t nextGoalId() = 0;
  // Fire and forget: the answer comes back as SkillStatus messages. A cancel
  // carries the id of the goal it stops.
  virtual void send(const SkillGoal& goal) = 0;
};

}  // namespace bondline::behaviors
