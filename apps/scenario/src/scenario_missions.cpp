#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "bondline/agents/contact/reachable_force.hpp"
#include "bondline/core/parameter_loaders.hpp"
#include "bondline/core/text_rules.hpp"
#include "scenario_missions_loader.hpp"

namespace bondline::loaders {

const VehicleSetup* vehicleById(const std::vector<VehicleSetup>& vehicles, const std::string& id) {
  for (const VehicleSetup& setup : vehicles) {
    if (setup.vehicle.id == id) return &setup;
  }
  return nullptr;
}

namespace {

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

// The face of a box nearest `point`: its distance and outward normal.
struct FaceDistance {
  double distance = std::numeric_limits<double>::infinity();
  Vector3 normal = Vector3::UnitX();
};

FaceDistance nearestBoxFace(const BridgeElement& element, const Vector3& point) {
  const Vector3 local = element.orientation.conjugate() * (point - element.center);
  const Vector3 half = 0.5 * element.size;
  FaceDistance nearest;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double side : {-1.0, 1.0}) {
      Vector3 offset;
      for (int other = 0; other < 3; ++other) {
        offset[other] = other == axis ? local[other] - side * half[other]
                                      : std::max(0.0, std::abs(local[other]) - half[other]);
      }
      // stableNorm: a point 1e308 m away is far, not infinitely (its square overflows).
      if (const double distance = offset.stableNorm(); distance <= nearest.distance) {
        nearest.distance = distance;
        nearest.normal = element.orientation * (side * Vector3::Unit(axis));
      }
    }
  }
  return nearest;
}

// A site, or a mission's target, must be where a sensor can be bonded: on a
// face of the structure (within kSiteSurfaceTolerance), with the normal
// leading away from it and within kSiteNormalTolerance of the face's own (the
// approach is flown along the given normal; 5 degrees off, the sensor lands
// tilted by as much and the pressing force slides along the face).
constexpr double kSiteSurfaceTolerance = 0.02;  // m
constexpr double kSiteNormalTolerance = 5.0 * 3.14159265358979323846 / 180.0;  // rad
constexpr double kSiteNormalProbe = 0.05;       // m along the normal that must be outside every element

std::vector<FieldIssue> surfaceIssues(const std::string& point_field, const std::string& normal_field,
                                      const Vector3& point, const Vector3& normal,
                                      const std::vector<BridgeElement>& bridge) {
  if (bridge.empty()) return {{point_field, "the world has no bridge element to put a sensor on"}};
  const BridgeElement* nearest = &bridge.front();
  FaceDistance nearest_face;
  for (const BridgeElement& element : bridge) {
    const FaceDistance face = nearestBoxFace(element, point);
    if (face.distance <= nearest_face.distance) {
      nearest_face = face;
      nearest = &element;
    }
  }
  if (nearest_face.distance > kSiteSurfaceTolerance) {
    char text[200];
    char distance[32];
    std::snprintf(distance, sizeof distance, nearest_face.distance < 1e6 ? "%.3f" : "%.3g", nearest_face.distance);
    std::snprintf(text, sizeof text, "not on a bridge element's surface: %s m from the nearest, '%s' (tolerance %.2f m)",
                  distance, nearest->name.c_str(), kSiteSurfaceTolerance);
    return {{point_field, text}};
  }
  const Vector3 probe = point + kSiteNormalProbe * normal;
  for (const BridgeElement& element : bridge) {
    if (!boxDistance(element, probe).outside) {
      return {{normal_field, "points into bridge element '" + element.name + "': it must point out of the surface"}};
    }
  }
  const double off_face = std::acos(std::clamp(normal.normalized().dot(nearest_face.normal), -1.0, 1.0));
  if (off_face > kSiteNormalTolerance) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "%.1f deg off the normal of the face it is on (%.3f, %.3f, %.3f, of '%s'); at most %.0f deg",
                  off_face * 180.0 / 3.14159265358979323846, nearest_face.normal.x(), nearest_face.normal.y(),
                  nearest_face.normal.z(), nearest->name.c_str(), kSiteNormalTolerance * 180.0 / 3.14159265358979323846);
    return {{normal_field, text}};
  }
  return {};
}

// What the mission asks of the resin against what the resin is: a force
// outside the window it cures under, a cure shorter than it needs or a
// worklife longer than it has would end in a mission that cannot bond.
std::vector<FieldIssue> resinIssues(const MissionSpec& mission, const BondParameters& resin) {
  std::vector<FieldIssue> issues;
  char text[160];
  if ((mission.force_n < resin.force_min_n || mission.force_n > resin.force_max_n)) {
    std::snprintf(text, sizeof text, "%g N is outside the resin's curing window [%g, %g] N (world.bond)",
                  mission.force_n, resin.force_min_n, resin.force_max_n);
    issues.push_back({"force_n", text});
  }
  if (mission.cure_s < resin.cure_s) {
    std::snprintf(text, sizeof text, "%g s is shorter than the resin needs under force, %g s (world.bond.cure_s)",
                  mission.cure_s, resin.cure_s);
    issues.push_back({"cure_s", text});
  }
  if (mission.worklife_s > resin.worklife_s) {
    std::snprintf(text, sizeof text, "%g s is longer than the resin's worklife, %g s (world.bond.worklife_s)",
                  mission.worklife_s, resin.worklife_s);
    issues.push_back({"worklife_s", text});
  }
  return issues;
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
    if (const auto problem = labelProblem(site.name, 64)) reader.fail("name", *problem);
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
    if (reader.errors().issues().size() == errors_before) {
      for (const FieldIssue& issue : surfaceIssues("point", "normal", site.point, site.normal, bridge)) {
        reader.fail(issue.field, issue.reason);
      }
    }
    sites.push_back(std::move(site));
  }
  return sites;
}

std::vector<ScheduledMission> readMissions(ParameterReader& root, const std::vector<VehicleSetup>& vehicles,
                                          const WorldParameters& world, const SensorCatalog& sensors) {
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
    options.sensors = &sensors;
    const MissionReading reading = readMission(reader, options);
    scheduled.mission = reading.spec;
    if (reading.issues.empty()) {
      for (FieldIssue& issue : bondline::missionWorldIssues(scheduled.mission, world, vehicles, &sensors)) {
        reader.fail(issue.field, std::move(issue.reason));
      }
    }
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

namespace bondline {

std::vector<FieldIssue> missionWorldIssues(const MissionSpec& mission, const WorldParameters& world) {
  std::vector<FieldIssue> issues = loaders::surfaceIssues("target", "normal", mission.target, mission.normal, world.bridge);
  for (FieldIssue& issue : loaders::resinIssues(mission, world.bond)) issues.push_back(std::move(issue));
  return issues;
}

const ArmKinematics& ReachKinematics::forArm(const std::string& manipulator_id, const ArmParameters& arm) {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::unique_ptr<ArmKinematics>& kept = kinematics_[manipulator_id + "/" + arm.sensor.name];
  if (!kept) kept = std::make_unique<ArmKinematics>(arm);
  return *kept;
}

std::optional<FieldIssue> missionReachIssue(const MissionSpec& mission, const WorldParameters& world,
                                            const VehicleSetup& manipulator, const SensorCatalog* sensors,
                                            ReachKinematics* kinematics) {
  if (!manipulator.vehicle.arm || !(mission.normal.norm() > 0.0)) return std::nullopt;
  // The outward normal's angle below the horizontal.
  const double face_angle = std::asin(std::clamp(-mission.normal.normalized().z(), -1.0, 1.0));
  // What it presses with is the mission's sensor on the rod.
  VehicleParameters vehicle = manipulator.vehicle;
  if (const SensorPayload* sensor = sensors ? sensors->find(mission.sensor_type) : nullptr) vehicle.arm->sensor = *sensor;
  const contact::ReachableForce reach =
      kinematics ? contact::reachablePressingForce(vehicle, kinematics->forArm(vehicle.id, *vehicle.arm),
                                                   manipulator.controller, world.gravity, face_angle, world.wind)
                 : contact::reachablePressingForce(vehicle, manipulator.controller, world.gravity, face_angle,
                                                   world.wind);
  if (mission.force_n <= reach.max_force_n) return std::nullopt;
  char text[320];
  std::snprintf(text, sizeof text,
                "%.1f N is more than manipulator '%s' can hold on this face: at most %.1f N (limited by %s; face "
                "normal %.0f deg below the horizontal, wind %.1f m/s with %.1f m/s gusts)",
                mission.force_n, manipulator.vehicle.id.c_str(), reach.max_force_n, reach.limit.c_str(),
                std::abs(face_angle) < 1e-9 ? 0.0 : face_angle * 180.0 / M_PI, world.wind.steady.head<2>().norm(),
                world.wind.gust_standard_deviation);
  return FieldIssue{"force_n", text};
}

std::vector<FieldIssue> missionWorldIssues(const MissionSpec& mission, const WorldParameters& world,
                                           const std::vector<VehicleSetup>& vehicles, const SensorCatalog* sensors,
                                           ReachKinematics* kinematics) {
  std::vector<FieldIssue> issues = missionWorldIssues(mission, world);
  const bool force_refused = std::any_of(issues.begin(), issues.end(),
                                         [](const FieldIssue& issue) { return issue.field == "force_n"; });
  if (!force_refused) {
    if (const VehicleSetup* manipulator = loaders::vehicleById(vehicles, mission.manipulator_id)) {
      if (std::optional<FieldIssue> issue = missionReachIssue(mission, world, *manipulator, sensors, kinematics)) {
        issues.push_back(std::move(*issue));
      }
    }
  }
  return issues;
}

}  // namespace bondline
