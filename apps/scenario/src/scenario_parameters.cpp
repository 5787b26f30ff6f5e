#include "bondline/scenario/scenario_parameters.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "bondline/core/units.hpp"
#include "bondline/agents/control/controller_parameters.hpp"
#include "bondline/agents/skills/skill_parameters.hpp"
#include "bondline/core/parameter_loaders.hpp"
#include "scenario_missions_loader.hpp"

namespace bondline {
namespace {

using namespace loaders;

RouteParameters readRoute(ParameterReader reader, const VehicleParameters& vehicle, const std::string& vehicle_path) {
  RouteParameters d;
  RouteParameters route;
  route.takeoff_altitude = reader.number("takeoff_altitude", between("m", d.takeoff_altitude, 0.3, 100.0, "climb to this height above the start"));
  route.cruise_speed = reader.number("cruise_speed", between("m/s", d.cruise_speed, 0.05, 10.0, "speed along segments"));
  // How the skills fly is the vehicle's, whatever it is asked to do.
  for (const char* key : {"cruise_acceleration", "vertical_speed", "settle_radius"}) {
    reader.moved(key, vehicle_path + ".skills.flight." + key);
  }
  route.land = reader.boolean("land", true, "land at the end of the route");
  for (ParameterReader& waypoint_reader : reader.list("waypoints", false, "points to visit in order")) {
    RouteWaypoint waypoint;
    waypoint.position = waypoint_reader.vector3("position", NumberRule{"m", {}, {}, {}, {}, {}, "world position"}, std::nullopt);
    waypoint.yaw = degreesToRadians(waypoint_reader.number("yaw_deg", between("deg", 0.0, -360.0, 360.0, "heading at the waypoint")));
    waypoint.hold_s = waypoint_reader.number("hold_s", nonNegative("s", 0.0, "hover time at the waypoint"));
    waypoint.speed = waypoint_reader.number(
        "speed", NumberRule{"m/s", 0.0, {}, 0.0, 10.0, {}, "speed on the segment to the waypoint; 0 = cruise_speed"});
    if (waypoint.speed > 0.0 && waypoint.speed < 0.05) waypoint_reader.fail("speed", "must be 0 or at least 0.05 m/s");
    waypoint.spray_on = waypoint_reader.boolean("spray_on", false, "sprayer: spray while holding at the waypoint (hold_s)");
    waypoint.camera_on = waypoint_reader.boolean(
        "camera_on", false, "stream the RGB-D camera on the segment to the waypoint and while holding there");
    if (waypoint.position.z() < 0.3) waypoint_reader.fail("position", "must be at least 0.3 m above the ground");
    if (waypoint.spray_on && !vehicle.sprayer) waypoint_reader.fail("spray_on", "only a sprayer can spray");
    if (waypoint.spray_on && !(waypoint.hold_s > 0.0)) {
      waypoint_reader.fail("spray_on", "sprays for hold_s: give the waypoint a hold_s > 0");
    }
    if (waypoint.camera_on && !vehicle.camera) waypoint_reader.fail("camera_on", "the vehicle has no camera");
    route.waypoints.push_back(waypoint);
  }
  return route;
}

ContactTaskParameters readContact(ParameterReader reader, const std::string& vehicle_path,
                                  const ContactSkillParameters& skills) {
  ContactTaskParameters d;
  ContactTaskParameters c;
  c.target = reader.vector3("target", NumberRule{"m", {}, {}, {}, {}, {}, "point on the surface, world"}, std::nullopt);
  const Vector3 normal = reader.vector3("normal", NumberRule{"", {}, {}, -1e3, 1e3, {}, "outward surface normal (towards the vehicle)"}, std::nullopt);
  if (normal.norm() < 1e-6) {
    if (reader.has("normal")) reader.fail("normal", "must not be the zero vector");
  } else {
    c.normal = normal.normalized();
  }
  c.force_n = reader.number("force_n", between("N", d.force_n, 0.1, 50.0, "force pressed along the inward normal"));
  c.hold_s = reader.number("hold_s", between("s", d.hold_s, 1.0, 3600.0, "time the force is held once contact has settled"));
  // How the contact skills press is the vehicle's, for a scripted task and a mission alike.
  for (const char* key : {"beta", "standoff_m", "approach_speed", "contact_threshold_n", "force_ramp_s", "settle_s",
                          "retract_m"}) {
    reader.moved(key, vehicle_path + ".skills.contact." + key);
  }
  if (skills.contact_threshold_n >= c.force_n) {
    reader.fail("force_n", "must be above skills.contact.contact_threshold_n (" +
                               std::to_string(skills.contact_threshold_n) + " N)");
  }
  return c;
}

}  // namespace

namespace {

// The orchestrator's policy (behaviors/mission_policy.hpp), every figure a key
// with its unit and default; the cross-field rules are the policy's own.
behaviors::MissionPolicy readMissionPolicy(ParameterReader reader) {
  using loaders::nonNegative;
  using loaders::positive;
  const behaviors::MissionPolicy d;
  behaviors::MissionPolicy p;
  struct Figure {
    const char* key;
    double behaviors::MissionPolicy::*member;
    const char* unit;
    bool zero_allowed;
    const char* meaning;
  };
  static constexpr Figure kFigures[] = {
      {"preflight_timeout_s", &behaviors::MissionPolicy::preflight_timeout_s, "s", false, "preflight check deadline"},
      {"state_freshness_s", &behaviors::MissionPolicy::state_freshness_s, "s", false, "oldest state a healthy vehicle may have"},
      {"battery_margin", &behaviors::MissionPolicy::battery_margin, "", true, "flight time kept beyond the estimate, fraction"},
      {"cruise_speed_mps", &behaviors::MissionPolicy::cruise_speed_mps, "m/s", false, "speed the time estimates assume"},
      {"take_off_estimate_s", &behaviors::MissionPolicy::take_off_estimate_s, "s", true, "estimate of a take-off"},
      {"land_estimate_s", &behaviors::MissionPolicy::land_estimate_s, "s", true, "estimate of a landing"},
      {"search_estimate_s", &behaviors::MissionPolicy::search_estimate_s, "s", true, "estimate of the blob search"},
      {"approach_estimate_s", &behaviors::MissionPolicy::approach_estimate_s, "s", true, "estimate of the approach"},
      {"contact_estimate_s", &behaviors::MissionPolicy::contact_estimate_s, "s", true, "estimate of the contact"},
      {"detach_estimate_s", &behaviors::MissionPolicy::detach_estimate_s, "s", true, "estimate of the detach"},
      {"spray_standoff_m", &behaviors::MissionPolicy::spray_standoff_m, "m", false, "sprayer distance from the face"},
      {"detect_standoff_m", &behaviors::MissionPolicy::detect_standoff_m, "m", false, "camera distance while searching"},
      {"clear_distance_m", &behaviors::MissionPolicy::clear_distance_m, "m", true, "how far the sprayer backs off when done"},
      {"return_altitude_m", &behaviors::MissionPolicy::return_altitude_m, "m", true, "home hover height above the take-off spot"},
      {"min_altitude_m", &behaviors::MissionPolicy::min_altitude_m, "m", true, "lowest height above the ground the sprayer's clear point may have"},
      {"search_timeout_s", &behaviors::MissionPolicy::search_timeout_s, "s", false, "blob search deadline"},
      {"lock_timeout_s", &behaviors::MissionPolicy::lock_timeout_s, "s", false, "deadline for the detection to lock"},
      {"lock_tolerance_m", &behaviors::MissionPolicy::lock_tolerance_m, "m", false, "how close the lock's detections must agree"},
      {"max_blob_offset_m", &behaviors::MissionPolicy::max_blob_offset_m, "m", false, "farthest a locked blob may lie from the target"},
      {"max_blob_normal_error_rad", &behaviors::MissionPolicy::max_blob_normal_error_rad, "rad", false, "largest angle between the blob's and the site's normal"},
      {"take_off_timeout_s", &behaviors::MissionPolicy::take_off_timeout_s, "s", false, "take-off skill deadline"},
      {"transit_timeout_s", &behaviors::MissionPolicy::transit_timeout_s, "s", false, "transit skill deadline"},
      {"spray_timeout_margin_s", &behaviors::MissionPolicy::spray_timeout_margin_s, "s", true, "spray deadline beyond the spray duration"},
      {"approach_timeout_s", &behaviors::MissionPolicy::approach_timeout_s, "s", false, "approach skill deadline"},
      {"contact_timeout_s", &behaviors::MissionPolicy::contact_timeout_s, "s", false, "contact skill deadline"},
      {"detach_timeout_s", &behaviors::MissionPolicy::detach_timeout_s, "s", false, "detach skill deadline"},
      {"cure_margin_s", &behaviors::MissionPolicy::cure_margin_s, "s", true, "cure deadline beyond cure_s and the time out of contact"},
      {"contact_debounce_s", &behaviors::MissionPolicy::contact_debounce_s, "s", false, "time out of contact in the hold that counts as lost"},
      {"max_out_of_contact_s", &behaviors::MissionPolicy::max_out_of_contact_s, "s", false, "total time out of contact the cure forgives"},
  };
  for (const Figure& figure : kFigures) {
    p.*figure.member = reader.number(figure.key, figure.zero_allowed ? nonNegative(figure.unit, d.*figure.member, figure.meaning)
                                                                    : positive(figure.unit, d.*figure.member, figure.meaning));
  }
  p.lock_detections = reader.integer("lock_detections", NumberRule{"", static_cast<double>(d.lock_detections), {}, 1.0, 100.0, {}, "detections that must agree for the lock"});
  p.max_recoveries = reader.integer("max_recoveries", NumberRule{"", static_cast<double>(d.max_recoveries), {}, 0.0, 100.0, {}, "re-presses the cure may try after contact is lost"});
  p.contact_retries = reader.integer("contact_retries", NumberRule{"", static_cast<double>(d.contact_retries), {}, 0.0, 10.0, {}, "times a failed approach or contact backs off, re-detects and tries again"});
  for (const FieldIssue& issue : behaviors::validateMissionPolicy(p)) reader.fail(issue.field, issue.reason);
  return p;
}

}  // namespace

ScenarioParameters loadScenarioText(std::string_view yaml_text, std::string_view source_name, SchemaRecorder* schema) {
  ConfigErrors errors;
  ScenarioParameters scenario;
  const auto document = parseYaml(yaml_text, source_name, errors);
  if (!document) throw ConfigError(errors);
  {
    ParameterReader root(*document, "", "", errors, schema);
    {
      ParameterReader header = root.section("scenario", true, "name, seed and limits of the run");
      scenario.name = header.text("name", std::nullopt, {}, "scenario name, used in reports");
      const double seed = header.number("seed", NumberRule{"", 1.0, {}, 0.0, 9007199254740991.0, {}, "seed of every random stream"});
      scenario.seed = static_cast<std::uint64_t>(seed);
      scenario.max_duration_s = header.number("max_duration_s", positive("s", scenario.max_duration_s, "simulation time limit"));
      scenario.beta_sweep = header.numberList("beta_sweep", between("", 0.0, 0.0, 1.0, "one run per beta for every contact task"), 1, std::vector<double>{});
      scenario.stiffness_sweep = header.numberList(
          "stiffness_sweep", positive("N/m", 0.0, "one run per stiffness of every bridge element (the controller is not told)"), 1,
          std::vector<double>{});
      if (!scenario.beta_sweep.empty() && !scenario.stiffness_sweep.empty()) {
        errors.add("scenario.stiffness_sweep", "cannot be combined with beta_sweep: one swept parameter per scenario");
      }
      scenario.telemetry_rate_hz = header.number("telemetry_rate_hz", between("Hz", scenario.telemetry_rate_hz, 1.0, 1000.0, "telemetry CSV rate"));
    }
    scenario.world = readWorld(root.section("world", false, "the static world"));
    scenario.sensors = readSensorCatalog(root);
    auto vehicles = root.entries("vehicles", true, "id", "the vehicles, keyed by id");
    if (vehicles.empty() && document->IsMap() && (*document)["vehicles"]) {
      errors.add("vehicles", "must name at least one vehicle");
    }
    for (auto& [id, vehicle_reader] : vehicles) {
      VehicleSetup setup;
      setup.vehicle = readVehicle(vehicle_reader, id, scenario.sensors);
      setup.controller = readController(vehicle_reader.section("control", false, "on-board control stack"));
      setup.skills = readSkills(vehicle_reader.section("skills", false, "how the agent carries out skills"));
      {
        ParameterReader start = vehicle_reader.section("start", false, "where the vehicle stands at t = 0");
        setup.start_position = start.vector3("position", NumberRule{"m", {}, {}, {}, {}, {}, "feet position, world"}, Vector3::Zero());
        setup.start_yaw = degreesToRadians(start.number("yaw_deg", between("deg", 0.0, -360.0, 360.0, "initial heading")));
        setup.start_delay_s = start.number("delay_s", nonNegative("s", 0.0, "wait before take-off"));
      }
      const std::string vehicle_path = "vehicles." + id;
      setup.route = readRoute(vehicle_reader.section("route", false, "flight plan"), setup.vehicle, vehicle_path);
      if (vehicle_reader.has("perception")) {
        ParameterReader perception = vehicle_reader.section("perception", false, "blob perception in the agent");
        setup.perception = readPerceptionParameters(perception);
        if (!setup.vehicle.camera) errors.add(vehicle_path + ".perception", "the vehicle has no camera");
      }
      if (vehicle_reader.has("contact")) {
        setup.contact = readContact(vehicle_reader.section("contact", false, "contact task (manipulator)"), vehicle_path,
                                    setup.skills.contact);
        if (setup.vehicle.type != VehicleType::manipulator) {
          errors.add("vehicles." + id + ".contact", "only a manipulator can make contact");
        }
        if (!setup.route.waypoints.empty()) {
          errors.add("vehicles." + id + ".route.waypoints", "a contact task replaces the waypoints; remove them");
        }
      }
      for (const VehicleSetup& other : scenario.vehicles) {
        if ((other.start_position - setup.start_position).head<2>().norm() < 1.0) {
          errors.add("vehicles." + id + ".start.position", "less than 1 m from vehicle '" + other.vehicle.id + "'");
        }
      }
      scenario.vehicles.push_back(std::move(setup));
    }
    scenario.missions = readMissions(root, scenario.vehicles, scenario.world, scenario.sensors);
    // A scripted run streams the camera only on camera_on waypoints; a
    // mission streams it in the search.
    for (const VehicleSetup& setup : scenario.vehicles) {
      const bool streams = std::any_of(setup.route.waypoints.begin(), setup.route.waypoints.end(),
                                       [](const RouteWaypoint& waypoint) { return waypoint.camera_on; });
      if (setup.perception && setup.vehicle.camera && !streams && scenario.missions.empty()) {
        errors.add("vehicles." + setup.vehicle.id + ".perception",
                   "no route waypoint has camera_on and no mission searches: the camera would never stream");
      }
    }
    scenario.sites = readSites(root, scenario.world.bridge);
    scenario.mission_policy = readMissionPolicy(root.section("mission_policy", false,
                                                             "what the orchestrator plans and supervises missions with"));
    // The missions judge their cure against the world's resin, as its bond does.
    scenario.mission_policy.resin = {scenario.world.bond.force_min_n, scenario.world.bond.force_max_n,
                                     scenario.world.bond.max_interruption_s, scenario.world.bond.required_overlap};
  }
  if (!errors.empty()) throw ConfigError(errors);
  return scenario;
}

const PerceptionParameters& VehicleSetup::perceptionParameters() const {
  static const PerceptionParameters defaults;
  return perception ? *perception : defaults;
}

ScenarioParameters loadScenarioFile(const std::string& path) {
  std::ifstream file(path);
  if (!file) {
    ConfigErrors errors;
    errors.add(path, "cannot open the file");
    throw ConfigError(errors);
  }
  std::stringstream buffer;
  buffer << file.rdbuf();
  return loadScenarioText(buffer.str(), path);
}

std::vector<SchemaEntry> scenarioSchema() {
  // The minimal valid document: every declaration is visited and recorded.
  static constexpr std::string_view kProbe = R"(scenario: {name: schema}
world: {bridge: [{name: element, center: [0, 0, 0], size: [1, 1, 1]}]}
vehicles:
  manipulator: {type: manipulator, perception: {}, route: {waypoints: [{position: [0, 0, 1], camera_on: true}]}}
  sprayer: {type: sprayer, start: {position: [5, 0, 0]}, route: {waypoints: [{position: [5, 0, 1], hold_s: 1, spray_on: true}]}}
  presser: {type: manipulator, start: {position: [10, 0, 0]}, contact: {target: [12, 0, 2], normal: [-1, 0, 0]}}
sites: [{name: face, point: [-0.5, 0, 0], normal: [-1, 0, 0]}]
sensors: {probe: {mass_kg: 0.1, size_m: [0.05, 0.05, 0.02]}}
)";
  SchemaRecorder recorder;
  loadScenarioText(kProbe, "schema", &recorder);
  return recorder.entries();
}

}  // namespace bondline
