#pragma once
// Private: core mission messages <-> the C types idlc generates from
// bus/idl/bondline_messages.idl. toWire validates and never truncates;
// fromWire rejects what core could not represent (unknown enums, non-finite
// numbers, an unterminated string).
#include <cstring>
#include <optional>
#include <string>

#include "bondline/core/mission_messages.hpp"
#include "bondline/core/truth_messages.hpp"
#include "bondline_messages.h"

namespace bondline::bus::detail {

// Empty when `message` can be sent; otherwise what is wrong with it.
std::optional<std::string> toWire(const SkillGoal& message, bondline_bus_SkillGoal& wire);
std::optional<std::string> toWire(const SkillStatus& message, bondline_bus_SkillStatus& wire);
std::optional<std::string> toWire(const VehicleStateMessage& message, bondline_bus_VehicleState& wire);
std::optional<std::string> toWire(const DetectionMessage& message, bondline_bus_Detection& wire);
std::optional<std::string> toWire(const SensorTruthMessage& message, bondline_bus_SensorTruth& wire);

std::optional<SkillGoal> fromWire(const bondline_bus_SkillGoal& wire);
std::optional<SkillStatus> fromWire(const bondline_bus_SkillStatus& wire);
std::optional<VehicleStateMessage> fromWire(const bondline_bus_VehicleState& wire);
std::optional<DetectionMessage> fromWire(const bondline_bus_Detection& wire);
std::optional<SensorTruthMessage> fromWire(const bondline_bus_SensorTruth& wire);

// The key of any wire sample (also of a sample that carries only an instance
// state, whose key fields Cyclone fills in).
template <typename Wire>
std::string vehicleIdOf(const Wire& wire) {
  return std::string(wire.vehicle_id, strnlen(wire.vehicle_id, sizeof(wire.vehicle_id)));
}

}  // namespace bondline::bus::detail
