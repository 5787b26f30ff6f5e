#pragma once
// A detected image blob in 3-D: where it lies on the surface and which way
// the surface faces, in the camera optical frame (x right, y down, z forward).
//
// 1. Points: the organised point cloud (the depth image back-projected
//    through the pinhole) inside the blob's ellipse scaled by region_scale.
// 2. Plane: PCL RANSAC (SACSegmentation, SACMODEL_PLANE, 1 cm threshold) on
//    an even subsample finds the surface and rejects points off it (another
//    surface, edges, outliers). The points within max(threshold, 3.5 robust
//    sigma) of it are then refitted by least squares in inverse depth:
//    1/z = a x/z + b y/z + c is linear in the exact pixel coordinates, and
//    with depth noise growing as z^2 (stereo: constant disparity noise) its
//    noise is the same for every point, so the fit is unbiased. An orthogonal
//    fit (PCA) is not: noise along the rays tilts it by degrees at 2 m.
// 3. Position: the area centroid of the blob's paint on that plane. Each mask
//    pixel of the blob is intersected with the plane and weighted by its
//    footprint (proportional to z^3 on a plane); an unweighted mean of the
//    points favours the near half of a tilted blob (8 mm at 45 deg, 1 m).
//    The plane's depth comes from thousands of points, so per-pixel depth
//    noise averages out and pixels without depth still count.
// The normal points toward the camera.
#include <memory>

#include "bondline/agents/perception/blob_detector.hpp"
#include "bondline/agents/perception/perception_status.hpp"
#include "bondline/core/frames.hpp"
#include "bondline/agents/perception/perception_parameters.hpp"
#include "bondline/core/rgbd_image.hpp"

namespace bondline::perception {

struct Blob3d {
  ImageBlob image;
  Vector3 position_m = Vector3::Zero();  // camera optical frame
  Vector3 normal = -Vector3::UnitZ();    // unit, toward the camera
  double plane_offset_m = 0.0;           // distance from the camera to the plane
  int points = 0;                        // points with depth in the plane region (after the pixel stride)
  int paint_pixels = 0;                  // mask pixels averaged for the position
  double inlier_ratio = 0.0;             // share of `points` kept by the refit's gate
  double ransac_inlier_ratio = 0.0;      // share of the subsample within the RANSAC threshold
};

class Blob3dEstimator {
 public:
  explicit Blob3dEstimator(const BlobPlaneParameters& parameters);
  ~Blob3dEstimator();
  Blob3dEstimator(Blob3dEstimator&&) noexcept;
  Blob3dEstimator& operator=(Blob3dEstimator&&) noexcept;

  // `mask` is the detector's mask of the same frame; depth is aligned to it.
  Result<Blob3d, PerceptionCode> estimate(const ImageBlob& blob, const MaskImage& mask, const DepthImage& depth,
                                          const CameraIntrinsics& intrinsics);

  const BlobPlaneParameters& parameters() const { return parameters_; }

 private:
  struct Workspace;
  BlobPlaneParameters parameters_;
  std::unique_ptr<Workspace> workspace_;
};

}  // namespace bondline::perception
