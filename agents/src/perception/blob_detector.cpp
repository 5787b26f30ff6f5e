#include "bondline/agents/perception/blob_detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "bondline/core/units.hpp"

namespace bondline::perception {

struct BlobDetector::OpenCvState {
  cv::Mat coarse_rgb;
  cv::Mat coarse_hsv;
  cv::Mat coarse_wrapped;
  cv::Mat coarse_mask;
  cv::Mat hsv;      // full size; regions convert into views of it
  cv::Mat wrapped;  // full size
  std::vector<cv::Rect> regions;
  std::vector<std::vector<cv::Point>> contours;
  cv::Ptr<cv::SimpleBlobDetector> simple_blob_detector;
  std::vector<cv::KeyPoint> keypoints;
};

namespace {

constexpr int kCoarseStep = 4;  // see computeMask

cv::Ptr<cv::SimpleBlobDetector> makeSimpleBlobDetector(const BlobDetectorParameters& parameters) {
  cv::SimpleBlobDetector::Params settings;
  // The mask is binary: one threshold level between 0 and 255 is enough, and
  // one level needs no repeatability across levels.
  settings.minThreshold = 127.0f;
  settings.maxThreshold = 128.0f;
  settings.thresholdStep = 10.0f;
  settings.minRepeatability = 1;
  settings.filterByColor = true;  // bright blobs: skips the holes' inner contours
  settings.blobColor = 255;
  settings.filterByArea = true;
  settings.minArea = static_cast<float>(parameters.min_area_px);
  settings.maxArea = static_cast<float>(parameters.max_area_px);
  settings.filterByInertia = true;
  settings.minInertiaRatio = static_cast<float>(parameters.min_inertia_ratio);
  settings.maxInertiaRatio = std::numeric_limits<float>::infinity();
  settings.filterByCircularity = false;  // a noisy boundary's perimeter says little
  settings.filterByConvexity = false;
  return cv::SimpleBlobDetector::create(settings);
}

// Ratio of the small to the large eigenvalue of a 2x2 covariance.
double inertiaRatio(double uu, double uv, double vv) {
  const double mean = 0.5 * (uu + vv);
  const double spread = std::sqrt(0.25 * (uu - vv) * (uu - vv) + uv * uv);
  const double large = mean + spread;
  return large > 0.0 ? (mean - spread) / large : 0.0;
}

cv::Mat wrap(const MaskImage& mask) {
  return cv::Mat(mask.height, mask.width, CV_8UC1, const_cast<std::uint8_t*>(mask.data.data()));
}

// HSV range test of `rgb` into `destination`. The scratch images have the
// same size as `rgb` (views into buffers kept between frames: no allocation).
void hsvRange(const cv::Mat& rgb, const BlobDetectorParameters& parameters, cv::Mat hsv, cv::Mat wrapped,
              cv::Mat destination) {
  cv::cvtColor(rgb, hsv, cv::COLOR_RGB2HSV);
  const HsvColor& low = parameters.hsv_low;
  const HsvColor& high = parameters.hsv_high;
  if (low.hue <= high.hue) {
    cv::inRange(hsv, cv::Scalar(low.hue, low.saturation, low.value),
                cv::Scalar(high.hue, high.saturation, high.value), destination);
    return;
  }
  // The range wraps through 180/0.
  cv::inRange(hsv, cv::Scalar(low.hue, low.saturation, low.value),
              cv::Scalar(180.0, high.saturation, high.value), destination);
  cv::inRange(hsv, cv::Scalar(0.0, low.saturation, low.value),
              cv::Scalar(high.hue, high.saturation, high.value), wrapped);
  cv::bitwise_or(destination, wrapped, destination);
}

}  // namespace


BlobDetector::BlobDetector(const BlobDetectorParameters& parameters)
    : parameters_(parameters), opencv_(std::make_unique<OpenCvState>()) {
  if (parameters_.method == BlobDetectionMethod::simple_blob_detector) {
    opencv_->simple_blob_detector = makeSimpleBlobDetector(parameters_);
  }
}

BlobDetector::~BlobDetector() = default;
BlobDetector::BlobDetector(BlobDetector&&) noexcept = default;
BlobDetector& BlobDetector::operator=(BlobDetector&&) noexcept = default;

Status<PerceptionCode> BlobDetector::computeMask(const ColorImage& image, MaskImage& mask) {
  const std::size_t pixels = static_cast<std::size_t>(std::max(image.width, 0)) * std::max(image.height, 0);
  if (image.width <= 0 || image.height <= 0 || image.rgb.size() != 3 * pixels) {
    return failure(PerceptionCode::invalid_input, "colour image " + std::to_string(image.width) + "x" +
                                                      std::to_string(image.height) + " holds " +
                                                      std::to_string(image.rgb.size()) + " bytes, expected 3 per pixel");
  }
  OpenCvState& cv_state = *opencv_;
  mask.width = image.width;
  mask.height = image.height;
  mask.data.assign(pixels, 0);
  // Wrapped, not copied: OpenCV reads the image's and writes the mask's buffer.
  const cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.rgb.data()));
  cv::Mat mask_view = wrap(mask);
  // Coarse to fine: the colour conversion is most of the mask's cost (0.85 ms
  // for the whole frame, measured), so the whole image is segmented at a
  // sixteenth of its pixels (every fourth row and column) to find where the
  // paint is, and only those regions, grown by a margin, at full resolution
  // (0.17 ms in all at 1.5 m). A blob must cover about 3x3 coarse pixels to be
  // seen: a radius of ~6 px, as the 0.125 m blob at 12 m.
  const int coarse_width = image.width / kCoarseStep;
  const int coarse_height = image.height / kCoarseStep;
  cv_state.regions.clear();
  if (coarse_width < 8 || coarse_height < 8) {
    cv_state.regions.emplace_back(0, 0, image.width, image.height);
  } else {
    cv::resize(rgb, cv_state.coarse_rgb, cv::Size(coarse_width, coarse_height), 0.0, 0.0, cv::INTER_NEAREST);
    cv_state.coarse_hsv.create(coarse_height, coarse_width, CV_8UC3);
    cv_state.coarse_wrapped.create(coarse_height, coarse_width, CV_8UC1);
    cv_state.coarse_mask.create(coarse_height, coarse_width, CV_8UC1);
    hsvRange(cv_state.coarse_rgb, parameters_, cv_state.coarse_hsv, cv_state.coarse_wrapped, cv_state.coarse_mask);
    cv::findContours(cv_state.coarse_mask, cv_state.contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    const cv::Rect image_rect(0, 0, image.width, image.height);
    for (const std::vector<cv::Point>& contour : cv_state.contours) {
      const cv::Rect coarse = cv::boundingRect(contour);
      if (coarse.area() * kCoarseStep * kCoarseStep < 0.5 * parameters_.min_area_px) continue;
      const int margin = 2 * kCoarseStep + std::max(coarse.width, coarse.height) * kCoarseStep / 4;
      const cv::Rect fine(coarse.x * kCoarseStep - margin, coarse.y * kCoarseStep - margin,
                          coarse.width * kCoarseStep + 2 * margin, coarse.height * kCoarseStep + 2 * margin);
      cv_state.regions.push_back(fine & image_rect);
    }
  }
  cv_state.hsv.create(image.height, image.width, CV_8UC3);
  cv_state.wrapped.create(image.height, image.width, CV_8UC1);
  for (const cv::Rect& region : cv_state.regions) {
    hsvRange(rgb(region), parameters_, cv_state.hsv(region), cv_state.wrapped(region), mask_view(region));
  }
  return {};
}

std::vector<ImageBlob> BlobDetector::findBlobs(const MaskImage& mask) {
  std::vector<ImageBlob> blobs;
  if (mask.width <= 0 || mask.height <= 0 ||
      mask.data.size() != static_cast<std::size_t>(mask.width) * mask.height) {
    return blobs;
  }
  const cv::Mat mask_view = wrap(mask);
  if (parameters_.method == BlobDetectionMethod::simple_blob_detector) {
    opencv_->simple_blob_detector->detect(mask_view, opencv_->keypoints);
    for (const cv::KeyPoint& keypoint : opencv_->keypoints) {
      ImageBlob blob;
      blob.u = keypoint.pt.x;
      blob.v = keypoint.pt.y;
      blob.radius_px = 0.5 * keypoint.size;
      blob.area_px = kPi * blob.radius_px * blob.radius_px;
      blob.covariance_uu = blob.covariance_vv = 0.25 * blob.radius_px * blob.radius_px;
      blobs.push_back(blob);
    }
  } else {
    // The source mask is not modified (OpenCV >= 3.2).
    cv::findContours(mask_view, opencv_->contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    for (const std::vector<cv::Point>& contour : opencv_->contours) {
      const cv::Moments moments = cv::moments(contour);
      const double area = moments.m00;
      if (area < parameters_.min_area_px || area > parameters_.max_area_px) continue;
      ImageBlob blob;
      blob.u = moments.m10 / area;
      blob.v = moments.m01 / area;
      blob.area_px = area;
      blob.radius_px = std::sqrt(area / kPi);
      blob.covariance_uu = moments.mu20 / area;
      blob.covariance_uv = moments.mu11 / area;
      blob.covariance_vv = moments.mu02 / area;
      if (inertiaRatio(blob.covariance_uu, blob.covariance_uv, blob.covariance_vv) < parameters_.min_inertia_ratio) {
        continue;
      }
      blobs.push_back(blob);
    }
  }
  std::sort(blobs.begin(), blobs.end(), [](const ImageBlob& a, const ImageBlob& b) { return a.area_px > b.area_px; });
  if (blobs.size() > static_cast<std::size_t>(std::max(parameters_.max_blobs, 0))) {
    blobs.resize(static_cast<std::size_t>(std::max(parameters_.max_blobs, 0)));
  }
  return blobs;
}

Result<std::vector<ImageBlob>, PerceptionCode> BlobDetector::detect(const ColorImage& image, MaskImage& mask) {
  if (Status<PerceptionCode> masked = computeMask(image, mask); !masked) return masked;
  return findBlobs(mask);
}

}  // namespace bondline::perception
