#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "bondline/core/parameter_loaders.hpp"
#include "scenario_missions_loader.hpp"

namespace bondline::loaders {
namespace {

const VehicleSetup* vehicleById(const std::vector<VehicleSetup>& vehicles, const std::string& id) {
  for (const VehicleSetup& setup : vehicles) {
    if (setup.vehicle.id == id) return &setup;
  }
  return nullptr;
}

void checkRole(ParameterReader& reader, const std::string& field, const std::string& id, VehicleType type,
               const std::vector<VehicleSetup>& vehicles) {
  const VehicleSetup* setup = vehicleById(vehicles, id);
  if (!setup) {
    reader.errors().add(field, "no vehicle '" + id + "' in this scenario");
  } else if (setup->vehicle.type != type) {
    reader.errors().add(field, "vehicle '" + id + "' is a " + toString(setup->vehicle.type) + ", not a " + toString(type));
  }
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

std::vector<ScheduledMission> readMissions(ParameterReader& root, const std::vector<VehicleSetup>& vehicles) {
  constexpr const char* kSubmitAt = "submit_at_s";
  std::vector<ScheduledMission> missions;
  const FieldValue section =
      root.fieldValue("missions", "mapping of id", "sensor-mount missions the orchestrator runs, keyed by id");
  // The schedule's own key, then the mission's declaration, as the schema lists them.
  root.declareEntry({"missions.<id>." + std::string(kSubmitAt), "number", "s", "0", ">= 0",
                     "simulation time the mission is submitted"});
  for (SchemaEntry& entry : missionSchema("missions.<id>")) root.declareEntry(std::move(entry));
  if (section.isNull()) return missions;
  if (section.kind() != FieldValue::Kind::mapping) {
    root.fail("missions", std::string("expected a mapping of id to settings, got ") + describeKind(section));
    return missions;
  }
  for (std::size_t i = 0; i < section.keys().size(); ++i) {
    const std::string& id = section.keys()[i];
    const FieldValue& entry = section.items()[i];
    const std::string path = "missions." + id;
    if (entry.kind() != FieldValue::Kind::mapping) {
      root.errors().add(path, std::string("expected a mapping, got ") + describeKind(entry));
      continue;
    }
    std::vector<FieldIssue> issues;
    FieldReader reader(entry, path, issues);
    ScheduledMission scheduled;
    if (const auto submit_at = reader.number(kSubmitAt, false)) {
      if (std::isfinite(*submit_at) && *submit_at >= 0.0) {
        scheduled.submit_at_s = *submit_at;
      } else {
        std::ostringstream text;
        text << "must be >= 0, got " << *submit_at;
        reader.fail(kSubmitAt, text.str());
      }
    }
    MissionReadOptions options;
    options.id = MissionReadOptions::Id::given;
    options.given_id = id;
    scheduled.mission = readMission(reader, options).spec;
    root.errors().add(issues);
    if (!reader.failed("sprayer")) {
      checkRole(root, path + ".sprayer", scheduled.mission.sprayer_id, VehicleType::sprayer, vehicles);
    }
    if (!reader.failed("manipulator")) {
      checkRole(root, path + ".manipulator", scheduled.mission.manipulator_id, VehicleType::manipulator, vehicles);
    }
    missions.push_back(std::move(scheduled));
  }
  return missions;
}

}  // namespace bondline::loaders
