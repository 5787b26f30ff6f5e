#include "bondline/core/frames.hpp"

#include <algorithm>
#include <cmath>

#include "bondline/core/units.hpp"

namespace bondline {

Eigen::Isometry3d Pose::toIsometry() const {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() = orientation.toRotationMatrix();
  transform.translation() = position;
  return transform;
}

Quaternion quaternionFromEuler(double roll, double pitch, double yaw) {
  return Quaternion(Eigen::AngleAxisd(yaw, Vector3::UnitZ()) *
                    Eigen::AngleAxisd(pitch, Vector3::UnitY()) *
                    Eigen::AngleAxisd(roll, Vector3::UnitX()));
}

EulerAngles eulerFromQuaternion(const Quaternion& orientation) {
  const Matrix3 rotation = orientation.normalized().toRotationMatrix();
  EulerAngles angles;
  angles.pitch = std::asin(std::clamp(-rotation(2, 0), -1.0, 1.0));
  angles.roll = std::atan2(rotation(2, 1), rotation(2, 2));
  angles.yaw = std::atan2(rotation(1, 0), rotation(0, 0));
  return angles;
}

double tiltAngle(const Quaternion& orientation) {
  const Vector3 body_up = orientation * Vector3::UnitZ();
  return std::acos(std::clamp(body_up.z(), -1.0, 1.0));
}

double wrapAngle(double angle) {
  double wrapped = std::fmod(angle + kPi, 2.0 * kPi);
  if (wrapped <= 0.0) wrapped += 2.0 * kPi;
  return wrapped - kPi;
}

bool allFinite(const Vector3& vector) { return vector.allFinite(); }
bool allFinite(const Quaternion& quaternion) { return quaternion.coeffs().allFinite(); }

}  // namespace bondline
