#pragma once
// Buffered CSV telemetry of one vehicle, whatever drives it: pose against
// the setpoint, attitude, speed, thrust, rotors, battery; with an arm the
// joints and the wrist sensor; a manipulator's contact columns (force
// reference, the agent's filtered force, the true pressing force, kappa,
// contact); a sprayer's nozzle.
#include <cstdio>
#include <optional>
#include <string>

#include "bondline/agents/skills/skill_agent.hpp"
#include "bondline/sim/simulated_vehicle.hpp"

namespace bondline::runner {

class TelemetryWriter {
 public:
  // `gravity`: the world's; the true pressing force takes off the weight of
  // the rod and of the sensor on it at each line.
  TelemetryWriter(const std::string& path, const VehicleParameters& vehicle, double gravity);
  ~TelemetryWriter();
  TelemetryWriter(const TelemetryWriter&) = delete;
  TelemetryWriter& operator=(const TelemetryWriter&) = delete;
  // `phase`: what the vehicle is doing, as the telemetry's phase column shows it.
  void write(double time_s, const std::string& phase, const skills::SkillAgent& agent, const sim::VehicleTruth& truth);
  bool ok() const { return file_ != nullptr; }

 private:
  std::FILE* file_ = nullptr;
  bool has_arm_;
  bool has_sprayer_;
  std::optional<ArmParameters> arm_;
  double gravity_;
};

}  // namespace bondline::runner
