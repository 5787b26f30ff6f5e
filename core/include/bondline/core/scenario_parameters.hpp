#pragma once
// A scenario: the world, the vehicles in it, and what each one is asked to do.
// Loaded once from YAML and validated as a whole; nothing starts on an error.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bondline/core/config_error.hpp"
#include "bondline/core/controller_parameters.hpp"
#include "bondline/core/perception_parameters.hpp"
#include "bondline/core/vehicle_parameters.hpp"
#include "bondline/core/scheduled_mission.hpp"
#include "bondline/core/schema_entry.hpp"
#include "bondline/core/site_setup.hpp"
#include "bondline/core/skill_parameters.hpp"
#include "bondline/core/world_parameters.hpp"

namespace bondline {

class SchemaRecorder;

struct RouteWaypoint {
  Vector3 position = Vector3::Zero();  // m, world
  double yaw = 0.0;                    // rad
  double hold_s = 0.0;                 // s to hover once there
  double speed = 0.0;                  // m/s on the segment to it; 0 = the route's cruise speed
  bool spray_on = false;               // sprayer: the nozzle is open while holding here (hold_s)
  bool camera_on = false;              // the camera streams on the segment to it and while holding here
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

// A contact task for the manipulator (paper sections 4.2 and 7): fly to a
// standoff in front of `target`, align the tool with the surface normal at the
// optimal arm pose, approach until contact, hold `force_n` for `hold_s`, retract
// and land. Replaces the route's waypoints; the route's speeds still apply.
struct ContactTaskParameters {
  Vector3 target = Vector3::Zero();   // m, world: the point on the surface
  Vector3 normal = -Vector3::UnitX(); // outward surface normal (towards the vehicle), unit
  double force_n = 5.0;               // N pressed along -normal
  double hold_s = 120.0;              // s of force after contact
  double beta = 0.5;                  // share of the correction flown by the UAV (eqs. 3-4)
  double standoff_m = 0.5;            // m between the contact face and the surface before approach
  double approach_speed = 0.1;        // m/s along the normal
  double contact_threshold_n = 0.5;   // N along the normal that counts as contact
  double force_ramp_s = 0.5;          // s to raise the force reference after contact
  double settle_s = 3.0;              // s hovering at the standoff before approach
  double retract_m = 0.6;             // m backed off along the normal after the hold
};

struct VehicleSetup {
  VehicleParameters vehicle;
  ControllerParameters controller;
  SkillParameters skills;                    // when an orchestrator drives the vehicle
  Vector3 start_position = Vector3::Zero();  // m, world; feet on the ground when z = 0
  double start_yaw = 0.0;                    // rad
  double start_delay_s = 0.0;                // s before take-off
  RouteParameters route;
  std::optional<ContactTaskParameters> contact;
  // Blob perception (paper section 6) in the agent, on the frames of the
  // route's camera_on waypoints. Needs a camera.
  std::optional<PerceptionParameters> perception;
};

struct ScenarioParameters {
  std::string name;
  std::uint64_t seed = 1;
  double max_duration_s = 600.0;     // s of simulation time before the run is declared failed
  double telemetry_rate_hz = 50.0;
  std::vector<double> beta_sweep;    // when set: one run per beta for every contact task
  std::vector<double> stiffness_sweep;  // N/m; when set: one run per stiffness of every bridge element
  WorldParameters world;
  std::vector<VehicleSetup> vehicles;
  std::vector<ScheduledMission> missions;  // when set: an orchestrator runs them over the bus
  std::vector<SiteSetup> sites;        // named places a mission request may give instead of coordinates
};

// Parses and validates; throws ConfigError listing every problem.
ScenarioParameters loadScenarioText(std::string_view yaml_text, std::string_view source_name,
                                    SchemaRecorder* schema = nullptr);
ScenarioParameters loadScenarioFile(const std::string& path);

// Declarations of every key with unit, default and range.
std::vector<SchemaEntry> scenarioSchema();

}  // namespace bondline
