#include "bondline/sim/scene_raycaster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bondline::sim {

Pose SceneFace::frame() const {
  Matrix3 rotation;
  rotation.col(0) = u_axis;
  rotation.col(1) = v_axis;
  rotation.col(2) = normal;
  return Pose{center, Quaternion(rotation).normalized()};
}

std::vector<SceneFace> boxFaces(const BridgeElement& element, int element_index) {
  const Matrix3 rotation = element.orientation.normalized().toRotationMatrix();
  std::vector<SceneFace> faces;
  faces.reserve(6);
  for (int side = 0; side < 6; ++side) {
    const int axis = side / 2;
    const double sign = side % 2 == 0 ? 1.0 : -1.0;
    const int u_index = (axis + 1) % 3;
    const int v_index = (axis + 2) % 3;
    SceneFace face;
    face.element = element_index;
    face.side = side;
    face.normal = sign * rotation.col(axis);
    // (sign * e_next, e_next_next, sign * e_axis) is right-handed for either sign.
    face.u_axis = sign * rotation.col(u_index);
    face.v_axis = rotation.col(v_index);
    face.center = element.center + 0.5 * element.size[axis] * face.normal;
    face.half_u = 0.5 * element.size[u_index];
    face.half_v = 0.5 * element.size[v_index];
    faces.push_back(face);
  }
  return faces;
}

SceneRaycaster::SceneRaycaster(const std::vector<BridgeElement>& bridge) {
  for (std::size_t i = 0; i < bridge.size(); ++i) {
    const BridgeElement& element = bridge[i];
    const Matrix3 rotation = element.orientation.normalized().toRotationMatrix();
    const Vector3 reach = rotation.cwiseAbs() * (0.5 * element.size);
    boxes_.push_back(Box{element.center, rotation.transpose(), 0.5 * element.size, element.center - reach,
                         element.center + reach});
    for (const SceneFace& face : boxFaces(element, static_cast<int>(i))) faces_.push_back(face);
  }
}

std::optional<RayHit> SceneRaycaster::cast(const Vector3& origin, const Vector3& unit_direction,
                                           double max_distance) const {
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  double best = max_distance;
  std::optional<RayHit> hit;
  if (unit_direction.z() < 0.0 && origin.z() >= 0.0) {
    const double distance = -origin.z() / unit_direction.z();
    if (distance <= best) {
      best = distance;
      RayHit ground;
      ground.distance = distance;
      ground.point = origin + distance * unit_direction;
      ground.point.z() = 0.0;
      ground.normal = Vector3::UnitZ();
      ground.face_point = FacePoint(ground.point.x(), ground.point.y());
      hit = ground;
    }
  }
  const Vector3 end = origin + std::min(max_distance, 1e6) * unit_direction;
  const Vector3 segment_min = origin.cwiseMin(end);
  const Vector3 segment_max = origin.cwiseMax(end);
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    const Box& box = boxes_[i];
    if ((segment_max.array() < box.world_min.array()).any() || (segment_min.array() > box.world_max.array()).any()) {
      continue;
    }
    const Vector3 local_origin = box.world_to_box * (origin - box.center);
    const Vector3 local_direction = box.world_to_box * unit_direction;
    // Slab test: the entry distance is the largest of the per-axis entries;
    // the axis that sets it is the face entered through.
    double entry = -kInfinity;
    double exit = kInfinity;
    int entry_axis = -1;
    bool missed = false;
    for (int axis = 0; axis < 3; ++axis) {
      const double o = local_origin[axis];
      const double d = local_direction[axis];
      const double h = box.half_size[axis];
      if (d == 0.0) {
        if (o < -h || o > h) {
          missed = true;
          break;
        }
        continue;
      }
      const double inverse = 1.0 / d;
      double near = (-h - o) * inverse;
      double far = (h - o) * inverse;
      if (near > far) std::swap(near, far);
      if (near > entry) {
        entry = near;
        entry_axis = axis;
      }
      exit = std::min(exit, far);
      if (entry > exit) {
        missed = true;
        break;
      }
    }
    if (missed || entry_axis < 0 || entry < 0.0 || entry > best) continue;
    best = entry;
    // Entering through the face whose outward normal opposes the direction.
    const int side = 2 * entry_axis + (local_direction[entry_axis] < 0.0 ? 0 : 1);
    const int face_index = faceIndex(static_cast<int>(i), static_cast<BoxSide>(side));
    const SceneFace& face = faces_[static_cast<std::size_t>(face_index)];
    RayHit box_hit;
    box_hit.distance = entry;
    box_hit.element = static_cast<int>(i);
    box_hit.face = face_index;
    box_hit.point = origin + entry * unit_direction;
    box_hit.normal = face.normal;
    box_hit.face_point = face.coordinatesOf(box_hit.point);
    hit = box_hit;
  }
  return hit;
}

std::optional<NearestFace> SceneRaycaster::nearestFace(const Vector3& point) const {
  std::optional<NearestFace> nearest;
  for (std::size_t index = 0; index < faces_.size(); ++index) {
    const SceneFace& face = faces_[index];
    const FacePoint on = face.coordinatesOf(point);
    const double outside_u = std::max(0.0, std::abs(on.x()) - face.half_u);
    const double outside_v = std::max(0.0, std::abs(on.y()) - face.half_v);
    const double off_plane = (point - face.center).dot(face.normal);
    const double distance = std::sqrt(outside_u * outside_u + outside_v * outside_v + off_plane * off_plane);
    if (!nearest || distance < nearest->distance) nearest = NearestFace{static_cast<int>(index), distance};
  }
  return nearest;
}

}  // namespace bondline::sim
