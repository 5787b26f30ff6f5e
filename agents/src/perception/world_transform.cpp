#include "bondline/agents/perception/world_transform.hpp"

#include <cmath>

namespace bondline::perception {

Matrix3 blobOrientationFromNormal(const Vector3& outward_normal) {
  const Vector3 into_surface = -outward_normal.normalized();
  // Up, unless the surface is (nearly) horizontal: then world x.
  const Vector3 reference = std::abs(into_surface.z()) < 0.99 ? Vector3::UnitZ() : Vector3::UnitX();
  const Vector3 third = (reference - reference.dot(into_surface) * into_surface).normalized();
  Matrix3 orientation;
  orientation.col(0) = into_surface;
  orientation.col(1) = third.cross(into_surface);
  orientation.col(2) = third;
  return orientation;
}

Matrix3 disambiguateBlobOrientation(const Matrix3& blob_orientation, const Matrix3& body_orientation) {
  if (body_orientation.col(0).dot(blob_orientation.col(0)) >= 0.0) return blob_orientation;
  return blob_orientation * Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal();
}

WorldTransform::WorldTransform(const Pose& camera_in_body) : camera_in_body_(camera_in_body) {
  camera_in_body_.orientation.normalize();
}

Result<WorldBlob, PerceptionCode> WorldTransform::toWorld(const Vector3& position_camera, const Vector3& normal_camera,
                                                          const Pose& body_in_world) const {
  if (!allFinite(position_camera) || !allFinite(normal_camera) || !allFinite(body_in_world.position) ||
      !allFinite(body_in_world.orientation)) {
    return failure(PerceptionCode::invalid_input, "non-finite blob pose or odometry");
  }
  if (!(normal_camera.norm() > 1e-9) || !(body_in_world.orientation.norm() > 1e-9)) {
    return failure(PerceptionCode::invalid_input, "zero-length normal or odometry quaternion");
  }
  Pose body = body_in_world;
  body.orientation.normalize();
  const Pose camera_in_world = cameraInWorld(body);
  WorldBlob blob;
  blob.position = camera_in_world.transformPoint(position_camera);
  const Vector3 normal_world = camera_in_world.orientation * normal_camera.normalized();
  const Matrix3 measured = blobOrientationFromNormal(normal_world);
  const Matrix3 body_orientation = body.orientation.toRotationMatrix();
  blob.orientation = disambiguateBlobOrientation(measured, body_orientation);
  blob.flipped = body_orientation.col(0).dot(measured.col(0)) < 0.0;
  blob.normal = -blob.orientation.col(0);
  return blob;
}

}  // namespace bondline::perception
