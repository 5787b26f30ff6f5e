#include "bondline/sim/world.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <stdexcept>

#include "bondline/core/logging.hpp"
#include "bondline/sim/contact_model.hpp"
#include "bondline/sim/wind_field.hpp"
#include "world_internals.hpp"

namespace bondline::sim {
namespace {

// ODE is initialised once per process, and its per-thread data once per
// thread: the agents' planning workers step worlds of their own (the model in
// the loop's copies) while the main world steps.
void initialiseOdeForThisThread() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
  thread_local const bool thread_ready = dAllocateODEDataForThread(dAllocateMaskAll) != 0;
  (void)thread_ready;
}

constexpr int kMaxContactsPerPair = 8;
constexpr double kGroundTestMargin = 0.05;  // m
constexpr double kGroundTestSlack = 1e-6;   // m: a geom whose lowest point is higher cannot touch the ground
const SurfaceMaterial kVehicleMaterial{1e5, 1e3, 0.5, Vector3(0.1, 0.1, 0.1)};

class OdeProbe final : public ProbeBody {
 public:
  explicit OdeProbe(dBodyID body) : body_(body) {}
  void applyForce(const Vector3& force) override { dBodyAddForce(body_, force.x(), force.y(), force.z()); }
  Vector3 position() const override {
    const dReal* p = dBodyGetPosition(body_);
    return Vector3(p[0], p[1], p[2]);
  }
  Vector3 velocity() const override {
    const dReal* v = dBodyGetLinearVel(body_);
    return Vector3(v[0], v[1], v[2]);
  }

 private:
  dBodyID body_;
};

}  // namespace

struct World::Impl {
  Impl(const WorldParameters& world_parameters, std::uint64_t random_seed)
      : parameters(world_parameters),
        seed(random_seed),
        wind(world_parameters.wind, random_seed),
        scene(world_parameters.bridge),
        paint(std::make_unique<PaintMap>(scene, PaintParameters::fromSprayer(SprayerPayloadParameters{}))) {
    initialiseOdeForThisThread();
    world = dWorldCreate();
    // A threading implementation of its own: ODE's default one is a single
    // process-wide instance, which two worlds stepping in two threads would share.
    threading = dThreadingAllocateSelfThreadedImplementation();
    dWorldSetStepThreadingImplementation(world, dThreadingImplementationGetFunctions(threading), threading);
    dWorldSetGravity(world, 0.0, 0.0, -parameters.gravity);
    // No surface layer: penetration at rest is then exactly force / stiffness.
    dWorldSetContactSurfaceLayer(world, 0.0);
    dWorldSetAutoDisableFlag(world, 0);
    static_space = dSimpleSpaceCreate(nullptr);
    probe_space = dSimpleSpaceCreate(nullptr);
    debris_space = dSimpleSpaceCreate(nullptr);
    contact_group = dJointGroupCreate(0);
    step_ns = secondsToNanoseconds(parameters.step_s);

    static_tags.reserve(parameters.bridge.size() + 1);
    static_tags.push_back(GeomTag{GeomRole::ground, -1, -1});
    // The ground is kept out of the static space: its bounding box is infinite, so
    // it would be tested against every vehicle geom every step. Vehicles whose
    // bounding box is clear of it skip the test.
    ground = dCreatePlane(nullptr, 0.0, 0.0, 1.0, 0.0);
    dGeomSetData(ground, &static_tags.back());
    for (std::size_t i = 0; i < parameters.bridge.size(); ++i) {
      const BridgeElement& element = parameters.bridge[i];
      dGeomID box = dCreateBox(static_space, element.size.x(), element.size.y(), element.size.z());
      dGeomSetPosition(box, element.center.x(), element.center.y(), element.center.z());
      const dQuaternion q{element.orientation.w(), element.orientation.x(), element.orientation.y(),
                          element.orientation.z()};
      dGeomSetQuaternion(box, q);
      structures.push_back(box);
      dReal bounds[6];
      dGeomGetAABB(box, bounds);
      structure_bounds.push_back(std::to_array(bounds));
      static_tags.push_back(GeomTag{GeomRole::structure, -1, static_cast<int>(i)});
      dGeomSetData(box, &static_tags.back());
    }
  }

  ~Impl() {
    vehicles.clear();
    for (dGeomID geom : bonded_geoms) dGeomDestroy(geom);
    dJointGroupDestroy(contact_group);
    dSpaceDestroy(probe_space);
    dSpaceDestroy(debris_space);
    for (dSpaceID space : vehicle_spaces) dSpaceDestroy(space);
    dSpaceDestroy(static_space);
    dGeomDestroy(ground);
    dWorldSetStepThreadingImplementation(world, nullptr, nullptr);
    dWorldDestroy(world);
    dThreadingFreeImplementation(threading);
  }

  // A bonded sensor's housing is as hard as the vehicle's parts.
  const SurfaceMaterial& materialOf(const GeomTag& tag) const {
    if (tag.role == GeomRole::ground) return parameters.ground;
    if (tag.role == GeomRole::structure) return parameters.bridge[static_cast<std::size_t>(tag.element)].material;
    return kVehicleMaterial;
  }

  using Bounds = std::array<dReal, 6>;  // min x, max x, min y, max y, min z, max z
  static bool overlap(const Bounds& a, const Bounds& b) {
    return a[0] <= b[1] && b[0] <= a[1] && a[2] <= b[3] && b[2] <= a[3] && a[4] <= b[5] && b[4] <= a[5];
  }

  static bool isStatic(const GeomTag& tag) {
    return tag.role == GeomRole::ground || tag.role == GeomRole::structure || tag.role == GeomRole::bonded_sensor;
  }

  void collidePair(dGeomID a, dGeomID b) {
    std::array<dContact, kMaxContactsPerPair> contacts{};
    const int count = dCollide(a, b, kMaxContactsPerPair, &contacts[0].geom, sizeof(dContact));
    if (count == 0) return;
    const GeomTag& tag_a = *static_cast<const GeomTag*>(dGeomGetData(a));
    const GeomTag& tag_b = *static_cast<const GeomTag*>(dGeomGetData(b));
    // Static geometry's material governs; between two moving parts, the default one.
    const SurfaceMaterial& material = isStatic(tag_b) ? materialOf(tag_b) : materialOf(tag_a);
    const ErpCfm soft = contactErpCfm(material.stiffness / count, material.damping / count, parameters.step_s);
    for (int i = 0; i < count; ++i) {
      dContact& contact = contacts[static_cast<std::size_t>(i)];
      contact.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1;
      contact.surface.mu = material.friction;
      contact.surface.soft_erp = soft.erp;
      contact.surface.soft_cfm = soft.cfm;
      dJointID joint = dJointCreateContact(world, contact_group, &contact);
      const dBodyID first_body = bodyOf(contact.geom.g1);
      dJointAttach(joint, first_body, bodyOf(contact.geom.g2));
      // The F/T sensor is computed from the tool's motion less the contact
      // forces on the rod and payload (SimulatedVehicle::Impl::measureToolWrench):
      // those contact joints report their forces.
      const bool a_is_tool = isToolPart(tag_a), b_is_tool = isToolPart(tag_b);
      if (a_is_tool || b_is_tool) {
        dJointFeedback* feedback = nextContactFeedback();
        dJointSetFeedback(joint, feedback);
        if (a_is_tool) toolOf(tag_a).noteToolContactJoint(feedback, first_body == tag_a.body);
        if (b_is_tool) toolOf(tag_b).noteToolContactJoint(feedback, first_body == tag_b.body);
      }
    }
    noteContact(tag_a, tag_b);
    noteContact(tag_b, tag_a);
  }

  static dBodyID bodyOf(dGeomID geom) { return static_cast<const GeomTag*>(dGeomGetData(geom))->body; }

  static bool isToolPart(const GeomTag& tag) {
    return tag.vehicle >= 0 && (tag.role == GeomRole::tool || tag.role == GeomRole::payload);
  }
  SimulatedVehicle::Impl& toolOf(const GeomTag& tag) { return vehicles[static_cast<std::size_t>(tag.vehicle)]->impl(); }

  // Feedback records for this step's contact joints on tools; the pool only
  // grows, so the addresses stay valid through the step.
  dJointFeedback* nextContactFeedback() {
    if (contact_feedback_used == contact_feedback.size()) contact_feedback.push_back(std::make_unique<dJointFeedback>());
    return contact_feedback[contact_feedback_used++].get();
  }

  void noteContact(const GeomTag& own, const GeomTag& other) {
    if (own.vehicle < 0) return;
    const int key = other.role == GeomRole::ground          ? kGroundKey
                    : other.role == GeomRole::structure     ? structureKey(other.element)
                    : other.role == GeomRole::bonded_sensor ? bondedSensorKey(other.element)
                                                            : vehicleKey(other.vehicle);
    vehicles[static_cast<std::size_t>(own.vehicle)]->impl().noteContact(own.role, key,
                                                                       other.role == GeomRole::ground);
  }

  // A vehicle's geoms against one static geom (a structure with its bounding
  // box, or the ground plane z = 0 without one), as dSpaceCollide2 would test
  // them (enabled geoms whose bounding boxes overlap, vehicle geom first), but
  // each geom is placed only when a sphere about it from its body's pose can
  // reach the static one: in contact with a wall, two or three of the 23 geoms.
  void collideWithStatic(std::size_t vehicle_index, dGeomID static_geom, const Bounds* static_bounds) {
    const SimulatedVehicle::Impl& vehicle = vehicles[vehicle_index]->impl();
    if (geoms_placed[vehicle_index]) {
      dSpaceCollide2(reinterpret_cast<dGeomID>(vehicle_spaces[vehicle_index]), static_geom, this, &nearCallback);
      return;
    }
    for (const SimulatedVehicle::Impl::MountedGeom& mounted : vehicle.mounted_geoms) {
      if (!dGeomIsEnabled(mounted.geom)) continue;
      const Vector3 centre = vehicle.geomCentre(mounted);
      const double r = mounted.bounding_radius;
      if (static_bounds) {
        const Bounds sphere{centre.x() - r, centre.x() + r, centre.y() - r, centre.y() + r, centre.z() - r, centre.z() + r};
        if (!overlap(sphere, *static_bounds)) continue;
        vehicle.placeGeom(mounted);
        dReal geom_bounds[6];
        dGeomGetAABB(mounted.geom, geom_bounds);
        if (!overlap(std::to_array(geom_bounds), *static_bounds)) continue;
      } else {
        if (centre.z() - r > kGroundTestSlack) continue;
        vehicle.placeGeom(mounted);
      }
      collidePair(mounted.geom, static_geom);
    }
  }

  static void nearCallback(void* data, dGeomID a, dGeomID b) {
    // Between a geom and a whole space, ODE hands over the space: descend into it.
    if (dGeomIsSpace(a) || dGeomIsSpace(b)) {
      dSpaceCollide2(a, b, data, &nearCallback);
      return;
    }
    static_cast<Impl*>(data)->collidePair(a, b);
  }

  void step(SimulationClock& clock) {
    const double dt = parameters.step_s;
    wind.update(dt);
    StepContext context{dt, clock.nowNanoseconds() + step_ns, wind.velocity()};
    contact_feedback_used = 0;
    for (auto& vehicle : vehicles) vehicle->impl().applyForces(context);
    vehicle_bounds.resize(vehicle_spaces.size());
    for (std::size_t i = 0; i < vehicle_spaces.size(); ++i) {
      const SimulatedVehicle::Impl& vehicle = vehicles[i]->impl();
      const dReal* centre = dBodyGetPosition(vehicle.body);
      const double r = vehicle.reach_radius;
      vehicle_bounds[i] = {centre[0] - r, centre[0] + r, centre[1] - r, centre[1] + r, centre[2] - r, centre[2] + r};
    }
    // A vehicle's geoms are placed from its bodies only when it is tested.
    geoms_placed.assign(vehicle_spaces.size(), false);
    const auto place = [this](std::size_t i) {
      if (geoms_placed[i]) return;
      vehicles[i]->impl().placeGeoms();
      geoms_placed[i] = true;
    };
    for (std::size_t i = 0; i < vehicle_spaces.size(); ++i) {
      // Our own broad phase: a vehicle's bounding box against each structure's and
      // the ground's, so that a vehicle in open air costs almost nothing.
      const dGeomID vehicle_space = reinterpret_cast<dGeomID>(vehicle_spaces[i]);
      const Bounds& bounds = vehicle_bounds[i];
      if (!vehicles[i]->impl().resting) {
        for (std::size_t k = 0; k < structures.size(); ++k) {
          if (overlap(bounds, structure_bounds[k])) collideWithStatic(i, structures[k], &structure_bounds[k]);
        }
        for (std::size_t k = 0; k < bonded_geoms.size(); ++k) {
          if (overlap(bounds, bonded_bounds[k])) collideWithStatic(i, bonded_geoms[k], &bonded_bounds[k]);
        }
        if (bounds[4] < kGroundTestMargin) collideWithStatic(i, ground, nullptr);
      }
      for (std::size_t j = i + 1; j < vehicle_spaces.size(); ++j) {
        if (overlap(bounds, vehicle_bounds[j])) {
          place(i);
          place(j);
          dSpaceCollide2(vehicle_space, reinterpret_cast<dGeomID>(vehicle_spaces[j]), this, &nearCallback);
        }
      }
      if (has_probes) {
        place(i);
        dSpaceCollide2(reinterpret_cast<dGeomID>(vehicle_spaces[i]), reinterpret_cast<dGeomID>(probe_space), this,
                       &nearCallback);
      }
    }
    if (has_probes) {
      dSpaceCollide2(reinterpret_cast<dGeomID>(probe_space), reinterpret_cast<dGeomID>(static_space), this,
                     &nearCallback);
      dSpaceCollide2(reinterpret_cast<dGeomID>(probe_space), ground, this, &nearCallback);
    }
    if (has_debris) {
      dSpaceCollide2(reinterpret_cast<dGeomID>(debris_space), reinterpret_cast<dGeomID>(static_space), this,
                     &nearCallback);
      dSpaceCollide2(reinterpret_cast<dGeomID>(debris_space), ground, this, &nearCallback);
    }
    dWorldStep(world, dt);
    dJointGroupEmpty(contact_group);
    clock.advance(step_ns);
    for (auto& vehicle : vehicles) vehicle->impl().afterStep(context);
    for (auto& vehicle : vehicles) {
      SimulatedVehicle::Impl& impl = vehicle->impl();
      impl.stepPayloads(context, scene, *paint);
      impl.stepBond(context, scene, *paint);
      if (impl.pending_release) {
        placeReleasedSensor(impl.parameters.id, *impl.pending_release);
        impl.pending_release.reset();
      }
    }
    for (ReleasedSensor& sensor : released_sensors) {
      if (!sensor.body) continue;  // bonded: it stays where it was let go of
      const dReal* p = dBodyGetPosition(sensor.body);
      const dReal* q = dBodyGetQuaternion(sensor.body);
      sensor.truth.pose = Pose{Vector3(p[0], p[1], p[2]), Quaternion(q[0], q[1], q[2], q[3])};
    }
  }

  // One resin per world: the first sprayer sets the paint map's resin, and
  // another sprayer must carry the same.
  void adoptResin(const SprayerPayloadParameters& sprayer) {
    const PaintParameters resin = PaintParameters::fromSprayer(sprayer);
    if (!resin_adopted) {
      paint = std::make_unique<PaintMap>(scene, resin);
      resin_adopted = true;
      return;
    }
    const PaintParameters& current = paint->parameters();
    if (current.cell_size != resin.cell_size || current.color_linear != resin.color_linear ||
        current.resin_density != resin.resin_density || current.hiding_thickness != resin.hiding_thickness) {
      throw std::invalid_argument("World: every sprayer in one world must carry the same resin and paint cell size");
    }
  }

  // A released sensor: held on the surface when the bond formed, otherwise a
  // free box that falls and lands like a probe.
  struct ReleasedSensor {
    dBodyID body = nullptr;  // none when bonded
    ReleasedSensorTruth truth;
  };
  void placeReleasedSensor(const std::string& vehicle_id, const SimulatedVehicle::Impl::SensorRelease& release) {
    const dQuaternion q{release.pose.orientation.w(), release.pose.orientation.x(), release.pose.orientation.y(),
                        release.pose.orientation.z()};
    const Vector3& size = release.size;
    ReleasedSensorTruth truth{vehicle_id, release.pose, release.sensor, release.bonded, release.bond};
    if (release.bonded) {
      // The resin holds it where it was let go of: a static box, which the
      // vehicles' parts meet like a structure (the rod that just let go of it
      // included) and the world never steps.
      dGeomID geom = dCreateBox(nullptr, size.x(), size.y(), size.z());
      dGeomSetPosition(geom, release.pose.position.x(), release.pose.position.y(), release.pose.position.z());
      dGeomSetQuaternion(geom, q);
      bonded_tags.push_back(std::make_unique<GeomTag>(
          GeomTag{GeomRole::bonded_sensor, -1, static_cast<int>(bonded_geoms.size()), nullptr}));
      dGeomSetData(geom, bonded_tags.back().get());
      dReal bounds[6];
      dGeomGetAABB(geom, bounds);
      bonded_geoms.push_back(geom);
      bonded_bounds.push_back(std::to_array(bounds));
      released_sensors.push_back(ReleasedSensor{nullptr, std::move(truth)});
      return;
    }
    dBodyID body = dBodyCreate(world);
    dMass box_mass;
    // ODE needs a positive mass: a massless sensor falls as a 1 g one.
    dMassSetBoxTotal(&box_mass, std::max(release.sensor.mass_kg, 1e-3), size.x(), size.y(), size.z());
    dBodySetMass(body, &box_mass);
    dBodySetPosition(body, release.pose.position.x(), release.pose.position.y(), release.pose.position.z());
    dBodySetQuaternion(body, q);
    dBodySetLinearVel(body, release.linear_velocity.x(), release.linear_velocity.y(), release.linear_velocity.z());
    // It falls onto the structure and the ground, but not onto the vehicle
    // that just let go of it: it starts touching the rod's tip.
    dGeomID geom = dCreateBox(debris_space, size.x(), size.y(), size.z());
    dGeomSetBody(geom, body);
    probe_tags.push_back(std::make_unique<GeomTag>(GeomTag{GeomRole::probe, -1, -1, body}));
    dGeomSetData(geom, probe_tags.back().get());
    has_debris = true;
    released_sensors.push_back(ReleasedSensor{body, std::move(truth)});
  }
  std::vector<dGeomID> bonded_geoms;
  std::vector<Bounds> bonded_bounds;
  std::vector<std::unique_ptr<GeomTag>> bonded_tags;
  std::vector<ReleasedSensor> released_sensors;

  WorldParameters parameters;
  std::uint64_t seed;
  WindField wind;
  SceneRaycaster scene;
  std::unique_ptr<PaintMap> paint;
  bool resin_adopted = false;
  dWorldID world = nullptr;
  dThreadingImplementationID threading = nullptr;
  dSpaceID static_space = nullptr;
  dGeomID ground = nullptr;
  std::vector<dGeomID> structures;
  std::vector<Bounds> structure_bounds;
  std::vector<Bounds> vehicle_bounds;
  std::vector<bool> geoms_placed;  // this step, per vehicle
  dSpaceID probe_space = nullptr;
  dSpaceID debris_space = nullptr;  // released sensors: against structure and ground only
  bool has_debris = false;
  dJointGroupID contact_group = nullptr;
  std::vector<std::unique_ptr<dJointFeedback>> contact_feedback;
  std::size_t contact_feedback_used = 0;
  std::int64_t step_ns = 1000000;
  std::vector<GeomTag> static_tags;
  std::vector<dSpaceID> vehicle_spaces;
  std::vector<std::unique_ptr<SimulatedVehicle>> vehicles;
  std::vector<std::unique_ptr<OdeProbe>> probes;
  std::vector<std::unique_ptr<GeomTag>> probe_tags;
  bool has_probes = false;
};

World::World(const WorldParameters& parameters, std::uint64_t seed) : impl_(std::make_unique<Impl>(parameters, seed)) {}
World::~World() = default;

SimulatedVehicle& World::addVehicle(const VehicleParameters& vehicle, const Vector3& feet_position, double yaw) {
  if (vehicle.sprayer) impl_->adoptResin(*vehicle.sprayer);  // may throw: before anything is built
  const int index = static_cast<int>(impl_->vehicles.size());
  auto implementation =
      std::make_unique<SimulatedVehicle::Impl>(vehicle, index, impl_->world, nullptr, impl_->parameters.gravity, impl_->seed);
  implementation->build(feet_position, yaw);
  impl_->vehicle_spaces.push_back(implementation->space);
  implementation->afterStep(StepContext{impl_->parameters.step_s, clock_.nowNanoseconds(), Vector3::Zero()});
  implementation->attachPayloads(impl_->parameters, impl_->seed);
  implementation->pending = SensorReadings{};
  impl_->vehicles.push_back(std::make_unique<SimulatedVehicle>(std::move(implementation)));
  logging::logger(logging::Component::sim)
      .debug("vehicle added at (" + logging::fixed(feet_position.x()) + ", " + logging::fixed(feet_position.y()) +
                 ", " + logging::fixed(feet_position.z()) + ") m",
             {{}, vehicle.id});
  return *impl_->vehicles.back();
}

ProbeBody& World::addProbe(const Vector3& center, const Vector3& size, double mass, bool gravity) {
  dBodyID body = dBodyCreate(impl_->world);
  dMass box_mass;
  dMassSetBoxTotal(&box_mass, mass, size.x(), size.y(), size.z());
  dBodySetMass(body, &box_mass);
  dBodySetPosition(body, center.x(), center.y(), center.z());
  dBodySetGravityMode(body, gravity ? 1 : 0);
  dGeomID geom = dCreateBox(impl_->probe_space, size.x(), size.y(), size.z());
  dGeomSetBody(geom, body);
  impl_->probe_tags.push_back(std::make_unique<GeomTag>(GeomTag{GeomRole::probe, -1, -1, body}));
  dGeomSetData(geom, impl_->probe_tags.back().get());
  impl_->has_probes = true;
  impl_->probes.push_back(std::make_unique<OdeProbe>(body));
  return *impl_->probes.back();
}

void World::step() { impl_->step(clock_); }
double World::stepSeconds() const { return impl_->parameters.step_s; }
Vector3 World::windVelocity() const { return impl_->wind.velocity(); }
const WorldParameters& World::parameters() const { return impl_->parameters; }
const PaintMap& World::paint() const { return *impl_->paint; }
const SceneRaycaster& World::scene() const { return impl_->scene; }
std::vector<ReleasedSensorTruth> World::releasedSensors() const {
  std::vector<ReleasedSensorTruth> sensors;
  for (const auto& sensor : impl_->released_sensors) sensors.push_back(sensor.truth);
  return sensors;
}
std::size_t World::vehicleCount() const { return impl_->vehicles.size(); }
SimulatedVehicle& World::vehicle(std::size_t index) { return *impl_->vehicles.at(index); }

}  // namespace bondline::sim
