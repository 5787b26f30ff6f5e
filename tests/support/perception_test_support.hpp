#pragma once
// Shared by the perception tests: run the detector end on a synthetic frame,
// and angle between unit vectors.
#include <cmath>
#include <vector>

#include "bondline/agents/perception/blob_pipeline.hpp"
#include "bondline/core/units.hpp"
#include "support/synthetic_rgbd_frame.hpp"

namespace bondline::testing {

inline double angleDegrees(const Vector3& a, const Vector3& b) {
  return radiansToDegrees(std::atan2(a.cross(b).norm(), a.dot(b)));
}

inline perception::FrameDetections detectOnce(const RgbdFrame& frame,
                                              const PerceptionParameters& parameters = PerceptionParameters{}) {
  perception::BlobPipeline pipeline(parameters);
  auto result = pipeline.process(frame.color, frame.depth, frame.intrinsics);
  return result.ok() ? result.value() : perception::FrameDetections{};
}

}  // namespace bondline::testing
