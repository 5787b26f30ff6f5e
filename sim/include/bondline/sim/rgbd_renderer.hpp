#pragma once
// A RealSense-D435-like RGB-D camera rendered from the static scene (bridge
// boxes, ground) and the paint on it. A pure function of the scene, the paint,
// the camera pose and the renderer's own seeded noise stream: tests and the
// perception agent's tests use it without an ODE world.
//
// How: the scene is a few planar faces, so instead of casting a ray per pixel
// against every box, each front-facing face is rasterised row by row: along a
// pixel row the inverse depth of a plane is affine in the column, and the
// face's rectangle bounds are linear inequalities in it after multiplying by
// the inverse depth, so each row's covered span is found in closed form and
// filled with a z-test on inverse depth (no division per pixel, no polygon
// clipping at the near plane). Shading per face is constant under a
// directional light, so an unpainted pixel is a table lookup plus noise;
// only pixels inside a face's painted rectangle look up the paint map.
// Noise comes from Gaussian tables (quantiles of N(0, 1), rescaled to unit
// variance) indexed by a fast generator seeded from the renderer's stream.
// Not modelled: shadows, the vehicles themselves, lens distortion, motion blur,
// the D435's depth quantisation (output is float metres).
#include <array>
#include <cstdint>
#include <vector>

#include "bondline/core/camera_parameters.hpp"
#include "bondline/core/rgbd_image.hpp"
#include "bondline/core/world_parameters.hpp"
#include "bondline/sim/paint_map.hpp"
#include "bondline/sim/scene_raycaster.hpp"

namespace bondline::sim {

class RgbdRenderer {
 public:
  RgbdRenderer(const WorldParameters& world, const CameraParameters& camera, std::uint64_t seed);

  // `camera_in_world` is the optical frame (x right, y down, z forward); pixel
  // (x, y) looks along ((x - cx) / fx, (y - cy) / fy, 1), integer coordinates
  // at pixel centres as in OpenCV. A paint map of another scene is a
  // programming error (std::invalid_argument). The
  // output buffers are resized only when their size differs, so a caller that
  // keeps its images renders without allocating.
  void renderColor(const PaintMap& paint, const Pose& camera_in_world, double stamp_s, ColorImage& out);
  // Depth along the optical axis of the painted surface (the resin film's
  // thickness included), with noise sigma = coefficient * z^2; 0 where the
  // ray meets nothing, outside [min_range, max_range] or at grazing angles.
  void renderDepth(const PaintMap& paint, const Pose& camera_in_world, double stamp_s, DepthImage& out);
  // Both from one pose (one rasterisation), stamped alike.
  void render(const PaintMap& paint, const Pose& camera_in_world, double stamp_s, RgbdFrame& out);

  const CameraParameters& camera() const { return camera_; }
  const SceneRaycaster& scene() const { return scene_; }

  static constexpr std::uint16_t kSky = 0xFFFF;
  static constexpr std::uint16_t kGround = 0;  // surface 0; bridge face i is surface i + 1

 private:
  // One surface (the ground or a box face) as seen from the current pose:
  // every per-pixel quantity is affine in the pixel coordinates (x, y).
  struct SurfaceView {
    bool front_facing = false;
    double plane_offset = 0.0;                 // d_c: camera-frame plane n . X = d_c (negative when facing)
    std::array<double, 3> inverse_depth{};     // 1/z = a x + b y + c
    std::array<double, 3> ray_dot_u{};         // u_c . r, r = ((x - cx)/fx, (y - cy)/fy, 1)
    std::array<double, 3> ray_dot_v{};
    double offset_u = 0.0;                     // u . (camera - face centre)
    double offset_v = 0.0;
  };

  // A rectangle in a face's coordinates.
  struct FaceRectangle {
    double min_u, max_u, min_v, max_v;
  };

  void rasterise(const Pose& camera_in_world);
  void prepareSurfaces(const Pose& camera_in_world);
  // The columns of row y where the surface is in front of the camera (and,
  // given a rectangle, where the ray meets the face inside it): false if none.
  bool rowSpan(const SurfaceView& view, int y, const FaceRectangle* rectangle, int& first, int& last) const;
  void rasteriseSurface(std::uint16_t surface, const FaceRectangle* rectangle);
  void shadeColor(const PaintMap& paint, ColorImage& out);
  void measureDepth(const PaintMap& paint, DepthImage& out);
  FacePoint facePointAt(const SurfaceView& view, double x, double y, double inverse_depth) const;
  void checkPaint(const PaintMap& paint) const;  // throws std::invalid_argument for another scene's map

  CameraParameters camera_;
  CameraIntrinsics intrinsics_;
  SceneRaycaster scene_;
  std::uint64_t noise_state_ = 0;

  std::vector<Vector3> surface_albedo_;   // linear, per surface
  std::vector<double> surface_shading_;   // lighting level * (ambient + diffuse * cos)
  std::vector<std::array<std::int32_t, 3>> surface_srgb_;  // shaded albedo, 8-bit fixed point (see .cpp)
  std::vector<SurfaceView> views_;
  std::array<std::int32_t, 3> sky_srgb_{};
  double cos_grazing_squared_ = 0.0;

  std::vector<float> inverse_depth_;      // per pixel; 0 = nothing hit
  std::vector<std::uint16_t> surface_;    // per pixel
  std::vector<float> column_ray_;         // (x - cx) / fx
  std::vector<float> row_ray_;            // (y - cy) / fy
  std::vector<float> unit_gaussian_;      // table, unit variance
  std::vector<std::int16_t> color_noise_;  // table, 8-bit levels in fixed point
  std::vector<std::uint8_t> to_byte_;      // fixed point to rounded, clamped byte
  std::vector<std::int32_t> linear_to_srgb_fixed_;  // table over linear [0, 1]
  std::vector<float> plane_offset_;
};

}  // namespace bondline::sim
