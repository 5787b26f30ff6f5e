#include <algorithm>
#include <cmath>

#include "bondline/core/clock.hpp"
#include "world_internals.hpp"

namespace bondline::sim {
namespace {

Vector3 toVector(const dReal* values) { return Vector3(values[0], values[1], values[2]); }
Quaternion toQuaternion(const dReal* values) { return Quaternion(values[0], values[1], values[2], values[3]); }

void setPose(dBodyID body, const Vector3& position, const Quaternion& orientation) {
  dBodySetPosition(body, position.x(), position.y(), position.z());
  const dQuaternion q{orientation.w(), orientation.x(), orientation.y(), orientation.z()};
  dBodySetQuaternion(body, q);
}

// The arm moves in the body x-z plane: a positive joint angle turns the link from
// body +x towards body +z, which is a rotation about body -y.
Quaternion armPlaneRotation(double angle) { return Quaternion(Eigen::AngleAxisd(angle, -Vector3::UnitY())); }

std::int64_t periodNanoseconds(double rate_hz) { return secondsToNanoseconds(1.0 / rate_hz); }

constexpr double kFootRadius = 0.015; // m
constexpr double kReachMargin = 0.05;        // m added to a vehicle's reach for its bounding box
constexpr double kRestSpeed = 0.005;         // m/s below which a disarmed, standing vehicle may sleep
constexpr double kRestAngularSpeed = 0.01;   // rad/s, body and joints
constexpr double kRestJointSpeed = 0.05;     // rad/s: servos chatter on encoder noise
constexpr double kRestDelay = 0.5;           // s of stillness before it does
// The armature motor's torque bound: none, so the motor is only the rotor's
// inertia and never a limit on it, and its row is one ODE solves with the
// joints' own (an unbounded row needs no pivoting; a bounded one took the
// step's constraint solve from 0.72 to 0.97 G instructions per simulated
// second of two vehicles).
constexpr double kArmatureMotorMaxTorque = dInfinity;

}  // namespace

SimulatedVehicle::Impl::Impl(const VehicleParameters& vehicle, int vehicle_index, dWorldID ode_world,
                             dSpaceID parent_space, double gravity_acceleration, std::uint64_t seed)
    : parameters(vehicle),
      index(vehicle_index),
      world(ode_world),
      space(dSimpleSpaceCreate(parent_space)),
      gravity(gravity_acceleration),
      battery(vehicle, gravity_acceleration),
      imu_random(seed, "vehicle/" + vehicle.id + "/imu"),
      odometry_random(seed, "vehicle/" + vehicle.id + "/odometry"),
      encoder_random(seed, "vehicle/" + vehicle.id + "/encoders"),
      force_torque_random(seed, "vehicle/" + vehicle.id + "/force_torque") {
  const AirframeParameters& airframe = vehicle.airframe;
  for (std::size_t i = 0; i < airframe.rotors.size(); ++i) {
    motors.emplace_back(airframe.motor_time_constant_up, airframe.motor_time_constant_down, airframe.max_rotor_speed);
  }
  command.rotor_speeds.assign(airframe.rotors.size(), 0.0);
  truth.rotor_speeds.assign(airframe.rotors.size(), 0.0);
  const SensorParameters& sensors = vehicle.sensors;
  imu_schedule.period_ns = periodNanoseconds(sensors.imu_rate_hz);
  odometry_schedule.period_ns = periodNanoseconds(sensors.odometry_rate_hz);
  encoder_schedule.period_ns = periodNanoseconds(sensors.encoder_rate_hz);
  force_torque_schedule.period_ns = periodNanoseconds(sensors.force_torque_rate_hz);
  battery_schedule.period_ns = periodNanoseconds(10.0);
}

SimulatedVehicle::Impl::~Impl() = default;  // ODE objects go with the world

GeomTag* SimulatedVehicle::Impl::tag(GeomRole role, dBodyID owner) {
  tags.push_back(std::make_unique<GeomTag>(GeomTag{role, index, -1, owner}));
  return tags.back().get();
}

dGeomID SimulatedVehicle::Impl::addBox(dBodyID owner, GeomRole role, const Vector3& size, const Vector3& offset) {
  dGeomID geom = dCreateBox(space, size.x(), size.y(), size.z());
  mounted_geoms.push_back(MountedGeom{geom, owner, offset, 0.5 * size.norm()});
  dGeomSetData(geom, tag(role, owner));
  return geom;
}

dGeomID SimulatedVehicle::Impl::addSphere(dBodyID owner, GeomRole role, double radius, const Vector3& offset) {
  dGeomID geom = dCreateSphere(space, radius);
  mounted_geoms.push_back(MountedGeom{geom, owner, offset, radius});
  dGeomSetData(geom, tag(role, owner));
  return geom;
}

Vector3 SimulatedVehicle::Impl::geomCentre(const MountedGeom& mounted) const {
  const dReal* p = dBodyGetPosition(mounted.body);
  const dReal* R = dBodyGetRotation(mounted.body);  // 3x4, row major
  const Vector3& o = mounted.offset;
  // As ODE computes an attached geom's pose (dxGeom::computePosr): R * offset + p.
  return Vector3((R[0] * o.x() + R[1] * o.y() + R[2] * o.z()) + p[0], (R[4] * o.x() + R[5] * o.y() + R[6] * o.z()) + p[1],
                 (R[8] * o.x() + R[9] * o.y() + R[10] * o.z()) + p[2]);
}

Vector3 SimulatedVehicle::Impl::placeGeom(const MountedGeom& mounted) const {
  const Vector3 centre = geomCentre(mounted);
  dGeomSetPosition(mounted.geom, centre.x(), centre.y(), centre.z());
  dGeomSetRotation(mounted.geom, dBodyGetRotation(mounted.body));
  return centre;
}

void SimulatedVehicle::Impl::placeGeoms() const {
  for (const MountedGeom& mounted : mounted_geoms) placeGeom(mounted);
}

void SimulatedVehicle::Impl::build(const Vector3& feet_position, double yaw) {
  const AirframeParameters& airframe = parameters.airframe;
  const Quaternion heading(Eigen::AngleAxisd(yaw, Vector3::UnitZ()));
  const Vector3 body_position = feet_position + Vector3(0.0, 0.0, airframe.landing_gear_height);

  body = dBodyCreate(world);
  dMass mass;
  dMassSetParameters(&mass, airframe.mass, 0, 0, 0, airframe.inertia_diagonal.x(), airframe.inertia_diagonal.y(),
                     airframe.inertia_diagonal.z(), 0, 0, 0);
  airframe_mass = mass;
  if (parameters.sprayer) {
    dMass canister;
    dMassSetBoxTotal(&canister, parameters.sprayer->canister_mass + parameters.sprayer->resin_mass, 0.1, 0.1, 0.2);
    dMassAdd(&mass, &canister);
  }
  dBodySetMass(body, &mass);
  setPose(body, body_position, heading);

  addBox(body, GeomRole::vehicle_body, airframe.body_size, Vector3::Zero());
  for (const RotorParameters& rotor : airframe.rotors) {
    const double guard = 2.0 * airframe.rotor_radius;
    addBox(body, GeomRole::rotor_guard, Vector3(guard, guard, 0.03), rotor.position + Vector3(0.0, 0.0, 0.03));
  }
  const double foot_offset = 0.5 * std::min(airframe.body_size.x(), airframe.body_size.y());
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) {
      addSphere(body, GeomRole::foot, kFootRadius,
                Vector3(sx * foot_offset, sy * foot_offset, -airframe.landing_gear_height + kFootRadius));
    }
  }

  const double rotor_reach = airframe.rotors.empty() ? 0.0 : airframe.rotors.front().position.norm() + airframe.rotor_radius;
  reach_radius = std::max({0.5 * airframe.body_size.norm(), rotor_reach * std::sqrt(2.0),
                           airframe.landing_gear_height + kFootRadius}) +
                 kReachMargin;
  if (!parameters.arm) return;
  const ArmParameters& arm = *parameters.arm;
  sensor = arm.sensor;
  truth.sensor = sensor;
  // shapeTool adds the sensor's reach to this.
  arm_reach_radius = arm.mount_position.norm() + arm.base_offset + arm.link1_length + arm.link2_length +
                     arm.link3_length + arm.tool_length + kReachMargin;
  joint_zero_offsets = arm.home_pose;
  const std::array<double, 3> lengths{arm.link1_length, arm.link2_length, arm.link3_length};
  const std::array<double, 3> masses{arm.link1_mass, arm.link2_mass, arm.link3_mass};

  Vector3 joint_position = arm.mount_position + Vector3(arm.base_offset, 0.0, 0.0);  // body frame
  double cumulative_angle = 0.0;
  dBodyID parent = body;
  for (int i = 0; i < 3; ++i) {
    cumulative_angle += arm.home_pose[i];
    const Quaternion link_rotation = armPlaneRotation(cumulative_angle);
    const Vector3 direction = link_rotation * Vector3::UnitX();
    links[i] = dBodyCreate(world);
    const Vector3 link_centre = joint_position + 0.5 * lengths[i] * direction;  // body frame
    const Vector3 link_size(lengths[i], kArmLinkWidth, kArmLinkWidth);
    if (i < 2) {
      dMass link_mass;
      dMassSetBoxTotal(&link_mass, masses[i], lengths[i], kArmLinkWidth, kArmLinkWidth);
      dBodySetMass(links[i], &link_mass);
      setPose(links[i], body_position + heading * link_centre, heading * link_rotation);
      addBox(links[i], GeomRole::arm_link, link_size, Vector3::Zero());
    } else {
      // Link 3 carries the rod and the sensor as part of its body: a fixed
      // joint would add six constraint rows to the arm's island (21 instead
      // of 15) and a sixth body, for a joint that ODE holds rigid anyway.
      // shapeTool sets its mass and the geoms' offsets (ODE wants the body
      // origin at the centre of mass; geoms are placed relative to it).
      tool = links[i];
      tool_link_geom = mounted_geoms.size();
      addBox(tool, GeomRole::arm_link, link_size, Vector3::Zero());
      rod_geom = mounted_geoms.size();
      addBox(tool, GeomRole::tool, Vector3(arm.tool_length, kToolRodWidth, kToolRodWidth), Vector3::Zero());
      sensor_geom = mounted_geoms.size();
      payload_geom = addBox(tool, GeomRole::payload, sensor.sizeInTool(), Vector3::Zero());
      shapeTool(true);
      setPose(tool, body_position + heading * (link_centre + link_rotation * tool_centre_in_link),
              heading * link_rotation);
    }

    hinges[i] = dJointCreateHinge(world, nullptr);
    dJointAttach(hinges[i], links[i], parent);  // body 1 is the child: positive angle turns it about the axis
    const Vector3 anchor = body_position + heading * joint_position;
    const Vector3 axis = heading * -Vector3::UnitY();
    dJointSetHingeAnchor(hinges[i], anchor.x(), anchor.y(), anchor.z());
    dJointSetHingeAxis(hinges[i], axis.x(), axis.y(), axis.z());
    dJointSetHingeParam(hinges[i], dParamLoStop, arm.joint_lower_limits[i] - arm.home_pose[i]);
    dJointSetHingeParam(hinges[i], dParamHiStop, arm.joint_upper_limits[i] - arm.home_pose[i]);
    joint_position += lengths[i] * direction;
    parent = links[i];
  }
}

void SimulatedVehicle::Impl::holdArmatureMotor(int joint, double dt) {
  const double armature = parameters.arm->joint_armature[joint];
  if (!(armature > 0.0)) return;
  dJointID hinge = hinges[joint];
  // On a stop ODE merges the motor into the stop's row and pushes the motor's
  // whole torque bound into the stop as an explicit torque: the stop holds the
  // joint then, and the motor stays off until it leaves (ODE tests the stop
  // with this same angle when it steps).
  const double angle = dJointGetHingeAngle(hinge);
  const bool on_a_stop =
      angle <= dJointGetHingeParam(hinge, dParamLoStop) || angle >= dJointGetHingeParam(hinge, dParamHiStop);
  dJointSetHingeParam(hinge, dParamFMax, on_a_stop ? 0.0 : kArmatureMotorMaxTorque);
  dJointSetHingeParam(hinge, dParamVel, dJointGetHingeAngleRate(hinge));
  dJointSetHingeParam(hinge, dParamCFM, dt / armature);
}

void SimulatedVehicle::Impl::setAsleep(bool asleep) {
  for (dBodyID part : {body, links[0], links[1], links[2]}) {  // links[2] is the tool
    if (!part) continue;
    if (asleep) {
      dBodyDisable(part);
    } else {
      dBodyEnable(part);
    }
  }
  resting = asleep;
  still_time_s = 0.0;
}

void SimulatedVehicle::Impl::applyForces(const StepContext& context) {
  if (tool) {
    tool_velocity_before = toVector(dBodyGetLinearVel(tool));
    tool_angular_velocity_before = toVector(dBodyGetAngularVel(tool));
    tool_orientation_before = toQuaternion(dBodyGetQuaternion(tool));
    tool_wrench_sources.clear();
  }
  // ODE wakes a sleeping body itself when an awake one touches it.
  if (resting && (command.armed || dBodyIsEnabled(body))) setAsleep(false);
  if (resting) {
    battery.update(0.0, context.dt);
    return;  // contact bookkeeping keeps the standing state
  }
  const AirframeParameters& airframe = parameters.airframe;
  const Quaternion orientation = toQuaternion(dBodyGetQuaternion(body));
  const Vector3 air_velocity_body =
      orientation.conjugate() * (toVector(dBodyGetLinearVel(body)) - context.wind);
  const Vector3 air_velocity_in_rotor_plane(air_velocity_body.x(), air_velocity_body.y(), 0.0);
  double shaft_power = 0.0;
  // The rotors' forces and moments summed in the body frame (about the centre of
  // mass, the body origin) and handed to ODE once: the same wrench as one
  // dBodyAddRelForceAtRelPos per rotor, at a third of the cost.
  Vector3 force_sum = -airframe.linear_drag.cwiseProduct(air_velocity_body);
  Vector3 torque_sum = Vector3::Zero();
  for (std::size_t i = 0; i < motors.size(); ++i) {
    const double speed = motors[i].update(command.armed ? command.rotor_speeds[i] : 0.0, context.dt);
    truth.rotor_speeds[i] = speed;
    const double thrust = airframe.thrust_constant * speed * speed;
    const RotorParameters& rotor = airframe.rotors[i];
    const Vector3 force =
        Vector3(0.0, 0.0, thrust) - airframe.rotor_drag_coefficient * speed * air_velocity_in_rotor_plane;
    force_sum += force;
    torque_sum += rotor.position.cross(force);
    torque_sum.z() -= rotor.spin_direction * airframe.moment_constant * thrust;
    shaft_power += airframe.moment_constant * thrust * speed;
  }
  dBodyAddRelForce(body, force_sum.x(), force_sum.y(), force_sum.z());
  dBodyAddRelTorque(body, torque_sum.x(), torque_sum.y(), torque_sum.z());
  battery.update(shaft_power, context.dt);

  if (parameters.arm) {
    for (int i = 0; i < 3; ++i) {
      const double limit = parameters.arm->joint_max_torque[i];
      double torque = command.joint_torques[i];
      torque = std::isfinite(torque) ? std::clamp(torque, -limit, limit) : 0.0;
      // The joint rate afterStep read at the end of the last step: nothing has
      // moved since.
      torque -= parameters.arm->joint_viscous_friction[i] * truth.joint_velocities[i];
      dJointAddHingeTorque(hinges[i], torque);
      holdArmatureMotor(i, context.dt);
    }
  }
  touching_before.swap(touching_now);
  touching_now.clear();
  tool_touching_now = false;
  tool_touching_element = -1;
  tool_touching_sensor_now = false;
  feet_touching_now = false;
}

void SimulatedVehicle::Impl::noteToolContactJoint(const dJointFeedback* feedback, bool tool_is_first_body) {
  tool_wrench_sources.push_back(ToolWrenchSource{feedback, tool_is_first_body});
}

// Newton-Euler on the rod and payload, a part of the tool body: the wrench the
// rest of the body (link 3, through the sensor) applies to them is their mass
// times their acceleration over the step, less gravity, less the contact
// wrenches on their geoms. The step's accelerations are those ODE's own
// velocity update used (v' = v + h M^-1 (f + J^T lambda)), and the centripetal
// and gyroscopic terms use the velocity and orientation the step began with,
// as ODE's linearisation does; summed over all parts of the body these
// equations are the body's own, so this is what a fixed joint between link 3
// and the rod would have read, without its six constraint rows.
void SimulatedVehicle::Impl::measureToolWrench(double dt, ForceTorqueSample& exact) const {
  const Vector3 acceleration = (toVector(dBodyGetLinearVel(tool)) - tool_velocity_before) / dt;
  const Vector3 angular_acceleration = (toVector(dBodyGetAngularVel(tool)) - tool_angular_velocity_before) / dt;
  const Vector3& angular_velocity = tool_angular_velocity_before;
  const Matrix3 rotation = tool_orientation_before.normalized().toRotationMatrix();
  const Vector3 part_centre = rotation * tool_part_centre;  // from the body's centre of mass, world axes
  const Vector3 part_acceleration =
      acceleration + angular_acceleration.cross(part_centre) + angular_velocity.cross(angular_velocity.cross(part_centre));
  const Matrix3 part_inertia = rotation * tool_part_inertia * rotation.transpose();
  Vector3 contact_force = Vector3::Zero();
  Vector3 contact_torque = Vector3::Zero();  // about the part's centre of mass
  for (const ToolWrenchSource& source : tool_wrench_sources) {
    const Vector3 force = toVector(source.tool_is_first_body ? source.feedback->f1 : source.feedback->f2);
    const Vector3 torque_about_body = toVector(source.tool_is_first_body ? source.feedback->t1 : source.feedback->t2);
    contact_force += force;
    contact_torque += torque_about_body - part_centre.cross(force);
  }
  const Vector3 force = tool_part_mass * (part_acceleration + Vector3(0.0, 0.0, gravity)) - contact_force;
  const Vector3 torque_about_part = part_inertia * angular_acceleration +
                                    angular_velocity.cross(part_inertia * angular_velocity) - contact_torque;
  // Moved from the part's centre of mass to the sensor origin.
  const Vector3 centre_from_sensor = rotation * (tool_part_centre - sensor_point_on_tool);
  exact.force_world = force;
  exact.torque_world = torque_about_part + centre_from_sensor.cross(force);
}

void SimulatedVehicle::Impl::noteContact(GeomRole own_role, int other_key, bool other_is_ground) {
  if (own_role == GeomRole::foot && other_is_ground) {
    feet_touching_now = true;
    return;
  }
  // The rod on a bonded sensor is the tool touching what it mounted (the F/T
  // feels it, and so does max_impact_n); any other part of the vehicle on it
  // is a collision like any other.
  if ((own_role == GeomRole::tool || own_role == GeomRole::payload) && other_key >= bondedSensorKey(0)) {
    tool_touching_sensor_now = true;
    return;
  }
  if ((own_role == GeomRole::tool || own_role == GeomRole::payload) && other_key < vehicleKey(0) && !other_is_ground) {
    tool_touching_now = true;
    tool_touching_element = other_key;  // structure keys are element indices
    return;
  }
  if (std::find(touching_now.begin(), touching_now.end(), other_key) == touching_now.end()) {
    touching_now.push_back(other_key);
  }
}

void SimulatedVehicle::Impl::afterStep(const StepContext& context) {
  const double time_s = static_cast<double>(context.time_ns) * 1e-9;
  const Vector3 position = toVector(dBodyGetPosition(body));
  const Quaternion orientation = toQuaternion(dBodyGetQuaternion(body)).normalized();
  const Vector3 velocity = toVector(dBodyGetLinearVel(body));
  const Vector3 angular_velocity_body = orientation.conjugate() * toVector(dBodyGetAngularVel(body));
  const Vector3 acceleration = (velocity - previous_velocity) / context.dt;
  previous_velocity = velocity;

  truth.pose = Pose{position, orientation};
  truth.linear_velocity = velocity;
  truth.angular_velocity = angular_velocity_body;
  truth.energy_used_j = battery.energyUsedJoules();
  truth.feet_on_ground = resting || feet_touching_now;
  if (!resting) {
    const bool still = !command.armed && feet_touching_now && velocity.norm() < kRestSpeed &&
                       angular_velocity_body.norm() < kRestAngularSpeed &&
                       (!parameters.arm || truth.joint_velocities.norm() < kRestJointSpeed);
    still_time_s = still ? still_time_s + context.dt : 0.0;
    if (still_time_s >= kRestDelay) setAsleep(true);
  }
  for (const int key : touching_now) {
    if (std::find(touching_before.begin(), touching_before.end(), key) == touching_before.end()) ++truth.collisions;
  }
  if (tool_touching_now && !truth.tool_in_contact) ++truth.tool_contacts;
  truth.tool_in_contact = tool_touching_now;
  truth.tool_contact_element = tool_touching_element;

  const SensorParameters& sensors = parameters.sensors;
  if (imu_schedule.due(context.time_ns)) {
    ImuSample imu;
    imu.time_s = time_s;
    imu.angular_velocity = angular_velocity_body + imu_random.gaussianVector(sensors.gyro_noise);
    imu.specific_force = orientation.conjugate() * (acceleration + Vector3(0.0, 0.0, gravity)) +
                         imu_random.gaussianVector(sensors.accelerometer_noise);
    pending.imu = imu;
  }
  if (odometry_schedule.due(context.time_ns)) {
    OdometrySample odometry;
    odometry.time_s = time_s;
    odometry.pose.position = position + odometry_random.gaussianVector(sensors.odometry_position_noise);
    const Vector3 attitude_error = odometry_random.gaussianVector(sensors.odometry_attitude_noise);
    odometry.pose.orientation =
        (orientation * Quaternion(Eigen::AngleAxisd(attitude_error.norm(),
                                                    attitude_error.norm() > 0 ? attitude_error.normalized()
                                                                              : Vector3::UnitZ())))
            .normalized();
    odometry.linear_velocity = velocity + odometry_random.gaussianVector(sensors.odometry_velocity_noise);
    odometry.angular_velocity = angular_velocity_body + odometry_random.gaussianVector(sensors.gyro_noise);
    pending.odometry = odometry;
  }
  if (parameters.arm) {
    for (int i = 0; i < 3; ++i) {
      truth.joint_positions[i] = dJointGetHingeAngle(hinges[i]) + joint_zero_offsets[i];
      truth.joint_velocities[i] = dJointGetHingeAngleRate(hinges[i]);
    }
    if (encoder_schedule.due(context.time_ns)) {
      JointStateSample joints;
      joints.time_s = time_s;
      joints.position = truth.joint_positions + encoder_random.gaussianVector(sensors.encoder_noise);
      joints.velocity = truth.joint_velocities + encoder_random.gaussianVector(sensors.encoder_noise * 10.0);
      pending.joints = joints;
    }
    const Quaternion tool_orientation = toQuaternion(dBodyGetQuaternion(tool)).normalized();
    truth.contact_face = Pose{toVector(dBodyGetPosition(tool)) + tool_orientation * contact_face_on_tool, tool_orientation};
    ForceTorqueSample& exact = truth.force_torque;
    exact.time_s = time_s;
    measureToolWrench(context.dt, exact);
    exact.force_tool = tool_orientation.conjugate() * exact.force_world;
    exact.torque_tool = tool_orientation.conjugate() * exact.torque_world;
    truth.peak_tool_force_n = std::max(truth.peak_tool_force_n, exact.force_world.norm());
    if (force_torque_schedule.due(context.time_ns)) {
      ForceTorqueSample measured;
      measured.time_s = time_s;
      measured.force_tool = exact.force_tool + force_torque_random.gaussianVector(sensors.force_noise);
      measured.torque_tool = exact.torque_tool + force_torque_random.gaussianVector(sensors.torque_noise);
      measured.force_world = tool_orientation * measured.force_tool;
      measured.torque_world = tool_orientation * measured.torque_tool;
      pending.force_torque = measured;
    }
  }
  truth.battery = battery.sample(time_s);
  if (battery_schedule.due(context.time_ns)) pending.battery = truth.battery;
}

SimulatedVehicle::SimulatedVehicle(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SimulatedVehicle::~SimulatedVehicle() = default;

const VehicleParameters& SimulatedVehicle::parameters() const { return impl_->parameters; }

SensorReadings SimulatedVehicle::read() {
  SensorReadings readings = std::move(impl_->pending);
  impl_->pending = SensorReadings{};
  return readings;
}

void SimulatedVehicle::write(const ActuatorCommand& command) {
  ActuatorCommand& stored = impl_->command;
  stored.armed = command.armed;
  const std::size_t rotor_count = stored.rotor_speeds.size();
  for (std::size_t i = 0; i < rotor_count; ++i) {
    stored.rotor_speeds[i] = i < command.rotor_speeds.size() ? command.rotor_speeds[i] : 0.0;
  }
  stored.joint_torques = command.joint_torques;
  stored.spray_on = command.spray_on;
  stored.camera_enabled = command.camera_enabled;
  stored.release_payload = command.release_payload;
}

const VehicleTruth& SimulatedVehicle::truth() const { return impl_->truth; }
void SimulatedVehicle::clearPeakToolForce() { impl_->truth.peak_tool_force_n = 0.0; }

}  // namespace bondline::sim
