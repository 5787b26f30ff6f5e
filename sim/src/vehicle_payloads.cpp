// The payloads that act on the scene rather than through ODE: the sprayer's
// nozzle and the RGB-D camera.
#include <cmath>

#include "bondline/core/clock.hpp"
#include "world_internals.hpp"

namespace bondline::sim {
namespace {

constexpr double kSprayerSampleRate = 50.0;  // Hz: the payload controller's report rate

}  // namespace

void SimulatedVehicle::Impl::attachPayloads(const WorldParameters& world_parameters, std::uint64_t seed) {
  bond_parameters = world_parameters.bond;
  if (parameters.sprayer) {
    nozzle.emplace(*parameters.sprayer, world_parameters.gravity, seed, "vehicle/" + parameters.id + "/spray");
    sprayer_schedule.period_ns = secondsToNanoseconds(1.0 / kSprayerSampleRate);
    truth.resin_mass_kg = nozzle->resinMass();
  }
  if (parameters.camera) {
    const CameraParameters& parameters_of_camera = *parameters.camera;
    // The renderer (its noise tables and 640 x 480 buffers: ~6 ms of a fly run
    // with first-touch page faults) is built when the camera first takes a
    // frame: a pure function of these and the seed, so nothing else changes.
    camera_world = &world_parameters;
    camera_seed = deriveSeed(seed, "vehicle/" + parameters.id + "/camera");
    camera_in_body = parameters_of_camera.opticalInBody();
    // Both streams run on the same frame grid; whichever exposes later is offset.
    const std::int64_t period = secondsToNanoseconds(1.0 / parameters_of_camera.rate_hz);
    const std::int64_t offset = secondsToNanoseconds(parameters_of_camera.depth_time_offset_s);
    color_schedule.period_ns = period;
    depth_schedule.period_ns = period;
    color_schedule.next_ns = offset < 0 ? -offset : 0;
    depth_schedule.next_ns = offset > 0 ? offset : 0;
    truth.camera_in_world = truth.pose.compose(camera_in_body);
  }
}

void SimulatedVehicle::Impl::updateCarriedMass() {
  dMass mass = airframe_mass;
  dMass canister;
  dMassSetBoxTotal(&canister, parameters.sprayer->canister_mass + nozzle->resinMass(), 0.1, 0.1, 0.2);
  dMassAdd(&mass, &canister);
  dBodySetMass(body, &mass);
}

void SimulatedVehicle::Impl::stepPayloads(const StepContext& context, const SceneRaycaster& scene, PaintMap& paint) {
  const double time_s = static_cast<double>(context.time_ns) * 1e-9;
  if (nozzle) {
    const SprayStepResult sprayed =
        nozzle->update(command.spray_on, truth.pose, truth.linear_velocity, truth.angular_velocity, time_s,
                       context.dt, scene, paint);
    // The resin leaves the airframe: the body gets lighter as it sprays.
    if (sprayed.emitted_kg > 0.0) updateCarriedMass();
    truth.resin_mass_kg = nozzle->resinMass();
    truth.spraying = nozzle->spraying();
    if (sprayer_schedule.due(context.time_ns)) {
      pending.sprayer = SprayerSample{time_s, nozzle->resinMass(), nozzle->spraying()};
    }
  }
  if (parameters.camera) {
    truth.camera_in_world = truth.pose.compose(camera_in_body);
    // The schedules advance while the camera is off, so frames stay on the
    // rate's grid whenever it is switched on. The stream that exposes first
    // decides whether a frame is taken; the other follows it, so colour and
    // depth always come in pairs.
    const bool color_leads = parameters.camera->depth_time_offset_s >= 0.0;
    const auto expose = [&](bool leading) {
      if (leading) frame_in_progress = command.camera_enabled;
      if (frame_in_progress && !camera) {
        camera = std::make_unique<RgbdRenderer>(*camera_world, *parameters.camera, camera_seed);
      }
      return frame_in_progress;
    };
    if (color_schedule.due(context.time_ns) && expose(color_leads)) {
      if (!pending.color_image) pending.color_image.emplace();
      camera->renderColor(paint, truth.camera_in_world, time_s, *pending.color_image);
    }
    if (depth_schedule.due(context.time_ns) && expose(!color_leads)) {
      if (!pending.depth_image) pending.depth_image.emplace();
      camera->renderDepth(paint, truth.camera_in_world, time_s, *pending.depth_image);
    }
  }
}

}  // namespace bondline::sim
