#pragma once
// Private to core: the `missions` and `sites` sections of a scenario.
#include <vector>

#include "bondline/core/mission_setup.hpp"
#include "bondline/core/parameter_reader.hpp"
#include "bondline/core/scenario_parameters.hpp"

namespace bondline::loaders {

std::vector<MissionSetup> readMissions(ParameterReader& root, const std::vector<VehicleSetup>& vehicles);
// The `sites` list, checked against the bridge elements of the world.
std::vector<SiteSetup> readSites(ParameterReader& root, const std::vector<BridgeElement>& bridge);

}  // namespace bondline::loaders
