#pragma once
// From the camera optical frame to the world (paper section 6): camera ->
// body through the camera's mount pose, body -> world through the vehicle's
// odometry; and the orientation disambiguation of eq. (22).
//
// A blob's frame has its x axis along the approach direction, into the
// surface (minus the outward normal): the paper's "heading component" r1_blob,
// compared with the vehicle's heading r1_B. A plane fit cannot tell the two
// sides of a surface apart; eq. (22) keeps R_blob when r1_B . r1_blob >= 0
// and turns it by R_180 = diag(-1, -1, 1) otherwise, so that the outward
// normal -r1_blob faces the vehicle.
#include "bondline/agents/perception/perception_status.hpp"
#include "bondline/core/frames.hpp"

namespace bondline::perception {

struct WorldBlob {
  Vector3 position = Vector3::Zero();      // m, world
  Vector3 normal = -Vector3::UnitX();      // outward unit normal, world, facing the vehicle
  Matrix3 orientation = Matrix3::Identity();  // columns r1 (into the surface), r2, r3; world
  bool flipped = false;                    // eq. (22) turned the orientation
};

// The blob frame of an outward normal: r1 = -normal, r3 as close to world up
// as r1 allows (world x for a horizontal surface), r2 = r3 x r1.
Matrix3 blobOrientationFromNormal(const Vector3& outward_normal);

// Eq. (22). `body_orientation` rotates body vectors into the world.
Matrix3 disambiguateBlobOrientation(const Matrix3& blob_orientation, const Matrix3& body_orientation);

class WorldTransform {
 public:
  // camera_in_body: the camera optical frame's pose in the vehicle body frame (FLU).
  explicit WorldTransform(const Pose& camera_in_body);

  Pose cameraInWorld(const Pose& body_in_world) const { return body_in_world.compose(camera_in_body_); }

  // position and normal in the camera optical frame (any non-zero normal
  // length; it is normalised). Non-finite input is rejected.
  Result<WorldBlob, PerceptionCode> toWorld(const Vector3& position_camera, const Vector3& normal_camera,
                                            const Pose& body_in_world) const;

  const Pose& cameraInBody() const { return camera_in_body_; }

 private:
  Pose camera_in_body_;
};

}  // namespace bondline::perception
