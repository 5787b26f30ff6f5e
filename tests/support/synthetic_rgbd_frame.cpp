#include "support/synthetic_rgbd_frame.hpp"

#include <algorithm>
#include <cmath>

#include "bondline/core/random.hpp"

namespace bondline::testing {

Vector3 tiltedNormal(double about_x, double about_y) {
  const Eigen::AngleAxisd turn_x(about_x, Vector3::UnitX());
  const Eigen::AngleAxisd turn_y(about_y, Vector3::UnitY());
  return (turn_y * turn_x * (-Vector3::UnitZ())).normalized();
}

Vector3 discCenterOnPlane(const SyntheticScene& scene, std::size_t disc) {
  const Vector3 normal = scene.plane_normal.normalized();
  const Vector3 on_plane = scene.discs.front().center_m;
  const Vector3 center = scene.discs[disc].center_m;
  return center - normal.dot(center - on_plane) * normal;
}

namespace {

std::uint8_t toByte(double value) { return static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L)); }

}  // namespace

RgbdFrame renderSyntheticFrame(const SyntheticScene& scene) {
  const CameraIntrinsics& camera = scene.intrinsics;
  RgbdFrame frame;
  frame.intrinsics = camera;
  frame.color.width = frame.depth.width = camera.width;
  frame.color.height = frame.depth.height = camera.height;
  frame.color.stamp_s = frame.depth.stamp_s = scene.stamp_s;
  frame.color.rgb.assign(static_cast<std::size_t>(camera.width) * camera.height * 3, 0);
  frame.depth.depth_m.assign(static_cast<std::size_t>(camera.width) * camera.height, 0.0f);

  const Vector3 normal = scene.plane_normal.normalized();
  const double plane_offset = normal.dot(scene.discs.front().center_m);  // n . p = offset on the plane
  std::vector<Vector3> centers;
  for (std::size_t i = 0; i < scene.discs.size(); ++i) centers.push_back(discCenterOnPlane(scene, i));
  // Depth along z of the plane point seen along `ray` (ray z = 1); <= 0: none.
  const auto depthAlong = [&](const Vector3& ray) {
    const double along = normal.dot(ray);
    return std::abs(along) < 1e-12 ? -1.0 : plane_offset / along;
  };
  // 0: surface, 1: paint, 2: highlight.
  const auto material = [&](const Vector3& point) {
    for (std::size_t i = 0; i < centers.size(); ++i) {
      const double distance = (point - centers[i]).norm();
      if (distance <= scene.discs[i].highlight_radius_m) return 2;
      if (distance <= scene.discs[i].radius_m) return 1;
    }
    return 0;
  };
  constexpr double kHighlight = 255.0;

  RandomStream color_noise(scene.seed, "synthetic-rgbd-colour");
  RandomStream depth_noise(scene.seed, "synthetic-rgbd-depth");
  constexpr double kSubsample[2] = {-0.25, 0.25};
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      double paint_share = 0.0;
      double highlight_share = 0.0;
      bool surface_seen = false;
      for (const double dv : kSubsample) {
        for (const double du : kSubsample) {
          const Vector3 ray((u + du - camera.cx) / camera.fx, (v + dv - camera.cy) / camera.fy, 1.0);
          const double z = depthAlong(ray);
          if (z <= 0.0) continue;
          surface_seen = true;
          const int seen = material(z * ray);
          if (seen == 1) paint_share += 0.25;
          if (seen == 2) highlight_share += 0.25;
        }
      }
      std::uint8_t* pixel = frame.color.pixel(u, v);
      for (int channel = 0; channel < 3; ++channel) {
        const double base = surface_seen ? paint_share * scene.paint_rgb[channel] + highlight_share * kHighlight +
                                               (1.0 - paint_share - highlight_share) * scene.surface_rgb[channel]
                                         : 0.0;
        pixel[channel] = toByte(scene.lighting * base + color_noise.gaussian(scene.color_noise));
      }
      const Vector3 ray((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0);
      const double z = depthAlong(ray);
      const double noisy = z + depth_noise.gaussian(scene.depth_noise_coefficient * z * z);
      const bool hole = depth_noise.uniform(0.0, 1.0) < scene.hole_probability;
      const bool in_range = z >= scene.min_range_m && z <= scene.max_range_m;
      frame.depth.at(u, v) = (!hole && in_range && noisy > 0.0) ? static_cast<float>(noisy) : 0.0f;
    }
  }
  // Truth: the camera at the origin of whatever frame the caller puts it in.
  frame.camera_in_world = Pose{};
  return frame;
}

}  // namespace bondline::testing
