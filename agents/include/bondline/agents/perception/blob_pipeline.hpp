#pragma once
// One synchronised colour-depth pair through the detector end of Figure 6:
// colour mask -> blobs -> 3-D blobs (plane fit) -> pose tracker. The result
// carries the stage times (wall clock, for reports only: nothing depends on them).
#include <optional>
#include <vector>

#include "bondline/agents/perception/blob_3d.hpp"
#include "bondline/agents/perception/blob_detector.hpp"
#include "bondline/agents/perception/perception_status.hpp"
#include "bondline/agents/perception/pose_tracker.hpp"
#include "bondline/agents/perception/perception_parameters.hpp"
#include "bondline/core/rgbd_image.hpp"

namespace bondline::perception {

struct StageTimes {
  double mask_ms = 0.0;
  double blobs_ms = 0.0;
  double plane_ms = 0.0;    // every blob's 3-D estimate
  double tracker_ms = 0.0;
  double total_ms = 0.0;
};

struct FrameDetections {
  std::vector<ImageBlob> image_blobs;   // largest first
  std::vector<Blob3d> blobs;            // those with a 3-D pose, largest first
  int blobs_without_depth = 0;          // image blobs whose 3-D estimate failed
  std::optional<TrackedBlob> tracked;   // the tracker's current blob
  StageTimes times;
};

class BlobPipeline {
 public:
  explicit BlobPipeline(const PerceptionParameters& parameters);

  // Colour, depth and intrinsics must agree in size; a mismatch is rejected
  // before any stage runs, and the tracker does not count the frame.
  Result<FrameDetections, PerceptionCode> process(const ColorImage& color, const DepthImage& depth,
                                                  const CameraIntrinsics& intrinsics);

  const MaskImage& mask() const { return mask_; }
  const PoseTracker& tracker() const { return tracker_; }
  void resetTracker() { tracker_.reset(); }

 private:
  BlobDetector detector_;
  Blob3dEstimator estimator_;
  PoseTracker tracker_;
  MaskImage mask_;
};

}  // namespace bondline::perception
