#pragma once
// Synthetic RGB-D frames of known truth for the perception tests: an endless
// plane (the surface) at a given distance and tilt, painted discs on it,
// uniform lighting, seeded colour noise, and depth with RealSense-like noise
// (standard deviation c z^2) and random holes. Pixel centres are at integer
// coordinates: pixel (u, v) looks along ((u - cx)/fx, (v - cy)/fy, 1).
// Colour is 2x2 supersampled, so a disc's edge pixels are blended.
#include <array>
#include <cstdint>
#include <vector>

#include "bondline/core/frames.hpp"
#include "bondline/core/rgbd_image.hpp"

namespace bondline::testing {

struct SyntheticDisc {
  Vector3 center_m = Vector3(0.0, 0.0, 1.5);  // camera optical frame; moved onto the plane
  double radius_m = 0.125;
  double highlight_radius_m = 0.0;  // a white specular spot at the centre (not paint-coloured)
};

struct SyntheticScene {
  CameraIntrinsics intrinsics;
  // The plane passes through the first disc's centre with this normal
  // (toward the camera). Further discs lie on the same plane.
  std::vector<SyntheticDisc> discs{SyntheticDisc{}};
  Vector3 plane_normal = -Vector3::UnitZ();
  std::array<std::uint8_t, 3> paint_rgb{255, 103, 0};     // safety orange
  std::array<std::uint8_t, 3> surface_rgb{150, 150, 145};  // concrete
  double lighting = 1.0;                  // multiplies the colours (1 = as given)
  double color_noise = 2.0;               // standard deviation, 8-bit units
  double depth_noise_coefficient = 0.01;  // sigma = c z^2, 1/m
  double hole_probability = 0.02;         // depth pixels with no data
  double min_range_m = 0.3;
  double max_range_m = 10.0;
  std::uint64_t seed = 1;
  double stamp_s = 0.0;
};

// A unit normal facing the camera (-z) turned by `about_x` then `about_y` (rad).
Vector3 tiltedNormal(double about_x, double about_y);

// Centre of disc i moved onto the plane along the plane normal: the truth.
Vector3 discCenterOnPlane(const SyntheticScene& scene, std::size_t disc);

RgbdFrame renderSyntheticFrame(const SyntheticScene& scene);

}  // namespace bondline::testing
