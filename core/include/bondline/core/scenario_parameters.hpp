#pragma once
// A scenario: the world, the vehicles in it, and what each one is asked to do.
// Loaded once from YAML and validated as a whole; nothing starts on an error.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "bondline/core/config_error.hpp"
#include "bondline/core/controller_parameters.hpp"
#include "bondline/core/vehicle_parameters.hpp"
#include "bondline/core/schema_entry.hpp"
#include "bondline/core/world_parameters.hpp"

namespace bondline {

class SchemaRecorder;

struct RouteWaypoint {
  Vector3 position = Vector3::Zero();  // m, world
  double yaw = 0.0;                    // rad
  double hold_s = 0.0;                 // s to hover once there
};

// A flight plan: take off, visit the waypoints on straight segments, land.
struct RouteParameters {
  double takeoff_altitude = 2.0;     // m above the start
  double cruise_speed = 1.5;         // m/s along segments
  double cruise_acceleration = 1.0;  // m/s^2
  double vertical_speed = 0.8;       // m/s for take-off and landing
  double settle_radius = 0.15;       // m: a waypoint counts as reached inside this
  std::vector<RouteWaypoint> waypoints;
  bool land = true;
};

struct VehicleSetup {
  VehicleParameters vehicle;
  ControllerParameters controller;
  Vector3 start_position = Vector3::Zero();  // m, world; feet on the ground when z = 0
  double start_yaw = 0.0;                    // rad
  double start_delay_s = 0.0;                // s before take-off
  RouteParameters route;
};

struct ScenarioParameters {
  std::string name;
  std::uint64_t seed = 1;
  double max_duration_s = 600.0;     // s of simulation time before the run is declared failed
  double telemetry_rate_hz = 50.0;
  WorldParameters world;
  std::vector<VehicleSetup> vehicles;
};

// Parses and validates; throws ConfigError listing every problem.
ScenarioParameters loadScenarioText(std::string_view yaml_text, std::string_view source_name,
                                    SchemaRecorder* schema = nullptr);
ScenarioParameters loadScenarioFile(const std::string& path);

// Declarations of every key with unit, default and range.
std::vector<SchemaEntry> scenarioSchema();

}  // namespace bondline
