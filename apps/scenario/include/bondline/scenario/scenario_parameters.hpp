#pragma once
// A scenario: the world, the vehicles in it, and what each one is asked to do.
// Loaded once from YAML and validated as a whole; nothing starts on an error.
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bondline/core/config_error.hpp"
#include "bondline/agents/control/controller_parameters.hpp"
#include "bondline/agents/perception/perception_parameters.hpp"
#include "bondline/core/vehicle_parameters.hpp"
#include "bondline/core/scheduled_mission.hpp"
#include "bondline/core/schema_entry.hpp"
#include "bondline/core/site_setup.hpp"
#include "bondline/agents/skills/skill_parameters.hpp"
#include "bondline/core/world_parameters.hpp"
#include "bondline/behaviors/mission_policy.hpp"
#include "bondline/core/arm_kinematics.hpp"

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

// A scripted flight: take off, visit the waypoints on straight segments, land.
// It runs as a sequence of skill goals (take_off, go_to, hover, land) on the
// agent; how the skills fly (accelerations, the landing speed, when a
// waypoint counts as reached) is the vehicle's `skills.flight`.
struct RouteParameters {
  double takeoff_altitude = 2.0;     // m above the start
  double cruise_speed = 1.5;         // m/s along segments (a waypoint may give its own)
  std::vector<RouteWaypoint> waypoints;
  bool land = true;
};

// A scripted contact task for the manipulator (paper sections 4.2 and 7): take
// off, approach a standoff in front of `target` on a planned trajectory with
// the arm at the optimal pose, make contact, hold `force_n` for `hold_s`, back
// off still holding the sensor, fly home and land. It runs as the skill goals
// the orchestrator's mission uses (approach, contact, hold, detach); how they
// press is the vehicle's `skills.contact` (beta, standoff, approach speed, ...).
struct ContactTaskParameters {
  Vector3 target = Vector3::Zero();   // m, world: the point on the surface
  Vector3 normal = -Vector3::UnitX(); // outward surface normal (towards the vehicle), unit
  double force_n = 5.0;               // N pressed along -normal
  double hold_s = 120.0;              // s the force is held once contact has settled
};

struct VehicleSetup {
  VehicleParameters vehicle;
  ControllerParameters controller;
  SkillParameters skills;
  Vector3 start_position = Vector3::Zero();  // m, world; feet on the ground when z = 0
  double start_yaw = 0.0;                    // rad
  double start_delay_s = 0.0;                // s before take-off
  RouteParameters route;
  std::optional<ContactTaskParameters> contact;
  // Blob perception (paper section 6) in the agent, on the frames its camera
  // streams; the section sets its parameters and, in a scripted run, asks for
  // the detection report. A vehicle with a camera always runs it (with the
  // defaults when the section is absent).
  std::optional<PerceptionParameters> perception;
  // The parameters the agent runs with: the section's, or the defaults.
  const PerceptionParameters& perceptionParameters() const;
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
  // The sensors a mission may mount: the embedded entries and the file's
  // `sensors:` (core/sensor_catalog.hpp).
  SensorCatalog sensors;
  std::vector<SiteSetup> sites;        // named places a mission request may give instead of coordinates
  // What the orchestrator plans and supervises every mission with (timeouts,
  // lock, standoffs, margins): `bondline run` and `bondline serve` use it.
  // Its `resin` is the world's (world.bond's force window and interruption).
  behaviors::MissionPolicy mission_policy;
};

// Parses and validates; throws ConfigError listing every problem.
ScenarioParameters loadScenarioText(std::string_view yaml_text, std::string_view source_name,
                                    SchemaRecorder* schema = nullptr);
ScenarioParameters loadScenarioFile(const std::string& path);

// What a mission asks of the world it runs in, beyond its own rules
// (validateMissionSpec): its target on a bridge face (within 2 cm) with its
// normal within 5 degrees of the face's, and its force, cure and worklife
// within the resin's (world.bond). Fields as in the mission's JSON form
// ("target", "normal", "force_n", "cure_s", "worklife_s"); empty when it fits.
std::vector<FieldIssue> missionWorldIssues(const MissionSpec& mission, const WorldParameters& world);
// The arm kinematics the reach check builds, kept across missions, one per
// manipulator and sensor: each caches its optimal poses per face angle, so a
// service that checks every submission computes q* once per face angle
// instead of once per request (~5 ms of CPU each, most of a durable POST's).
// Thread-safe. The arms must not change while it is in use.
class ReachKinematics {
 public:
  const ArmKinematics& forArm(const std::string& manipulator_id, const ArmParameters& arm);

 private:
  std::mutex mutex_;
  std::map<std::string, std::unique_ptr<ArmKinematics>> kinematics_;  // by "manipulator/sensor"
};

// The same, and the force against what the mission's manipulator can hold on
// that face in the world's wind (agents/contact/reachable_force.hpp): a force
// above it is refused on "force_n", naming the maximum and what binds.
// The manipulator carries the mission's sensor when `sensors` names it (its
// catalog mass), else the one it starts with. `kinematics`: kept across calls
// (null: built for this call).
std::vector<FieldIssue> missionWorldIssues(const MissionSpec& mission, const WorldParameters& world,
                                           const std::vector<VehicleSetup>& vehicles,
                                           const SensorCatalog* sensors = nullptr,
                                           ReachKinematics* kinematics = nullptr);
// The reach check alone, for one manipulator; empty when the force fits.
std::optional<FieldIssue> missionReachIssue(const MissionSpec& mission, const WorldParameters& world,
                                            const VehicleSetup& manipulator, const SensorCatalog* sensors = nullptr,
                                            ReachKinematics* kinematics = nullptr);

// Declarations of every key with unit, default and range.
std::vector<SchemaEntry> scenarioSchema();

}  // namespace bondline
