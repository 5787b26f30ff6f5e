#pragma once
// Camera images as plain data, shared by the simulated camera (sim/) and the
// detection pipeline (agents/perception/). No OpenCV here: this header is
// included widely, and OpenCV's headers are heavy; perception wraps these
// buffers in cv::Mat without copying.
#include <cstdint>
#include <vector>

#include "bondline/core/frames.hpp"

namespace bondline {

// Pinhole intrinsics of an undistorted camera, in pixels. Optical frame per
// REP-103: x right, y down, z forward.
struct CameraIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 615.0;
  double fy = 615.0;
  double cx = 320.0;
  double cy = 240.0;
};

// 8-bit sRGB, row-major, 3 bytes per pixel in R, G, B order.
struct ColorImage {
  double stamp_s = 0.0;  // exposure time, simulation clock
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3

  std::uint8_t* pixel(int u, int v) { return rgb.data() + 3 * (static_cast<std::size_t>(v) * width + u); }
  const std::uint8_t* pixel(int u, int v) const {
    return rgb.data() + 3 * (static_cast<std::size_t>(v) * width + u);
  }
};

// Depth along the optical axis (z, not ray length) in metres, aligned to the
// colour image pixel for pixel. 0 means no data (hole, out of range).
struct DepthImage {
  double stamp_s = 0.0;
  int width = 0;
  int height = 0;
  std::vector<float> depth_m;  // width * height

  float at(int u, int v) const { return depth_m[static_cast<std::size_t>(v) * width + u]; }
  float& at(int u, int v) { return depth_m[static_cast<std::size_t>(v) * width + u]; }
};

// One exposure of an RGB-D camera. `camera_in_world` is where the camera
// really was (truth, for reports); an agent uses its own odometry instead.
struct RgbdFrame {
  CameraIntrinsics intrinsics;
  ColorImage color;
  DepthImage depth;
  Pose camera_in_world;
};

}  // namespace bondline
