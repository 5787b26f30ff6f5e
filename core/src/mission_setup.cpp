#include "bondline/core/mission_setup.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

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

// Distance from `point` to the surface of a box (inside or out), and whether it is outside.
struct BoxDistance {
  double distance = 0.0;
  bool outside = false;
};

BoxDistance boxDistance(const BridgeElement& element, const Vector3& point) {
  const Vector3 local = element.orientation.conjugate() * (point - element.center);
  const Vector3 excess = local.cwiseAbs() - 0.5 * element.size;
  if ((excess.array() > 0.0).any()) return {excess.cwiseMax(0.0).norm(), true};
  return {-excess.maxCoeff(), false};
}

// A site must be where a mission can bond a sensor: on a face of the structure
// (within kSiteSurfaceTolerance), with the normal leading away from it.
constexpr double kSiteSurfaceTolerance = 0.02;  // m
constexpr double kSiteNormalProbe = 0.05;       // m along the normal that must be outside every element

void checkSiteOnSurface(ParameterReader& reader, const SiteSetup& site, const std::vector<BridgeElement>& bridge) {
  if (bridge.empty()) {
    reader.fail("point", "the world has no bridge element to put a site on");
    return;
  }
  const BridgeElement* nearest = nullptr;
  double nearest_distance = std::numeric_limits<double>::infinity();
  for (const BridgeElement& element : bridge) {
    const double distance = boxDistance(element, site.point).distance;
    if (distance < nearest_distance) {
      nearest_distance = distance;
      nearest = &element;
    }
  }
  if (nearest_distance > kSiteSurfaceTolerance) {
    char text[160];
    std::snprintf(text, sizeof text, "not on a bridge element's surface: %.3f m from the nearest, '%s' (tolerance %.2f m)",
                  nearest_distance, nearest->name.c_str(), kSiteSurfaceTolerance);
    reader.fail("point", text);
    return;
  }
  const Vector3 probe = site.point + kSiteNormalProbe * site.normal;
  for (const BridgeElement& element : bridge) {
    if (!boxDistance(element, probe).outside) {
      reader.fail("normal", "points into bridge element '" + element.name + "': it must point out of the surface");
      return;
    }
  }
}

}  // namespace

std::vector<SiteSetup> readSites(ParameterReader& root, const std::vector<BridgeElement>& bridge) {
  std::vector<SiteSetup> sites;
  for (ParameterReader& reader : root.list("sites", false, "named places a mission request may give instead of coordinates")) {
    SiteSetup site;
    site.name = reader.text("name", std::nullopt, {}, "unique site name used by POST /v1/missions (\"site\": name)");
    site.point = reader.vector3("point", NumberRule{"m", {}, {}, {}, {}, {}, "point on a bridge element's surface, world"}, std::nullopt);
    site.normal = reader.vector3("normal", NumberRule{"", {}, {}, -1.0, 1.0, {}, "outward surface normal, unit"}, std::nullopt);
    site.description = reader.text("description", std::string(), {}, "what the site is, shown to API clients");
    const std::size_t errors_before = reader.errors().issues().size();
    if (site.name.empty() || site.name.size() > 64) reader.fail("name", "must be 1 to 64 characters");
    for (const SiteSetup& other : sites) {
      if (other.name == site.name) reader.fail("name", "duplicate site name '" + site.name + "'");
    }
    const double norm = site.normal.norm();
    if (std::abs(norm - 1.0) > 1e-3) {
      char text[96];
      std::snprintf(text, sizeof text, "must be a unit vector, its length is %.6g", norm);
      reader.fail("normal", text);
    } else {
      site.normal /= norm;
    }
    if (reader.errors().issues().size() == errors_before) checkSiteOnSurface(reader, site, bridge);
    sites.push_back(std::move(site));
  }
  return sites;
}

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
