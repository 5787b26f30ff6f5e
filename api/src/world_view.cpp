#include "bondline/api/world_view.hpp"

namespace bondline::api {
namespace {

using nlohmann::json;

json vectorJson(const Vector3& vector) { return json::array({vector.x(), vector.y(), vector.z()}); }

}  // namespace

json worldView(const WorldDescription& world) {
  json bridge = json::array();
  for (const BridgeElement& element : world.bridge) {
    const Quaternion& q = element.orientation;
    bridge.push_back({{"name", element.name},
                      {"center", vectorJson(element.center)},
                      {"size", vectorJson(element.size)},
                      {"orientation_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                      {"color", vectorJson(element.material.color)}});
  }
  json sites = json::array();
  for (const SiteSetup& site : world.sites) {
    sites.push_back({{"name", site.name},
                     {"point", vectorJson(site.point)},
                     {"normal", vectorJson(site.normal)},
                     {"description", site.description}});
  }
  json vehicles = json::array();
  for (const WorldVehicle& vehicle : world.vehicles) {
    vehicles.push_back({{"vehicle_id", vehicle.vehicle_id},
                        {"type", toString(vehicle.type)},
                        {"start_position", vectorJson(vehicle.start_position)}});
  }
  const BondParameters& bond = world.bond;
  return {{"bridge", std::move(bridge)},
          {"sites", std::move(sites)},
          {"bond",
           {{"force_min_n", bond.force_min_n},
            {"force_max_n", bond.force_max_n},
            {"cure_s", bond.cure_s},
            {"worklife_s", bond.worklife_s},
            {"required_overlap", bond.required_overlap},
            {"max_interruption_s", bond.max_interruption_s}}},
          {"vehicles", std::move(vehicles)}};
}

json sensorCatalogView(const SensorCatalog& catalog) {
  json sensors = json::array();
  for (const SensorPayload& sensor : catalog.sensors()) {
    sensors.push_back({{"name", sensor.name},
                       {"mass_kg", sensor.mass_kg},
                       {"size_m", vectorJson(sensor.size_m)},
                       {"centre_of_mass_m", vectorJson(sensor.centre_of_mass_m)},
                       {"contact_face", sensorFaceName(sensor.contact_face)},
                       {"contact_area_m2", sensor.faceArea()},
                       {"thickness_m", sensor.thickness()},
                       {"description", sensor.description}});
  }
  return {{"sensors", std::move(sensors)}};
}

}  // namespace bondline::api
