#pragma once
// Frames from the simulated camera (sim::RgbdRenderer) of the reference
// bridge with a disc of resin painted on the pier wall (face x = 6 m facing
// -x), for the perception tests and benchmark: the truth is the paint map's
// mass-weighted centroid, as in the scenario's report.
#include <cstdint>

#include "bondline/core/camera_parameters.hpp"
#include "bondline/core/world_parameters.hpp"
#include "bondline/sim/paint_map.hpp"
#include "bondline/sim/rgbd_renderer.hpp"
#include "bondline/sim/scene_raycaster.hpp"

namespace bondline::testing {

class PaintedBridgeScene {
 public:
  explicit PaintedBridgeScene(std::uint64_t seed = 1, const CameraParameters& camera = CameraParameters{});

  // A disc of resin of `radius_m` centred on the wall point (6, y, z), with
  // `mass_per_cell_kg` in each 2 mm cell inside it (5e-7 kg: a 0.11 mm film,
  // 89 % coverage).
  void paintDiscOnPierWall(double y, double z, double radius_m, double mass_per_cell_kg = 5e-7);

  // The body pose of a vehicle at `position` heading `yaw`, level.
  static Pose bodyPose(const Vector3& position, double yaw = 0.0);
  // The camera's optical frame in the world for that body pose.
  Pose cameraInWorld(const Pose& body_in_world) const { return body_in_world.compose(camera_.opticalInBody()); }

  // Colour stamped `stamp_s` from `body_at_color`, depth stamped
  // stamp_s + camera.depth_time_offset_s from `body_at_depth`.
  void render(const Pose& body_at_color, const Pose& body_at_depth, double stamp_s, ColorImage& color,
              DepthImage& depth);

  Vector3 paintCentroid() const { return *paint_.centroid(); }
  const sim::PaintMap& paint() const { return paint_; }
  const CameraParameters& camera() const { return camera_; }
  const WorldParameters& world() const { return world_; }
  sim::RgbdRenderer& renderer() { return renderer_; }

  static constexpr int kPierWallFace = 1;  // element 0 (pier_wall), side -x

 private:
  WorldParameters world_;
  CameraParameters camera_;
  sim::SceneRaycaster scene_;
  sim::PaintMap paint_;
  sim::RgbdRenderer renderer_;
};

}  // namespace bondline::testing
