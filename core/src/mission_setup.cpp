#include "bondline/core/mission_setup.hpp"

#include "mission_setup_loader.hpp"
#include "parameter_loaders.hpp"

namespace bondline::loaders {
namespace {

const VehicleSetup* vehicleById(const std::vector<VehicleSetup>& vehicles, const std::string& id) {
  for (const VehicleSetup& setup : vehicles) {
    if (setup.vehicle.id == id) return &setup;
  }
  return nullptr;
}

void checkRole(ParameterReader& reader, std::string_view key, const std::string& id, VehicleType type,
               const std::vector<VehicleSetup>& vehicles) {
  const VehicleSetup* setup = vehicleById(vehicles, id);
  if (!setup) {
    reader.fail(key, "no vehicle '" + id + "' in this scenario");
  } else if (setup->vehicle.type != type) {
    reader.fail(key, "vehicle '" + id + "' is a " + toString(setup->vehicle.type) + ", not a " + toString(type));
  }
}

std::optional<double> optionalNumber(ParameterReader& reader, std::string_view key, std::string_view unit,
                                     std::string_view description) {
  if (!reader.has(key)) {
    reader.number(key, NumberRule{unit, 0.0, {}, 0.0, {}, {}, description});  // declares it for the schema
    return std::nullopt;
  }
  return reader.number(key, NumberRule{unit, 0.0, {}, 0.0, {}, {}, description});
}

}  // namespace

std::vector<MissionSetup> readMissions(ParameterReader& root, const std::vector<VehicleSetup>& vehicles) {
  std::vector<MissionSetup> missions;
  const MissionSetup d;
  for (auto& [id, reader] : root.entries("missions", false, "id", "sensor-mount missions the orchestrator runs, keyed by id")) {
    MissionSetup mission;
    mission.id = id;
    mission.target = reader.vector3("target", NumberRule{"m", {}, {}, {}, {}, {}, "point on the surface, world"}, std::nullopt);
    mission.normal = reader.vector3("normal", NumberRule{"", {}, {}, -1e3, 1e3, {}, "outward surface normal"}, std::nullopt);
    mission.force_n = reader.number("force_n", anyNumber("N", d.force_n, "pressing force during contact and cure (0.1..50)"));
    mission.cure_s = reader.number("cure_s", anyNumber("s", d.cure_s, "time the force is held (1..3600)"));
    mission.worklife_s = reader.number("worklife_s", anyNumber("s", d.worklife_s, "resin open time: contact must begin within it"));
    mission.sensor = reader.text("sensor", d.sensor, {}, "sensor type mounted");
    mission.spray_duration_s = reader.number("spray_duration_s", anyNumber("s", d.spray_duration_s, "time the nozzle sprays"));
    mission.sprayer = reader.text("sprayer", std::nullopt, {}, "id of the sprayer vehicle");
    mission.manipulator = reader.text("manipulator", std::nullopt, {}, "id of the manipulator vehicle");
    mission.submit_at_s = reader.number("submit_at_s", nonNegative("s", 0.0, "simulation time the mission is submitted"));
    mission.spray_standoff_m = optionalNumber(reader, "spray_standoff_m", "m", "nozzle distance from the surface (default: policy)");
    mission.detect_standoff_m = optionalNumber(reader, "detect_standoff_m", "m", "camera distance while searching (default: policy)");
    mission.approach_speed_mps = optionalNumber(reader, "approach_speed_mps", "m/s", "approach speed (default: the vehicle's)");
    if (!mission.sprayer.empty()) checkRole(reader, "sprayer", mission.sprayer, VehicleType::sprayer, vehicles);
    if (!mission.manipulator.empty()) checkRole(reader, "manipulator", mission.manipulator, VehicleType::manipulator, vehicles);
    missions.push_back(std::move(mission));
  }
  return missions;
}

}  // namespace bondline::loaders
