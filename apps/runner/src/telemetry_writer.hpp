#pragma once
// Buffered CSV telemetry of one vehicle.
#include <cstdio>
#include <string>

#include "bondline/agents/vehicle_agent.hpp"
#include "bondline/sim/simulated_vehicle.hpp"

namespace bondline::runner {

class TelemetryWriter {
 public:
  TelemetryWriter(const std::string& path, bool has_arm, bool has_contact, std::size_t rotor_count, double tool_weight_n);
  ~TelemetryWriter();
  TelemetryWriter(const TelemetryWriter&) = delete;
  TelemetryWriter& operator=(const TelemetryWriter&) = delete;
  void write(double time_s, const VehicleAgent& agent, const sim::VehicleTruth& truth);
  bool ok() const { return file_ != nullptr; }

 private:
  std::FILE* file_ = nullptr;
  bool has_arm_;
  bool has_contact_;
  double tool_weight_n_;
};

}  // namespace bondline::runner
