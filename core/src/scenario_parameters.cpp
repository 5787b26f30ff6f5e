#include "bondline/core/scenario_parameters.hpp"

#include <fstream>
#include <sstream>

#include "bondline/core/units.hpp"
#include "parameter_loaders.hpp"

namespace bondline {
namespace {

using namespace loaders;

RouteParameters readRoute(ParameterReader reader) {
  RouteParameters d;
  RouteParameters route;
  route.takeoff_altitude = reader.number("takeoff_altitude", between("m", d.takeoff_altitude, 0.3, 100.0, "climb to this height above the start"));
  route.cruise_speed = reader.number("cruise_speed", between("m/s", d.cruise_speed, 0.05, 10.0, "speed along segments"));
  route.cruise_acceleration = reader.number("cruise_acceleration", between("m/s^2", d.cruise_acceleration, 0.05, 5.0, "acceleration along segments"));
  route.vertical_speed = reader.number("vertical_speed", between("m/s", d.vertical_speed, 0.05, 3.0, "take-off and landing speed"));
  route.settle_radius = reader.number("settle_radius", positive("m", d.settle_radius, "a waypoint is reached inside this distance"));
  route.land = reader.boolean("land", true, "land at the end of the route");
  for (ParameterReader& waypoint_reader : reader.list("waypoints", false, "points to visit in order")) {
    RouteWaypoint waypoint;
    waypoint.position = waypoint_reader.vector3("position", NumberRule{"m", {}, {}, {}, {}, {}, "world position"}, std::nullopt);
    waypoint.yaw = degreesToRadians(waypoint_reader.number("yaw_deg", between("deg", 0.0, -360.0, 360.0, "heading at the waypoint")));
    waypoint.hold_s = waypoint_reader.number("hold_s", nonNegative("s", 0.0, "hover time at the waypoint"));
    if (waypoint.position.z() < 0.3) waypoint_reader.fail("position", "must be at least 0.3 m above the ground");
    route.waypoints.push_back(waypoint);
  }
  return route;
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
      scenario.telemetry_rate_hz = header.number("telemetry_rate_hz", between("Hz", scenario.telemetry_rate_hz, 1.0, 1000.0, "telemetry CSV rate"));
    }
    scenario.world = readWorld(root.section("world", false, "the static world"));
    auto vehicles = root.entries("vehicles", true, "id", "the vehicles, keyed by id");
    if (vehicles.empty() && document->IsMap() && (*document)["vehicles"]) {
      errors.add("vehicles", "must name at least one vehicle");
    }
    for (auto& [id, vehicle_reader] : vehicles) {
      VehicleSetup setup;
      setup.vehicle = readVehicle(vehicle_reader, id);
      setup.controller = readController(vehicle_reader.section("control", false, "on-board control stack"));
      {
        ParameterReader start = vehicle_reader.section("start", false, "where the vehicle stands at t = 0");
        setup.start_position = start.vector3("position", NumberRule{"m", {}, {}, {}, {}, {}, "feet position, world"}, Vector3::Zero());
        setup.start_yaw = degreesToRadians(start.number("yaw_deg", between("deg", 0.0, -360.0, 360.0, "initial heading")));
        setup.start_delay_s = start.number("delay_s", nonNegative("s", 0.0, "wait before take-off"));
      }
      setup.route = readRoute(vehicle_reader.section("route", false, "flight plan"));
      for (const VehicleSetup& other : scenario.vehicles) {
        if ((other.start_position - setup.start_position).head<2>().norm() < 1.0) {
          errors.add("vehicles." + id + ".start.position", "less than 1 m from vehicle '" + other.vehicle.id + "'");
        }
      }
      scenario.vehicles.push_back(std::move(setup));
    }
  }
  if (!errors.empty()) throw ConfigError(errors);
  return scenario;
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
  manipulator: {type: manipulator, route: {waypoints: [{position: [0, 0, 1]}]}}
  sprayer: {type: sprayer, start: {position: [5, 0, 0]}}
)";
  SchemaRecorder recorder;
  loadScenarioText(kProbe, "schema", &recorder);
  return recorder.entries();
}

}  // namespace bondline
