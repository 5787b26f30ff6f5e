#pragma once
// GET /v1/world: what a client needs to draw the scene a service flies in
// (the dashboard's top and side views, its force window): the bridge's
// elements, the named sites, the resin's bond window and the vehicles with
// where they start. Static for the life of a service; live positions are in
// GET /v1/fleet.
//
// {"bridge": [{"name", "center", "size", "orientation_wxyz", "color"}],
//  "sites": [{"name", "point", "normal", "description"}],
//  "bond": {"force_min_n", "force_max_n", "cure_s", "worklife_s", "required_overlap", "max_interruption_s"},
//  "vehicles": [{"vehicle_id", "type", "start_position"}]}
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bondline/core/site_setup.hpp"
#include "bondline/core/vehicle_parameters.hpp"
#include "bondline/core/sensor_catalog.hpp"
#include "bondline/core/world_parameters.hpp"

namespace bondline::api {

struct WorldVehicle {
  std::string vehicle_id;
  VehicleType type = VehicleType::manipulator;
  Vector3 start_position = Vector3::Zero();  // m, world
};

struct WorldDescription {
  std::vector<BridgeElement> bridge;
  BondParameters bond;
  std::vector<SiteSetup> sites;
  std::vector<WorldVehicle> vehicles;
};

nlohmann::json worldView(const WorldDescription& world);

// GET /v1/sensors: {"sensors": [{"name", "mass_kg", "size_m", "centre_of_mass_m",
// "contact_face", "contact_area_m2", "thickness_m", "description"}, ...]}, in
// the catalog's order (the embedded entries first).
nlohmann::json sensorCatalogView(const SensorCatalog& catalog);

}  // namespace bondline::api
