#pragma once
// Finds paint blobs in a colour image: HSV segmentation into a binary mask,
// then blob detection on the mask (there it costs a few hundredths of a
// millisecond; OpenCV's SimpleBlobDetector on the raw image ~10-14 ms, since
// it thresholds and traces contours at many grey levels). The mask is made
// coarse to fine: the whole image at every fourth row and column, then full
// resolution around what was found (the colour conversion is the cost).
//
// Two detectors on the mask, chosen by BlobDetectorParameters::method:
// - contours (default): external contours and their moments: true area,
//   centroid and the second moments, i.e. the blob's ellipse, which the 3-D
//   stage samples. Same accuracy as SimpleBlobDetector on plain blobs, 40 %
//   cheaper, and it keeps a blob whose centre is not paint-coloured (a
//   specular highlight), which SimpleBlobDetector drops: it tests the mask at
//   the centre to tell blobs from holes (docs/BENCHMARKS.md, Perception).
// - simple_blob_detector: OpenCV's SimpleBlobDetector, one threshold level.
//   It returns a centre and a diameter only, so area and ellipse are those of
//   the circle.
// Blobs come largest first. OpenCV stays inside the .cpp.
#include <cstdint>
#include <memory>
#include <vector>

#include "bondline/agents/perception/perception_status.hpp"
#include "bondline/agents/perception/perception_parameters.hpp"
#include "bondline/core/rgbd_image.hpp"

namespace bondline::perception {

// 255 where the colour is inside the HSV range, 0 elsewhere; row-major.
// Exact (full resolution) around every paint region the coarse pass found.
struct MaskImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> data;

  std::uint8_t at(int u, int v) const { return data[static_cast<std::size_t>(v) * width + u]; }
};

// A blob in pixel coordinates (pixel centres at integers, as OpenCV and ROS).
struct ImageBlob {
  double u = 0.0;          // centroid, px
  double v = 0.0;
  double radius_px = 0.0;  // radius of the disc of the same area
  double area_px = 0.0;    // px^2
  // Central second moments of the blob's area, px^2. A uniform ellipse's
  // boundary lies at Mahalanobis distance 2 under this covariance.
  double covariance_uu = 0.0;
  double covariance_uv = 0.0;
  double covariance_vv = 0.0;
};

class BlobDetector {
 public:
  explicit BlobDetector(const BlobDetectorParameters& parameters);
  ~BlobDetector();
  BlobDetector(BlobDetector&&) noexcept;
  BlobDetector& operator=(BlobDetector&&) noexcept;

  // Both steps; `mask` is reused between frames (no allocation once sized).
  Result<std::vector<ImageBlob>, PerceptionCode> detect(const ColorImage& image, MaskImage& mask);

  // The steps on their own (the benchmark times them apart).
  Status<PerceptionCode> computeMask(const ColorImage& image, MaskImage& mask);
  std::vector<ImageBlob> findBlobs(const MaskImage& mask);

  const BlobDetectorParameters& parameters() const { return parameters_; }

 private:
  struct OpenCvState;
  BlobDetectorParameters parameters_;
  std::unique_ptr<OpenCvState> opencv_;
};

}  // namespace bondline::perception
