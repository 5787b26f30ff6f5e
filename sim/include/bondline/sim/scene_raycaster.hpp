#pragma once
// The static scene as analytic primitives: the bridge's boxes and the ground
// plane z = 0. The spray nozzle and the camera both ask where a ray meets it;
// a handful of boxes are intersected exactly (slab test) far faster than a
// general collision query could, and without an ODE world.
#include <optional>
#include <vector>

#include "bondline/core/world_parameters.hpp"

namespace bondline::sim {

// A point on a face in that face's own coordinates, metres from its centre.
using FacePoint = Eigen::Vector2d;

// Box sides in the box's own frame, in this order.
enum class BoxSide : int { plus_x = 0, minus_x = 1, plus_y = 2, minus_y = 3, plus_z = 4, minus_z = 5 };

// One planar face of a bridge box. (u, v, normal) is right-handed, normal
// outward; u and v run along the box's other two axes.
struct SceneFace {
  int element = 0;
  int side = 0;  // BoxSide
  Vector3 center = Vector3::Zero();
  Vector3 u_axis = Vector3::UnitY();
  Vector3 v_axis = Vector3::UnitZ();
  Vector3 normal = Vector3::UnitX();
  double half_u = 0.5;  // m
  double half_v = 0.5;  // m

  Vector3 pointAt(const FacePoint& point) const { return center + point.x() * u_axis + point.y() * v_axis; }
  FacePoint coordinatesOf(const Vector3& world_point) const {
    const Vector3 offset = world_point - center;
    return FacePoint(offset.dot(u_axis), offset.dot(v_axis));
  }
  bool contains(const FacePoint& point) const {
    return std::abs(point.x()) <= half_u && std::abs(point.y()) <= half_v;
  }
  // Face frame in the world: x = u, y = v, z = outward normal.
  Pose frame() const;
};

struct RayHit {
  double distance = 0.0;  // along the unit direction
  int element = -1;       // bridge element, -1 for the ground
  int face = -1;          // index into SceneRaycaster::faces(), -1 for the ground
  Vector3 point = Vector3::Zero();
  Vector3 normal = Vector3::UnitZ();           // outward, unit
  FacePoint face_point = FacePoint::Zero();    // on the face; for the ground, world (x, y)
  bool isGround() const { return element < 0; }
};

struct NearestFace {
  int face = -1;          // index into SceneRaycaster::faces()
  double distance = 0.0;  // m from the point to the face's rectangle
};

class SceneRaycaster {
 public:
  explicit SceneRaycaster(const std::vector<BridgeElement>& bridge);

  // The nearest surface along origin + t * unit_direction with 0 <= t <=
  // max_distance, entering from outside: a ray that starts inside a box does
  // not hit that box (nothing is sprayed or seen from within concrete). The
  // ground is hit from above only.
  std::optional<RayHit> cast(const Vector3& origin, const Vector3& unit_direction, double max_distance) const;

  // The bridge face whose rectangle lies nearest `point` (none: no bridge).
  std::optional<NearestFace> nearestFace(const Vector3& point) const;

  const std::vector<SceneFace>& faces() const { return faces_; }
  const SceneFace& face(int index) const { return faces_[static_cast<std::size_t>(index)]; }
  static int faceIndex(int element, BoxSide side) { return 6 * element + static_cast<int>(side); }
  std::size_t elementCount() const { return boxes_.size(); }

 private:
  struct Box {
    Vector3 center;
    Matrix3 world_to_box;  // rows: the box axes in the world
    Vector3 half_size;
    Vector3 world_min;     // axis-aligned bounds in the world: a short ray far
    Vector3 world_max;     // from the box is rejected with six comparisons
  };
  std::vector<Box> boxes_;
  std::vector<SceneFace> faces_;
};

// The six faces of one box, in BoxSide order.
std::vector<SceneFace> boxFaces(const BridgeElement& element, int element_index);

}  // namespace bondline::sim
