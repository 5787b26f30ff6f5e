#pragma once
// Buffered CSV telemetry of one vehicle, whatever drives it: pose against
// the setpoint, attitude, speed, thrust, rotors, battery; with an arm the
// joints and the wrist sensor; a manipulator's contact columns (force
// reference, the agent's filtered force, the true pressing force, kappa,
// contact); a sprayer's nozzle.
#include <array>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "bondline/agents/skills/skill_agent.hpp"
#include "bondline/sim/simulated_vehicle.hpp"

namespace bondline::runner {

// The text a floating-point column was given in the previous row, for the
// double with these bits in this format: the same bits format to the same
// text, and about a third of the columns repeat from row to row (zero
// forces, held setpoints, a full battery), where formatting was most of a
// row's cost.
struct FormattedField {
  std::uint64_t bits = 0;
  int precision = -1;  // -1: nothing kept
  bool general = false;
  std::uint8_t length = 0;
  std::array<char, 30> text{};
};

class TelemetryWriter {
 public:
  TelemetryWriter(const std::string& path, const VehicleParameters& vehicle, double tool_weight_n);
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
  double tool_weight_n_;
  std::vector<FormattedField> previous_row_;  // one per floating-point column, in order
};

}  // namespace bondline::runner
