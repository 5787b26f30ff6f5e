#pragma once
// Private to sim/: the ODE side of the world and its vehicles.
#include <ode/ode.h>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "bondline/core/random.hpp"
#include "bondline/core/sensor_catalog.hpp"
#include "bondline/sim/battery_model.hpp"
#include "bondline/sim/motor_model.hpp"
#include "bondline/sim/paint_map.hpp"
#include "bondline/sim/rgbd_renderer.hpp"
#include "bondline/sim/scene_raycaster.hpp"
#include "bondline/sim/spray_nozzle.hpp"
#include "bondline/sim/simulated_vehicle.hpp"

namespace bondline::sim {

// `bonded_sensor`: a released sensor the resin holds on the bridge, static
// like a structure (a vehicle's rod and body hit it, and it is counted).
enum class GeomRole { ground, structure, vehicle_body, rotor_guard, foot, arm_link, tool, payload, probe, bonded_sensor };

// Attached to every geom through dGeomSetData.
struct GeomTag {
  GeomRole role = GeomRole::structure;
  int vehicle = -1;   // owning vehicle index, -1 for static geometry
  int element = -1;   // bridge element index for structures
  // The body the geom moves with (null for static geometry). Vehicle geoms are
  // not attached to their body in ODE (see SimulatedVehicle::Impl::placeGeoms),
  // so dGeomGetBody does not give it: this does.
  dBodyID body = nullptr;
};

inline constexpr double kArmLinkWidth = 0.025;  // m, square section of the arm links
inline constexpr double kToolRodWidth = 0.012;  // m, square section of the rod

struct StepContext {
  double dt = 0.001;
  std::int64_t time_ns = 0;  // after the step
  Vector3 wind = Vector3::Zero();
};

// Contact partners are keyed so that a new touch can be told from a lasting one.
constexpr int kGroundKey = -1;
inline int structureKey(int element) { return element; }
inline int vehicleKey(int vehicle) { return 100000 + vehicle; }
inline int bondedSensorKey(int sensor) { return 200000 + sensor; }

struct SensorSchedule {
  std::int64_t period_ns = 1;
  std::int64_t next_ns = 0;
  bool due(std::int64_t now_ns) {
    if (now_ns < next_ns) return false;
    next_ns += period_ns;
    if (next_ns <= now_ns) next_ns = now_ns + period_ns;  // never fall behind by more than one
    return true;
  }
};

struct SimulatedVehicle::Impl {
  Impl(const VehicleParameters& vehicle, int index, dWorldID world, dSpaceID parent_space, double gravity,
       std::uint64_t seed);
  ~Impl();

  void build(const Vector3& feet_position, double yaw);
  // The nozzle and the camera, built once the world they act on is known
  // (vehicle_payloads.cpp).
  void attachPayloads(const WorldParameters& world_parameters, std::uint64_t seed);
  // After the physics step and afterStep: spray into the paint map, render
  // camera frames that are due.
  void stepPayloads(const StepContext& context, const SceneRaycaster& scene, PaintMap& paint);
  void updateCarriedMass();
  // While the sensor is carried: watch the bond; on release, hand the world
  // what it needs to place the sensor (vehicle_bond.cpp).
  void stepBond(const StepContext& context, const SceneRaycaster& scene, const PaintMap& paint);
  struct SensorRelease {
    Pose pose;                 // the payload box, world (tool axes)
    Vector3 size = Vector3::Zero();  // along the tool axes
    SensorPayload sensor;
    Vector3 linear_velocity = Vector3::Zero();
    bool bonded = false;
    BondRecord bond;
  };
  std::optional<SensorRelease> pending_release;
  bool release_command_held = false;  // the last step's release command
  bool loadSensor();
  bool mountSensor(const SensorPayload& payload);
  // Link 3, the rod and (when carried) the sensor as one body (vehicle_tool.cpp):
  // its mass and inertia, its origin moved to their centre of mass, the geoms'
  // offsets and the sensor box's size, the F/T's carried part, the contact
  // face. Called when the arm is built, when a sensor is mounted and when it
  // is released.
  void shapeTool(bool with_sensor);
  bool tool_shaped = false;
  double arm_reach_radius = 0.0;  // the arm's reach to the rod's tip, with the margin (without a sensor)
  Vector3 tool_centre_in_link = Vector3::Zero();  // the body origin in link 3's own frame (origin at its centre)
  std::size_t tool_link_geom = 0;  // indices into mounted_geoms
  std::size_t rod_geom = 0;
  std::size_t sensor_geom = 0;
  SensorPayload sensor;  // on the rod, or the last one released
  void applyForces(const StepContext& context);
  // A servo's reflected rotor inertia acts on its joint's own rate, relative to
  // the parent link, not on the link's absolute rotation (adding it to the
  // link's inertia would put it on every joint nearer the base and leave the
  // joints' relative motion without it). ODE has no joint inertia, so each
  // joint carries a velocity motor that holds the rate it starts the step with,
  // softened by a constraint force mixing of dt / armature: the torque it needs
  // to change that rate by dv is armature * dv / dt, implicit in ODE's solve.
  void holdArmatureMotor(int joint, double dt);
  void afterStep(const StepContext& context);
  void noteContact(GeomRole own_role, int other_key, bool other_is_ground);
  // A disarmed vehicle standing still on its feet sleeps: its bodies are
  // disabled in ODE and it is left out of collision tests until it is armed
  // (or something hits it). Sensors keep reporting its resting state.
  void setAsleep(bool asleep);
  bool resting = false;
  double still_time_s = 0.0;
  // No part of the vehicle reaches farther than this from the body origin, in
  // any arm pose: a bounding box from it costs nothing, where ODE's own would
  // recompute every geom's pose every step.
  double reach_radius = 0.0;
  GeomTag* tag(GeomRole role, dBodyID owner);
  dGeomID addBox(dBodyID body, GeomRole role, const Vector3& size, const Vector3& offset);
  dGeomID addSphere(dBodyID body, GeomRole role, double radius, const Vector3& offset);
  // The vehicle's geoms are not attached to its bodies: ODE would then mark
  // every geom moved after every step (23 geoms, 2.6 k instructions a step),
  // though collisions are tested only when a vehicle is near something. The
  // world places them from their bodies' poses just before it tests them,
  // with ODE's own arithmetic for an attached geom's pose.
  struct MountedGeom {
    dGeomID geom = nullptr;
    dBodyID body = nullptr;
    Vector3 offset = Vector3::Zero();  // body frame; the geoms' axes are their body's
    double bounding_radius = 0.0;      // a sphere about the geom's centre that holds it
  };
  std::vector<MountedGeom> mounted_geoms;
  void placeGeoms() const;
  // One geom placed from its body; returns its centre (world).
  Vector3 placeGeom(const MountedGeom& mounted) const;
  // The centre of a geom from its body's pose, without placing it.
  Vector3 geomCentre(const MountedGeom& mounted) const;

  VehicleParameters parameters;
  int index;
  dWorldID world;
  dSpaceID space;
  double gravity;

  dBodyID body = nullptr;
  std::array<dBodyID, 3> links{};
  // Link 3, the rod and the payload are one rigid body while carried (the F/T
  // sensor is rigid): `tool` is that body, the same as links[2]. Its origin is
  // the three parts' centre of mass, its axes link 3's.
  dBodyID tool = nullptr;
  std::array<dJointID, 3> hinges{};
  dGeomID payload_geom = nullptr;
  Vector3 payload_centre_on_tool = Vector3::Zero();  // payload box centre, tool body frame
  std::optional<BondMonitor> bond_monitor;
  // The contact face's overlap with the paint, last computed (vehicle_bond.cpp):
  // reused while the paint is unchanged and the face has moved less than
  // kOverlapReuseDistance, since a full sampling costs ~1 600 paint-cell
  // look-ups, more than the rest of a step.
  struct OverlapSample {
    int face = -1;
    std::uint64_t paint_revision = 0;
    FacePoint centre = FacePoint::Zero();
    double angle = 0.0;
    PatchOverlap overlap;
  };
  std::optional<OverlapSample> last_overlap;
  BondParameters bond_parameters;  // the world's resin
  Vector3 joint_zero_offsets = Vector3::Zero();  // configuration the hinges were built in
  Vector3 contact_face_on_tool = Vector3::Zero();  // payload face centre, tool body frame
  Vector3 sensor_point_on_tool = Vector3::Zero();  // rod root (the F/T origin), tool body frame

  // The F/T sensor reads the wrench link 3 applies to the rod and payload. With
  // the three merged there is no joint to read it from, so it comes from
  // Newton-Euler on the rod and payload: their mass times the body's
  // acceleration over the step, less gravity and less what else acts on them
  // (contact joints on the rod and payload geoms, read from joint feedback).
  struct ToolWrenchSource {
    const dJointFeedback* feedback = nullptr;
    bool tool_is_first_body = true;  // which half of the feedback acts on the tool
  };
  void noteToolContactJoint(const dJointFeedback* feedback, bool tool_is_first_body);
  void measureToolWrench(double dt, ForceTorqueSample& exact) const;
  double tool_part_mass = 0.0;                          // rod and payload, kg
  Matrix3 tool_part_inertia = Matrix3::Zero();          // about their centre of mass, tool body axes
  Vector3 tool_part_centre = Vector3::Zero();           // their centre of mass, tool body frame
  // Every joint acting on the rod and payload this step, apart from the body's
  // own hinge: the world adds the contact joints on their geoms; anything else
  // attached to the tool body on the payload's behalf (a bond to a bridge face)
  // must give its joint a dJointFeedback and be added here after applyForces
  // clears the list, or the F/T will not see its force.
  std::vector<ToolWrenchSource> tool_wrench_sources;
  // The tool body's state when the step began (captured in applyForces).
  Vector3 tool_velocity_before = Vector3::Zero();
  Vector3 tool_angular_velocity_before = Vector3::Zero();
  Quaternion tool_orientation_before = Quaternion::Identity();

  std::vector<std::unique_ptr<GeomTag>> tags;
  std::vector<MotorModel> motors;
  ActuatorCommand command;
  BatteryModel battery;

  RandomStream imu_random;
  RandomStream odometry_random;
  RandomStream encoder_random;
  RandomStream force_torque_random;
  SensorSchedule imu_schedule;
  SensorSchedule odometry_schedule;
  SensorSchedule encoder_schedule;
  SensorSchedule force_torque_schedule;
  SensorSchedule battery_schedule;
  SensorReadings pending;
  Vector3 previous_velocity = Vector3::Zero();

  dMass airframe_mass{};  // the body without canister and resin
  std::optional<SprayNozzle> nozzle;
  SensorSchedule sprayer_schedule;
  std::unique_ptr<RgbdRenderer> camera;             // built at the first frame taken
  const WorldParameters* camera_world = nullptr;    // the world's own, which outlives its vehicles
  std::uint64_t camera_seed = 0;
  Pose camera_in_body;
  SensorSchedule color_schedule;
  SensorSchedule depth_schedule;
  bool frame_in_progress = false;  // the leading stream of this frame exposed

  std::vector<int> touching_now;
  std::vector<int> touching_before;
  bool tool_touching_now = false;
  int tool_touching_element = -1;
  bool tool_touching_sensor_now = false;  // the rod on a bonded sensor (its own, just let go of)
  bool feet_touching_now = false;
  VehicleTruth truth;
};

}  // namespace bondline::sim
