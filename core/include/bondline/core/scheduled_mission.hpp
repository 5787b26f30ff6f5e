#pragma once
// A mission in a scripted scenario's schedule (`missions:` keyed by id): the
// mission itself and when the run submits it. When to submit is the script's
// business, not the mission's, so it stays out of MissionSpec.
#include "bondline/core/mission_spec.hpp"

namespace bondline {

struct ScheduledMission {
  MissionSpec mission;
  double submit_at_s = 0.0;  // s of simulation time
};

}  // namespace bondline
