#pragma once
// Scenes and poses shared by the spray and camera tests.
#include "bondline/core/camera_parameters.hpp"
#include "bondline/core/world_parameters.hpp"

namespace bondline::sim::testing {

// One concrete box whose -x face is a wall at x = 6 m, 8 m wide (y in
// [-4, 4]) and 8 m high (z in [0, 8]): bridge face 1 (element 0, side -x).
inline WorldParameters wallWorld(double gravity = 9.80665) {
  WorldParameters world;
  world.gravity = gravity;
  world.bridge = {BridgeElement{"wall", Vector3(7.0, 0.0, 4.0), Vector3(2.0, 8.0, 8.0), Quaternion::Identity(),
                                SurfaceMaterial{1e5, 1e3, 0.8, Vector3(0.62, 0.62, 0.60)}}};
  return world;
}
inline constexpr int kWallFace = 1;

// The optical frame of a camera at `position` whose mount is turned by yaw
// and pitch (+pitch looks down) from looking along world +x.
inline Pose cameraLooking(const Vector3& position, double yaw, double pitch = 0.0) {
  return Pose{position, (quaternionFromEuler(0.0, pitch, yaw) * mountToOpticalRotation()).normalized()};
}

// A camera without noise, for exact geometry.
inline CameraParameters noiselessCamera() {
  CameraParameters camera;
  camera.depth_noise_coefficient = 0.0;
  camera.color_noise = 0.0;
  return camera;
}

}  // namespace bondline::sim::testing
