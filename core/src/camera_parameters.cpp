#include "bondline/core/camera_parameters.hpp"

#include <cmath>

#include "bondline/core/units.hpp"
#include "bondline/core/parameter_loaders.hpp"

namespace bondline {

Quaternion mountToOpticalRotation() {
  // Columns: the optical axes written in the mount frame.
  Matrix3 rotation;
  rotation << 0.0, 0.0, 1.0,  //
      -1.0, 0.0, 0.0,         //
      0.0, -1.0, 0.0;
  return Quaternion(rotation);
}

Pose CameraParameters::opticalInBody() const {
  const Quaternion mount = quaternionFromEuler(mount_rpy.x(), mount_rpy.y(), mount_rpy.z());
  return Pose{mount_position, (mount * mountToOpticalRotation()).normalized()};
}

namespace loaders {

CameraParameters readCamera(ParameterReader reader) {
  const CameraParameters d;
  CameraParameters c;
  c.mount_position = reader.vector3("position", NumberRule{"m", {}, {}, -5.0, 5.0, {}, "camera mount in the body frame"},
                                    d.mount_position);
  c.mount_rpy = reader.vector3(
      "rpy", NumberRule{"rad", {}, {}, -kPi, kPi, {}, "roll, pitch, yaw of the mount; zero looks along body +x"},
      d.mount_rpy);
  CameraIntrinsics& k = c.intrinsics;
  k.width = reader.integer("width", NumberRule{"px", 640, {}, 16, 4096, {}, "image width"});
  k.height = reader.integer("height", NumberRule{"px", 480, {}, 16, 4096, {}, "image height"});
  k.fx = reader.number("fx", positive("px", d.intrinsics.fx, "focal length along x"));
  k.fy = reader.number("fy", positive("px", d.intrinsics.fy, "focal length along y"));
  k.cx = reader.number("cx", anyNumber("px", d.intrinsics.cx, "principal point x (from the left edge)"));
  k.cy = reader.number("cy", anyNumber("px", d.intrinsics.cy, "principal point y (from the top edge)"));
  if (k.cx < 0.0 || k.cx > k.width) reader.fail("cx", "must lie within the image width");
  if (k.cy < 0.0 || k.cy > k.height) reader.fail("cy", "must lie within the image height");
  c.rate_hz = reader.number("rate_hz", between("Hz", d.rate_hz, 1.0, 120.0, "frame rate of both streams"));
  c.depth_time_offset_s = reader.number(
      "depth_time_offset_s", between("s", d.depth_time_offset_s, -0.1, 0.1, "depth exposure after colour"));
  if (std::fabs(c.depth_time_offset_s) >= 0.5 / c.rate_hz) {
    reader.fail("depth_time_offset_s", "must be less than half a frame period");
  }
  c.depth_noise_coefficient = reader.number(
      "depth_noise_coefficient",
      nonNegative("1/m", d.depth_noise_coefficient, "depth noise sigma = this * z^2 (0.01: 2 % at 2 m)"));
  c.min_range = reader.number("min_range", positive("m", d.min_range, "nearest measurable depth"));
  c.max_range = reader.number("max_range", positive("m", d.max_range, "farthest measurable depth"));
  if (c.min_range >= c.max_range) reader.fail("min_range", "must be < max_range");
  c.grazing_hole_angle = reader.number(
      "grazing_hole_angle",
      NumberRule{"rad", d.grazing_hole_angle, 0.0, {}, kPi / 2.0, {}, "incidence angle beyond which depth is a hole"});
  c.color_noise =
      reader.number("color_noise", between("levels", d.color_noise, 0.0, 32.0, "colour noise per channel (8-bit)"));
  {
    ParameterReader light = reader.section("lighting", false, "one directional light plus ambient");
    const LightingParameters& dl = d.lighting;
    const Vector3 direction = light.vector3(
        "direction_to_light", NumberRule{"", {}, {}, -1e3, 1e3, {}, "world direction towards the light (normalised)"},
        dl.direction_to_light);
    if (direction.norm() < 1e-6) {
      light.fail("direction_to_light", "must not be the zero vector");
    } else {
      c.lighting.direction_to_light = direction.normalized();
    }
    c.lighting.diffuse = light.number("diffuse", between("", dl.diffuse, 0.0, 4.0, "directional light on a facing surface"));
    c.lighting.ambient = light.number("ambient", between("", dl.ambient, 0.0, 4.0, "light reaching every surface"));
    c.lighting.level = light.number("level", between("", dl.level, 0.0, 10.0, "multiplies diffuse and ambient"));
    c.lighting.sky_color = light.vector3(
        "sky_color", NumberRule{"", {}, {}, 0.0, 1.0, {}, "linear RGB where nothing is hit"}, dl.sky_color);
  }
  return c;
}

}  // namespace loaders
}  // namespace bondline
