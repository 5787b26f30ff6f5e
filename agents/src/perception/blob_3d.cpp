#include "bondline/agents/perception/blob_3d.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "bondline/core/units.hpp"

namespace bondline::perception {

namespace {

// Mask pixels of the blob are looked for inside its ellipse scaled by this:
// the moments' ellipse runs through the boundary pixels' centres.
constexpr double kPaintRegionScale = 1.25;
// Refit gate in robust standard deviations of the distance to the plane.
constexpr double kGateSigmas = 3.5;
constexpr int kRefitIterations = 2;

// A point of the organised cloud kept as its exact ray and its measured depth.
struct RayPoint {
  float x_over_z;
  float y_over_z;
  float z;
  float inverse_z;
};

struct Plane {
  Vector3 normal;  // unit, toward the camera
  double offset;   // n . p + offset = 0; the camera's distance to the plane
  double distance(const RayPoint& point) const {
    return point.z * (normal.x() * point.x_over_z + normal.y() * point.y_over_z + normal.z()) + offset;
  }
};

// The blob's ellipse d^2 = [du dv] C^-1 [du dv]^T <= (2 scale)^2, row by row.
class Ellipse {
 public:
  explicit Ellipse(const ImageBlob& blob) : u0_(blob.u), v0_(blob.v) {
    double uu = blob.covariance_uu, uv = blob.covariance_uv, vv = blob.covariance_vv;
    const double determinant = uu * vv - uv * uv;
    if (!(determinant > 1e-9 * std::max(1.0, uu * vv)) || !(uu > 0.0) || !(vv > 0.0)) {
      uu = vv = 0.25 * blob.radius_px * blob.radius_px;  // degenerate moments: the blob's circle
      uv = 0.0;
    }
    const double inverse_determinant = 1.0 / (uu * vv - uv * uv);
    inverse_uu_ = vv * inverse_determinant;
    inverse_uv_ = -uv * inverse_determinant;
    inverse_vv_ = uu * inverse_determinant;
    sigma_u_ = std::sqrt(uu);
    sigma_v_ = std::sqrt(vv);
  }
  // Rows [first, last] the scaled ellipse covers.
  std::pair<int, int> rows(double scale, int height) const {
    const double half = 2.0 * scale * sigma_v_;
    return {std::max(0, static_cast<int>(std::ceil(v0_ - half))),
            std::min(height - 1, static_cast<int>(std::floor(v0_ + half)))};
  }
  // Columns [first, last] of row v inside the scaled ellipse; first > last when none.
  std::pair<int, int> columns(int v, double scale, int width) const {
    const double dv = v - v0_;
    const double limit = 4.0 * scale * scale;
    const double b = inverse_uv_ * dv;
    const double discriminant = b * b - inverse_uu_ * (inverse_vv_ * dv * dv - limit);
    if (discriminant < 0.0) return {1, 0};
    const double root = std::sqrt(discriminant);
    return {std::max(0, static_cast<int>(std::ceil(u0_ + (-b - root) / inverse_uu_))),
            std::min(width - 1, static_cast<int>(std::floor(u0_ + (-b + root) / inverse_uu_)))};
  }
  // Pixels inside: d <= 2 scale encloses 4 pi scale^2 sqrt(det C) (an upper bound when uv != 0).
  double area(double scale) const { return 4.0 * kPi * scale * scale * sigma_u_ * sigma_v_; }

 private:
  double u0_, v0_;
  double inverse_uu_, inverse_uv_, inverse_vv_;
  double sigma_u_, sigma_v_;
};

bool finite(double value) { return std::isfinite(value); }

std::string validate(const ImageBlob& blob, const MaskImage& mask, const DepthImage& depth,
                     const CameraIntrinsics& intrinsics) {
  if (!(intrinsics.fx > 0.0) || !(intrinsics.fy > 0.0) || !finite(intrinsics.fx) || !finite(intrinsics.fy) ||
      !finite(intrinsics.cx) || !finite(intrinsics.cy)) {
    return "intrinsics: fx and fy must be finite and > 0, cx and cy finite";
  }
  if (depth.width <= 0 || depth.height <= 0 ||
      depth.depth_m.size() != static_cast<std::size_t>(depth.width) * depth.height) {
    return "depth image " + std::to_string(depth.width) + "x" + std::to_string(depth.height) + " holds " +
           std::to_string(depth.depth_m.size()) + " values";
  }
  if (mask.width != depth.width || mask.height != depth.height ||
      mask.data.size() != static_cast<std::size_t>(mask.width) * mask.height) {
    return "mask " + std::to_string(mask.width) + "x" + std::to_string(mask.height) + " does not match depth " +
           std::to_string(depth.width) + "x" + std::to_string(depth.height);
  }
  if (!finite(blob.u) || !finite(blob.v) || !finite(blob.radius_px) || !finite(blob.covariance_uu) ||
      !finite(blob.covariance_uv) || !finite(blob.covariance_vv) || !(blob.radius_px > 0.0)) {
    return "blob: centre, radius and moments must be finite, radius > 0";
  }
  return {};
}

// Median of |distance| over `points`, as a Gaussian standard deviation.
double robustSigma(const std::vector<RayPoint>& points, const Plane& plane, std::vector<float>& scratch) {
  scratch.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) scratch[i] = static_cast<float>(std::abs(plane.distance(points[i])));
  auto middle = scratch.begin() + static_cast<std::ptrdiff_t>(scratch.size() / 2);
  std::nth_element(scratch.begin(), middle, scratch.end());
  return 1.4826 * *middle;
}

}  // namespace

struct Blob3dEstimator::Workspace {
  std::vector<RayPoint> points;      // plane region, depth valid, pixel-strided
  std::vector<RayPoint> subsample;   // what RANSAC sees
  std::vector<float> scratch;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud{new pcl::PointCloud<pcl::PointXYZ>};
  pcl::SACSegmentation<pcl::PointXYZ> segmentation;
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
};

Blob3dEstimator::Blob3dEstimator(const BlobPlaneParameters& parameters)
    : parameters_(parameters), workspace_(std::make_unique<Workspace>()) {
  // Failures come back as values; PCL's console would print them a second time.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  pcl::SACSegmentation<pcl::PointXYZ>& segmentation = workspace_->segmentation;
  segmentation.setModelType(pcl::SACMODEL_PLANE);
  segmentation.setMethodType(pcl::SAC_RANSAC);
  segmentation.setDistanceThreshold(parameters_.ransac_threshold_m);
  segmentation.setMaxIterations(std::max(1, parameters_.ransac_iterations));
  segmentation.setOptimizeCoefficients(false);  // refitted below, in inverse depth
}

Blob3dEstimator::~Blob3dEstimator() = default;
Blob3dEstimator::Blob3dEstimator(Blob3dEstimator&&) noexcept = default;
Blob3dEstimator& Blob3dEstimator::operator=(Blob3dEstimator&&) noexcept = default;

Result<Blob3d, PerceptionCode> Blob3dEstimator::estimate(const ImageBlob& blob, const MaskImage& mask,
                                                         const DepthImage& depth, const CameraIntrinsics& intrinsics) {
  if (std::string problem = validate(blob, mask, depth, intrinsics); !problem.empty()) {
    return failure(PerceptionCode::invalid_input, std::move(problem));
  }
  Workspace& work = *workspace_;
  const Ellipse ellipse(blob);
  const double inverse_fx = 1.0 / intrinsics.fx;
  const double inverse_fy = 1.0 / intrinsics.fy;

  // 1. The organised cloud's points in the plane region, thinned to the budget.
  const double region_scale = std::max(1.0, parameters_.region_scale);
  const double region_area = ellipse.area(region_scale);
  const int stride = region_area > parameters_.fit_max_points
                         ? static_cast<int>(std::ceil(std::sqrt(region_area / std::max(1, parameters_.fit_max_points))))
                         : 1;
  work.points.clear();
  const auto [first_row, last_row] = ellipse.rows(region_scale, depth.height);
  for (int v = first_row; v <= last_row; v += stride) {
    const auto [first_column, last_column] = ellipse.columns(v, region_scale, depth.width);
    const float y_over_z = static_cast<float>((v - intrinsics.cy) * inverse_fy);
    const float* row = depth.depth_m.data() + static_cast<std::size_t>(v) * depth.width;
    for (int u = first_column; u <= last_column; u += stride) {
      const float z = row[u];
      if (!(z > 0.0f) || !std::isfinite(z)) continue;
      work.points.push_back(RayPoint{static_cast<float>((u - intrinsics.cx) * inverse_fx), y_over_z, z, 1.0f / z});
    }
  }
  const int point_count = static_cast<int>(work.points.size());
  if (point_count < std::max(3, parameters_.min_points)) {
    return failure(PerceptionCode::insufficient_depth,
                   std::to_string(point_count) + " points with depth around the blob at (" +
                       std::to_string(blob.u) + ", " + std::to_string(blob.v) + "), need " +
                       std::to_string(parameters_.min_points));
  }

  // 2a. RANSAC on an even subsample.
  const int subsample_stride = (point_count + parameters_.ransac_max_points - 1) / std::max(1, parameters_.ransac_max_points);
  work.subsample.clear();
  for (int i = 0; i < point_count; i += std::max(1, subsample_stride)) work.subsample.push_back(work.points[i]);
  pcl::PointCloud<pcl::PointXYZ>& cloud = *work.cloud;
  cloud.resize(work.subsample.size());
  for (std::size_t i = 0; i < work.subsample.size(); ++i) {
    const RayPoint& point = work.subsample[i];
    cloud[i] = pcl::PointXYZ(point.x_over_z * point.z, point.y_over_z * point.z, point.z);
  }
  cloud.width = static_cast<std::uint32_t>(work.subsample.size());
  cloud.height = 1;
  cloud.is_dense = true;
  work.segmentation.setInputCloud(work.cloud);
  work.segmentation.segment(work.inliers, work.coefficients);
  if (work.inliers.indices.empty() || work.coefficients.values.size() != 4) {
    return failure(PerceptionCode::no_plane, "RANSAC found no plane among " +
                                                 std::to_string(work.subsample.size()) + " points");
  }
  Vector3 normal(work.coefficients.values[0], work.coefficients.values[1], work.coefficients.values[2]);
  const double normal_length = normal.norm();
  if (!(normal_length > 0.0)) return failure(PerceptionCode::no_plane, "RANSAC returned a null normal");
  Plane plane{normal / normal_length, work.coefficients.values[3] / normal_length};

  // 2b. Least squares in inverse depth on the points consistent with the plane.
  Vector3 inverse_depth_plane = Vector3::Zero();  // (a, b, c): 1/z = a x/z + b y/z + c
  int kept = 0;
  for (int iteration = 0; iteration < kRefitIterations; ++iteration) {
    const double gate = std::max(parameters_.ransac_threshold_m,
                                 kGateSigmas * robustSigma(work.subsample, plane, work.scratch));
    // Normal equations of 1/z = a x/z + b y/z + c, accumulated by hand: this
    // loop runs over every point twice per frame.
    double sxx = 0.0, sxy = 0.0, sx = 0.0, syy = 0.0, sy = 0.0, sxw = 0.0, syw = 0.0, sw = 0.0;
    kept = 0;
    const float nx = static_cast<float>(plane.normal.x()), ny = static_cast<float>(plane.normal.y());
    const float nz = static_cast<float>(plane.normal.z()), offset = static_cast<float>(plane.offset);
    const float gate_f = static_cast<float>(gate);
    for (const RayPoint& point : work.points) {
      const float distance = point.z * (nx * point.x_over_z + ny * point.y_over_z + nz) + offset;
      if (std::abs(distance) > gate_f) continue;
      const double x = point.x_over_z, y = point.y_over_z, w = point.inverse_z;
      sxx += x * x;
      sxy += x * y;
      sx += x;
      syy += y * y;
      sy += y;
      sxw += x * w;
      syw += y * w;
      sw += w;
      ++kept;
    }
    if (kept < 3) return failure(PerceptionCode::no_plane, "too few points near the RANSAC plane");
    Eigen::Matrix3d normal_matrix;
    normal_matrix << sxx, sxy, sx, sxy, syy, sy, sx, sy, static_cast<double>(kept);
    const Vector3 right_side(sxw, syw, sw);
    inverse_depth_plane = normal_matrix.ldlt().solve(right_side);
    const double length = inverse_depth_plane.norm();
    if (!(length > 0.0) || !allFinite(inverse_depth_plane)) {
      return failure(PerceptionCode::no_plane, "degenerate refit (points on a line?)");
    }
    // n . p + d = 0 with d = 1/|m| > 0 and n = -m/|m|, which faces the camera.
    plane = Plane{-inverse_depth_plane / length, 1.0 / length};
  }

  // 3. Area centroid of the blob's paint on the plane.
  Vector3 weighted_sum = Vector3::Zero();
  double weight_sum = 0.0;
  int paint_pixels = 0;
  const auto [first_paint_row, last_paint_row] = ellipse.rows(kPaintRegionScale, mask.height);
  for (int v = first_paint_row; v <= last_paint_row; ++v) {
    const auto [first_column, last_column] = ellipse.columns(v, kPaintRegionScale, mask.width);
    const double y_over_z = (v - intrinsics.cy) * inverse_fy;
    const std::uint8_t* row = mask.data.data() + static_cast<std::size_t>(v) * mask.width;
    for (int u = first_column; u <= last_column; ++u) {
      if (row[u] == 0) continue;
      const Vector3 ray((u - intrinsics.cx) * inverse_fx, y_over_z, 1.0);
      const double inverse_depth = inverse_depth_plane.dot(ray);
      if (!(inverse_depth > 0.0)) continue;
      const double z = 1.0 / inverse_depth;
      const double weight = z * z * z;  // the pixel's footprint on the plane
      weighted_sum += (weight * z) * ray;
      weight_sum += weight;
      ++paint_pixels;
    }
  }
  Blob3d result;
  result.image = blob;
  if (paint_pixels > 0) {
    result.position_m = weighted_sum / weight_sum;
  } else {
    // No mask pixel (a blob not from this mask): the ray through its centre.
    const Vector3 ray((blob.u - intrinsics.cx) * inverse_fx, (blob.v - intrinsics.cy) * inverse_fy, 1.0);
    const double inverse_depth = inverse_depth_plane.dot(ray);
    if (!(inverse_depth > 0.0)) return failure(PerceptionCode::no_plane, "the blob's ray misses the plane");
    result.position_m = ray / inverse_depth;
  }
  result.normal = plane.normal;
  result.plane_offset_m = plane.offset;
  result.points = point_count;
  result.paint_pixels = paint_pixels;
  result.inlier_ratio = static_cast<double>(kept) / point_count;
  result.ransac_inlier_ratio = static_cast<double>(work.inliers.indices.size()) / work.subsample.size();
  return result;
}

}  // namespace bondline::perception
