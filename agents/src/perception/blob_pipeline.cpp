#include "bondline/agents/perception/blob_pipeline.hpp"

#include <chrono>
#include <string>

namespace bondline::perception {

namespace {

using WallClock = std::chrono::steady_clock;

double millisecondsBetween(WallClock::time_point start, WallClock::time_point end) {
  return std::chrono::duration<double, std::milli>(end - start).count();
}

std::string sizeText(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

}  // namespace

BlobPipeline::BlobPipeline(const PerceptionParameters& parameters)
    : detector_(parameters.detector), estimator_(parameters.plane), tracker_(parameters.tracker) {}

Result<FrameDetections, PerceptionCode> BlobPipeline::process(const ColorImage& color, const DepthImage& depth,
                                                              const CameraIntrinsics& intrinsics) {
  if (color.width != depth.width || color.height != depth.height) {
    return failure(PerceptionCode::invalid_input, "colour " + sizeText(color.width, color.height) +
                                                      " and depth " + sizeText(depth.width, depth.height) +
                                                      " differ in size");
  }
  if (intrinsics.width != color.width || intrinsics.height != color.height) {
    return failure(PerceptionCode::invalid_input,
                   "intrinsics are for " + sizeText(intrinsics.width, intrinsics.height) + ", images are " +
                       sizeText(color.width, color.height));
  }
  FrameDetections frame;
  const WallClock::time_point start = WallClock::now();
  if (Status<PerceptionCode> masked = detector_.computeMask(color, mask_); !masked) return masked;
  const WallClock::time_point masked_at = WallClock::now();
  frame.image_blobs = detector_.findBlobs(mask_);
  const WallClock::time_point detected_at = WallClock::now();
  for (const ImageBlob& blob : frame.image_blobs) {
    Result<Blob3d, PerceptionCode> blob_3d = estimator_.estimate(blob, mask_, depth, intrinsics);
    if (blob_3d.code() == PerceptionCode::invalid_input) return blob_3d.status();
    if (blob_3d.ok()) {
      frame.blobs.push_back(std::move(blob_3d.value()));
    } else {
      ++frame.blobs_without_depth;
    }
  }
  const WallClock::time_point fitted_at = WallClock::now();
  const Result<std::optional<TrackedBlob>, PerceptionCode> tracked = tracker_.update(frame.blobs);
  if (!tracked.ok()) return tracked.status();
  frame.tracked = tracked.value();
  const WallClock::time_point tracked_at = WallClock::now();
  frame.times.mask_ms = millisecondsBetween(start, masked_at);
  frame.times.blobs_ms = millisecondsBetween(masked_at, detected_at);
  frame.times.plane_ms = millisecondsBetween(detected_at, fitted_at);
  frame.times.tracker_ms = millisecondsBetween(fitted_at, tracked_at);
  frame.times.total_ms = millisecondsBetween(start, tracked_at);
  return frame;
}

}  // namespace bondline::perception
