#pragma once
// Frames follow ROS REP-103: world is ENU (x east, y north, z up), vehicle bodies
// are FLU (x forward, y left, z up). Rotations are unit quaternions that map
// body-frame vectors into the world frame.
#include <Eigen/Geometry>

namespace bondline {

using Vector3 = Eigen::Vector3d;
using Quaternion = Eigen::Quaterniond;
using Matrix3 = Eigen::Matrix3d;

// A rigid transform: `orientation` rotates child-frame vectors into the parent
// frame, `position` is the child origin in the parent frame.
struct Pose {
  Vector3 position = Vector3::Zero();
  Quaternion orientation = Quaternion::Identity();

  Vector3 transformPoint(const Vector3& point_in_child) const {
    return position + orientation * point_in_child;
  }
  Pose compose(const Pose& child) const {
    return Pose{transformPoint(child.position), orientation * child.orientation};
  }
  Pose inverse() const {
    const Quaternion inverse_rotation = orientation.conjugate();
    return Pose{-(inverse_rotation * position), inverse_rotation};
  }
  Eigen::Isometry3d toIsometry() const;
};

struct Twist {
  Vector3 linear = Vector3::Zero();   // m/s, world frame
  Vector3 angular = Vector3::Zero();  // rad/s, body frame
};

struct EulerAngles {
  double roll = 0.0;
  double pitch = 0.0;
  double yaw = 0.0;
};

// Z-Y-X (yaw, then pitch, then roll) intrinsic convention, as in REP-103.
Quaternion quaternionFromEuler(double roll, double pitch, double yaw);
EulerAngles eulerFromQuaternion(const Quaternion& orientation);

// Angle between the body z axis and the world z axis: 0 when level.
double tiltAngle(const Quaternion& orientation);

// Wraps into (-pi, pi].
double wrapAngle(double angle);

bool allFinite(const Vector3& vector);
bool allFinite(const Quaternion& quaternion);

}  // namespace bondline
