#pragma once
// Buffered CSV telemetry of one vehicle in a mission run: the columns the
// flight plots read (t, phase, tracking, x, y, z, ref_*) plus the force.
#include <cstdio>
#include <string>

#include "bondline/agents/skills/skill_agent.hpp"
#include "bondline/sim/simulated_vehicle.hpp"

namespace bondline::runner {

class MissionTelemetry {
 public:
  explicit MissionTelemetry(const std::string& path);
  ~MissionTelemetry();
  MissionTelemetry(const MissionTelemetry&) = delete;
  MissionTelemetry& operator=(const MissionTelemetry&) = delete;
  void write(double time_s, const skills::SkillAgent& agent, const sim::VehicleTruth& truth);

 private:
  std::FILE* file_ = nullptr;
};

}  // namespace bondline::runner
