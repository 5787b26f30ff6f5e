// Link 3, the rod and the sensor on its tip: one rigid ODE body while the
// sensor is carried, reshaped when one is mounted or let go of.
#include <algorithm>
#include <cmath>

#include "world_internals.hpp"

namespace bondline::sim {
namespace {

// ODE needs a positive mass; a sensor lighter than this is left out of the
// tool's mass (its geometry stays).
constexpr double kNegligibleMass = 1e-6;  // kg

Vector3 centreOf(const dMass& mass) { return Vector3(mass.c[0], mass.c[1], mass.c[2]); }

}  // namespace

void SimulatedVehicle::Impl::shapeTool(bool with_sensor) {
  const ArmParameters& arm = *parameters.arm;
  // In link 3's own frame: origin at the link's centre, x along it.
  const Vector3 rod_root(0.5 * arm.link3_length, 0.0, 0.0);  // the F/T sensor
  const Vector3 rod_centre = rod_root + Vector3(0.5 * arm.tool_length, 0.0, 0.0);
  const Vector3 face = rod_root + Vector3(arm.tool_length + sensor.thickness(), 0.0, 0.0);
  const Vector3 sensor_box_centre = face + sensor.boxCentreFromFace();

  dMass carried;  // what the F/T holds: the rod and the sensor
  dMassSetBoxTotal(&carried, arm.tool_mass, arm.tool_length, kToolRodWidth, kToolRodWidth);
  dMassTranslate(&carried, rod_centre.x(), rod_centre.y(), rod_centre.z());
  if (with_sensor && sensor.mass_kg > kNegligibleMass) {
    const Vector3 inertia = sensor.inertiaInTool();
    dMass sensor_mass;
    dMassSetParameters(&sensor_mass, sensor.mass_kg, 0.0, 0.0, 0.0, inertia.x(), inertia.y(), inertia.z(), 0.0, 0.0,
                       0.0);
    const Vector3 centre = face + sensor.centreOfMassFromFace();
    dMassTranslate(&sensor_mass, centre.x(), centre.y(), centre.z());
    dMassAdd(&carried, &sensor_mass);
  }
  dMass whole;
  dMassSetBoxTotal(&whole, arm.link3_mass, arm.link3_length, kArmLinkWidth, kArmLinkWidth);
  dMassAdd(&whole, &carried);
  const Vector3 centre = centreOf(whole);

  if (tool_shaped) {
    // ODE keeps a body's origin at its centre of mass: move the origin to the
    // new centre, the body's motion unchanged (the point's velocity is
    // v + w x shift), and re-anchor joint 3 at the same place. Re-anchoring
    // restarts ODE's angle count, so the zero offset takes up the difference.
    const dReal* q = dBodyGetQuaternion(tool);
    const Quaternion orientation(q[0], q[1], q[2], q[3]);
    const Vector3 shift = orientation.normalized() * (centre - tool_centre_in_link);
    dVector3 anchor;
    dJointGetHingeAnchor(hinges[2], anchor);
    const double angle_before = dJointGetHingeAngle(hinges[2]);
    const dReal* p = dBodyGetPosition(tool);
    const dReal* v = dBodyGetLinearVel(tool);
    const dReal* w = dBodyGetAngularVel(tool);
    const Vector3 velocity = Vector3(v[0], v[1], v[2]) + Vector3(w[0], w[1], w[2]).cross(shift);
    dBodySetPosition(tool, p[0] + shift.x(), p[1] + shift.y(), p[2] + shift.z());
    dBodySetLinearVel(tool, velocity.x(), velocity.y(), velocity.z());
    dJointSetHingeAnchor(hinges[2], anchor[0], anchor[1], anchor[2]);
    joint_zero_offsets[2] += angle_before - dJointGetHingeAngle(hinges[2]);
    dJointSetHingeParam(hinges[2], dParamLoStop, arm.joint_lower_limits[2] - joint_zero_offsets[2]);
    dJointSetHingeParam(hinges[2], dParamHiStop, arm.joint_upper_limits[2] - joint_zero_offsets[2]);
  }
  tool_centre_in_link = centre;
  tool_shaped = true;
  dMassTranslate(&whole, -centre.x(), -centre.y(), -centre.z());
  dBodySetMass(tool, &whole);

  mounted_geoms[tool_link_geom].offset = -centre;
  mounted_geoms[rod_geom].offset = rod_centre - centre;
  MountedGeom& sensor_box = mounted_geoms[sensor_geom];
  const Vector3 size = sensor.sizeInTool();
  dGeomBoxSetLengths(sensor_box.geom, size.x(), size.y(), size.z());
  sensor_box.offset = sensor_box_centre - centre;
  sensor_box.bounding_radius = 0.5 * size.norm();
  reach_radius = std::max(reach_radius, arm_reach_radius + sensor.thickness() +
                                            std::max(sensor.faceWidthY(), sensor.faceWidthZ()));

  payload_centre_on_tool = sensor_box_centre - centre;
  sensor_point_on_tool = rod_root - centre;
  contact_face_on_tool = face - centre;
  tool_part_mass = carried.mass;
  const Vector3 carried_centre = centreOf(carried);
  tool_part_centre = carried_centre - centre;
  dMassTranslate(&carried, -carried_centre.x(), -carried_centre.y(), -carried_centre.z());
  for (int row = 0; row < 3; ++row) {
    for (int column = 0; column < 3; ++column) tool_part_inertia(row, column) = carried.I[4 * row + column];
  }
}

bool SimulatedVehicle::Impl::mountSensor(const SensorPayload& payload) {
  if (!parameters.arm) return false;
  sensor = payload;
  truth.sensor = payload;
  shapeTool(true);
  dGeomEnable(payload_geom);
  // A fresh sensor, a fresh bond: nothing of the last one's cure carries over.
  truth.payload_released = false;
  truth.bond = BondRecord{};
  bond_monitor.reset();
  last_overlap.reset();
  return true;
}

bool SimulatedVehicle::Impl::loadSensor() {
  if (!parameters.arm || !truth.payload_released) return false;
  return mountSensor(sensor);
}

bool SimulatedVehicle::loadSensor() { return impl_->loadSensor(); }
bool SimulatedVehicle::mountSensor(const SensorPayload& payload) { return impl_->mountSensor(payload); }

}  // namespace bondline::sim
