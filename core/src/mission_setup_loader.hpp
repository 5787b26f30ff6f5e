#pragma once
// Private to core: the `missions` section of a scenario.
#include <vector>

#include "bondline/core/mission_setup.hpp"
#include "bondline/core/parameter_reader.hpp"
#include "bondline/core/scenario_parameters.hpp"

namespace bondline::loaders {

std::vector<MissionSetup> readMissions(ParameterReader& root, const std::vector<VehicleSetup>& vehicles);

}  // namespace bondline::loaders
