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

PerceptionResult<FrameDetections> BlobPipeline::process(const ColorImage& color, const DepthImage& depth,
                                                        const CameraIntrinsics& intrinsics) {
  using Result = PerceptionResult<FrameDetections>;
  if (color.width != depth.width || color.height != depth.height) {
    return Result::failure(PerceptionStatus::invalid_input, "colour " + sizeText(color.width, color.height) +
                                                                " and depth " + sizeText(depth.width, depth.height) +
                                                                " differ in size");
  }
  if (intrinsics.width != color.width || intrinsics.height != color.height) {
    return Result::failure(PerceptionStatus::invalid_input,
                           "intrinsics are for " + sizeText(intrinsics.width, intrinsics.height) + ", images are " +
                               sizeText(color.width, color.height));
  }
  FrameDetections frame;
  const WallClock::time_point start = WallClock::now();
  const PerceptionResult<bool> masked = detector_.computeMask(color, mask_);
  if (!masked.ok()) return Result::failure(masked.status, masked.message);
  const WallClock::time_point masked_at = WallClock::now();
  frame.image_blobs = detector_.findBlobs(mask_);
  const WallClock::time_point detected_at = WallClock::now();
  for (const ImageBlob& blob : frame.image_blobs) {
    PerceptionResult<Blob3d> blob_3d = estimator_.estimate(blob, mask_, depth, intrinsics);
    if (blob_3d.status == PerceptionStatus::invalid_input) return Result::failure(blob_3d.status, blob_3d.message);
    if (blob_3d.ok()) {
      frame.blobs.push_back(std::move(blob_3d.value));
    } else {
      ++frame.blobs_without_depth;
    }
  }
  const WallClock::time_point fitted_at = WallClock::now();
  const PerceptionResult<std::optional<TrackedBlob>> tracked = tracker_.update(frame.blobs);
  if (!tracked.ok()) return Result::failure(tracked.status, tracked.message);
  frame.tracked = tracked.value;
  const WallClock::time_point tracked_at = WallClock::now();
  frame.times.mask_ms = millisecondsBetween(start, masked_at);
  frame.times.blobs_ms = millisecondsBetween(masked_at, detected_at);
  frame.times.plane_ms = millisecondsBetween(detected_at, fitted_at);
  frame.times.tracker_ms = millisecondsBetween(fitted_at, tracked_at);
  frame.times.total_ms = millisecondsBetween(start, tracked_at);
  return Result::success(std::move(frame));
}

}  // namespace bondline::perception
