#pragma once
// `bondline detect` over a recording: one BlobPipeline for every frame, so its
// buffers and OpenCV's and PCL's state are made on the first frame (cold) and
// reused from the second on (warm), as in the pipeline benchmark
// (bench/perception_bench.cpp). Reading and decoding the PNGs, and copying
// each frame into the buffers the pipeline reads, is timed apart (read_ms),
// off the detection clock.
//
// Output, one JSON object per line: a line per frame in order,
//   {"frame", "color", "depth", "blobs": [...as the single-frame form...],
//    "time_ms", "cpu_ms", "stages_ms": {"mask", "blobs", "plane", "tracker"},
//    "read_ms", "warm"}
// then one summary line,
//   {"summary": {"frames", "frames_with_blobs", "cold_ms", "cold_cpu_ms",
//    "warm_frames", "warm_median_ms", "warm_p90_ms", "warm_mean_ms",
//    "warm_max_ms", "warm_cpu_median_ms", "warm_cpu_p90_ms", "read_median_ms",
//    "read_total_ms"}}
// time_ms is the pipeline's wall time (as its benchmark's wall column);
// cpu_ms this thread's CPU time over the same call (as the benchmark's CPU
// column: on a shared machine the cost, without the time the process waited
// for the core). Warm figures are null when there is one frame; p90 is the
// nearest rank.
#include <ostream>
#include <string>
#include <vector>

#include "bondline/agents/perception/blob_pipeline.hpp"
#include "bondline/agents/perception/perception_parameters.hpp"
#include "bondline/core/result.hpp"
#include "bondline/core/rgbd_image.hpp"
#include "detect_frames.hpp"

namespace bondline::apps {

// The single-frame form's output: {"blobs": [...], "time_ms"}.
std::string singleFrameJson(const perception::FrameDetections& detections);

struct SequenceTimes {
  std::vector<double> detect_ms;  // per frame, in order: [0] is the cold frame
  std::vector<double> cpu_ms;
  std::vector<double> read_ms;
  int frames_with_blobs = 0;
};

// The summary line's JSON (without the newline).
std::string summaryJson(const SequenceTimes& times);

struct SequenceOptions {
  PerceptionParameters parameters;
  CameraIntrinsics intrinsics;  // of the frames' size (checked with checkFrameHeaders before)
  double depth_scale = 0.001;
  // Frames read (decoded) before the batch is detected back to back.
  int read_ahead = 16;
};

// Runs every pair through one pipeline and writes a line per frame to `out`,
// then the summary line. A frame that cannot be read or processed writes
// nothing and stops the run after the frames before it: the failure names the
// file and the reason.
Status<FrameInputCode> detectSequence(const std::vector<FramePair>& pairs, const SequenceOptions& options,
                                      std::ostream& out);

}  // namespace bondline::apps
