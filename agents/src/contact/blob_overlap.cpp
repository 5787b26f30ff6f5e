#include "bondline/agents/contact/blob_overlap.hpp"

namespace bondline::contact {
namespace {

constexpr int kGridCells = 20;

Vector3 inPlane(const Vector3& point, const LockedBlob& blob, const Vector3& unit_normal) {
  const Vector3 offset = point - blob.centre;
  return offset - offset.dot(unit_normal) * unit_normal;
}

}  // namespace

double faceOverlapWithBlob(const GluedFace& face, const LockedBlob& blob) {
  const double normal_length = blob.normal.norm();
  if (!(blob.radius_m > 0.0) || !(face.width_y_m > 0.0) || !(face.width_z_m > 0.0) || normal_length < 1e-9) return 0.0;
  const Vector3 unit_normal = blob.normal / normal_length;
  const Vector3 axis_y = face.face.orientation * Vector3::UnitY();
  const Vector3 axis_z = face.face.orientation * Vector3::UnitZ();
  const double radius_squared = blob.radius_m * blob.radius_m;
  int inside = 0;
  for (int i = 0; i < kGridCells; ++i) {
    const double u = ((i + 0.5) / kGridCells - 0.5) * face.width_y_m;
    for (int j = 0; j < kGridCells; ++j) {
      const double v = ((j + 0.5) / kGridCells - 0.5) * face.width_z_m;
      const Vector3 point = face.face.position + u * axis_y + v * axis_z;
      if (inPlane(point, blob, unit_normal).squaredNorm() <= radius_squared) ++inside;
    }
  }
  return static_cast<double>(inside) / (kGridCells * kGridCells);
}

double inPlaneOffset(const Vector3& face_centre, const LockedBlob& blob) {
  const double normal_length = blob.normal.norm();
  if (normal_length < 1e-9) return (face_centre - blob.centre).norm();
  return inPlane(face_centre, blob, blob.normal / normal_length).norm();
}

}  // namespace bondline::contact
