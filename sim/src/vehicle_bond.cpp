// The sensor's bond to the bridge (BondMonitor) while the manipulator carries
// it, and its release.
#include <cmath>
#include <numbers>

#include "world_internals.hpp"

namespace bondline::sim {
namespace {

// m behind the contact face the probe ray starts: outside the wall even when
// the face is pressed into a soft surface (10 N on 150 N/m sinks it 7 cm; the
// agent's press stops 0.25 m past its contact point). A ray that starts inside
// the wall finds no face, and the truth called such a cure out of contact.
constexpr double kFaceProbeBack = 0.3;
constexpr double kFaceProbeReach = 0.01;  // m past the face: how far the face may sit from the surface
// The overlap is sampled on a grid of half a paint cell (1 mm); a patch whose
// every point lies within this distance of where it was when last sampled
// gets that sample again. 20 um is 1/50 of the sampling pitch, so the reused
// value differs from a fresh one by far less than the sampling's own error
// (a few per cent of the fraction). While the sensor is pressed on the wall it
// moves by micrometres, so the 300 s cure samples the paint a handful of times
// instead of 300 000.
constexpr double kOverlapReuseDistance = 2e-5;  // m

}  // namespace

void SimulatedVehicle::Impl::stepBond(const StepContext& context, const SceneRaycaster& scene, const PaintMap& paint) {
  // The gripper opens on the command's rising edge: a command still held
  // after the ground crew loaded a new sensor does not drop that one too.
  const bool release_now = command.release_payload && !release_command_held;
  release_command_held = command.release_payload;
  if (!parameters.arm || truth.payload_released) return;
  if (!bond_monitor) bond_monitor.emplace(bond_parameters);
  // Which bridge face the contact face lies on, and where on it.
  BondInputs inputs;
  inputs.time_s = static_cast<double>(context.time_ns) * 1e-9;
  const Vector3 axis = truth.contact_face.orientation * Vector3::UnitX();
  if (truth.tool_in_contact) {
    const auto hit = scene.cast(truth.contact_face.position - kFaceProbeBack * axis, axis, kFaceProbeBack + kFaceProbeReach);
    if (hit && !hit->isGround()) {
      const SceneFace& face = scene.face(hit->face);
      const Vector3 tool_z = truth.contact_face.orientation * Vector3::UnitZ();
      const double angle = std::atan2(tool_z.dot(face.v_axis), tool_z.dot(face.u_axis));
      // Any point of the face lies within half its diagonal of its centre.
      const double half_diagonal = 0.5 * std::hypot(sensor.faceWidthY(), sensor.faceWidthZ());
      const auto moved_within_reuse = [&](const OverlapSample& last) {
        const double displacement = (hit->face_point - last.centre).norm() +
                                    std::abs(std::remainder(angle - last.angle, 2.0 * std::numbers::pi)) * half_diagonal;
        return displacement <= kOverlapReuseDistance;
      };
      if (!last_overlap || last_overlap->face != hit->face || last_overlap->paint_revision != paint.revision() ||
          !moved_within_reuse(*last_overlap)) {
        last_overlap = OverlapSample{hit->face, paint.revision(), hit->face_point, angle,
                                     // The angle is the tool's z axis on the face: the face's z extent runs along it.
                                     paint.patchOverlap(hit->face, hit->face_point, angle, sensor.faceWidthZ(),
                                                        sensor.faceWidthY(), bond_parameters.minimum_film_m)};
      }
      const PatchOverlap& overlap = last_overlap->overlap;
      inputs.in_contact = true;
      inputs.face = hit->face;
      inputs.painted_fraction = overlap.painted_fraction;
      inputs.paint_first_deposit_s = overlap.first_deposit_s;
      inputs.normal_force_n = truth.force_torque.force_tool.x();
    }
  }
  bond_monitor->update(inputs, context.dt);
  if (release_now) {
    truth.bond = bond_monitor->release(inputs.time_s);
    truth.payload_released = true;
    const dReal* p = dBodyGetPosition(tool);
    const Quaternion tool_orientation = truth.contact_face.orientation;
    SensorRelease release;
    release.pose = Pose{Vector3(p[0], p[1], p[2]) + tool_orientation * payload_centre_on_tool, tool_orientation};
    release.size = sensor.sizeInTool();
    release.sensor = sensor;
    const dReal* velocity = dBodyGetLinearVel(tool);
    release.linear_velocity = Vector3(velocity[0], velocity[1], velocity[2]);
    release.bonded = truth.bond.state == BondState::formed;
    release.bond = truth.bond;
    pending_release = release;
    // The tool goes on without it: no sensor geom, its mass off link 3's
    // body, and the F/T's carried part is the rod alone.
    dGeomDisable(payload_geom);
    shapeTool(false);
  } else {
    truth.bond = bond_monitor->record();
  }
}

}  // namespace bondline::sim
