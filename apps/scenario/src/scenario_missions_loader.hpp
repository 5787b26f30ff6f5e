#pragma once
// The `missions` and `sites` sections of a scenario.
#include <vector>

#include "bondline/core/parameter_reader.hpp"
#include "bondline/scenario/scenario_parameters.hpp"
#include "bondline/core/scheduled_mission.hpp"

namespace bondline::loaders {

// The `missions` mapping, each entry read by the mission's own declaration
// (core/mission_spec.hpp) plus its `submit_at_s`, and its vehicles checked
// against the scenario's.
// Each mission is also checked against the world: its target on a face, its
// normal the face's, its force, cure and worklife within the resin's; its
// sensor must be in `sensors`.
// The scenario's vehicle with this id, or null.
const VehicleSetup* vehicleById(const std::vector<VehicleSetup>& vehicles, const std::string& id);

std::vector<ScheduledMission> readMissions(ParameterReader& root, const std::vector<VehicleSetup>& vehicles,
                                          const WorldParameters& world, const SensorCatalog& sensors);
// The `sites` list, checked against the bridge elements of the world.
std::vector<SiteSetup> readSites(ParameterReader& root, const std::vector<BridgeElement>& bridge);

}  // namespace bondline::loaders
