#include "support/painted_bridge_scene.hpp"

#include <cmath>

namespace bondline::testing {
namespace {

WorldParameters referenceWorld() {
  WorldParameters world;
  world.bridge = defaultBridge();
  return world;
}

}  // namespace

PaintedBridgeScene::PaintedBridgeScene(std::uint64_t seed, const CameraParameters& camera)
    : world_(referenceWorld()),
      camera_(camera),
      scene_(world_.bridge),
      paint_(scene_, sim::PaintParameters{}),
      renderer_(world_, camera_, seed) {}

void PaintedBridgeScene::paintDiscOnPierWall(double y, double z, double radius_m, double mass_per_cell_kg) {
  const sim::SceneFace& face = scene_.face(kPierWallFace);
  const sim::FacePoint centre = face.coordinatesOf(Vector3(6.0, y, z));
  const double cell = paint_.parameters().cell_size;
  const int reach = static_cast<int>(std::ceil(radius_m / cell)) + 1;
  // Cells on the grid of the face's own origin, so each deposit fills one cell.
  const double base_u = std::floor(centre.x() / cell) * cell;
  const double base_v = std::floor(centre.y() / cell) * cell;
  for (int j = -reach; j <= reach; ++j) {
    for (int i = -reach; i <= reach; ++i) {
      const sim::FacePoint point(base_u + (i + 0.5) * cell, base_v + (j + 0.5) * cell);
      if ((point - centre).norm() <= radius_m) paint_.deposit(kPierWallFace, point, mass_per_cell_kg, 0.0);
    }
  }
}

Pose PaintedBridgeScene::bodyPose(const Vector3& position, double yaw) {
  return Pose{position, quaternionFromEuler(0.0, 0.0, yaw)};
}

void PaintedBridgeScene::render(const Pose& body_at_color, const Pose& body_at_depth, double stamp_s,
                                ColorImage& color, DepthImage& depth) {
  renderer_.renderColor(paint_, cameraInWorld(body_at_color), stamp_s, color);
  renderer_.renderDepth(paint_, cameraInWorld(body_at_depth), stamp_s + camera_.depth_time_offset_s, depth);
}

}  // namespace bondline::testing
