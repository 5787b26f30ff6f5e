// Costs of the blob detection framework (issue 5) on one 640x480 synthetic
// frame of known truth (tests/support/synthetic_rgbd_frame.hpp): safety-orange
// disc of radius 0.125 m on a concrete wall tilted 30 deg, depth noise
// 0.01 z^2 with 2 % holes, at 1, 1.5 and 2 m. The whole per-frame pipeline
// (mask, blobs, 3-D blob, tracker) and its stages. "On one core": run under
// `taskset -c 0` (OpenCV's TBB pool then has one thread).
#include <benchmark/benchmark.h>

#include <cmath>

#include "bondline/agents/perception/blob_pipeline.hpp"
#include "bondline/core/units.hpp"
#include "support/synthetic_rgbd_frame.hpp"

namespace {

using namespace bondline;
using namespace bondline::perception;

RgbdFrame benchFrame(double distance_m) {
  testing::SyntheticScene scene;
  scene.discs.front().center_m = Vector3(0.1, -0.05, distance_m);
  scene.plane_normal = testing::tiltedNormal(0.0, degreesToRadians(30.0));
  scene.seed = 7;
  return testing::renderSyntheticFrame(scene);
}

double distanceOf(const benchmark::State& state) { return 0.01 * static_cast<double>(state.range(0)); }

void BM_PerceptionFrame(benchmark::State& state) {
  const RgbdFrame frame = benchFrame(distanceOf(state));
  BlobPipeline pipeline{PerceptionParameters{}};
  for (auto _ : state) {
    auto result = pipeline.process(frame.color, frame.depth, frame.intrinsics);
    if (!result.ok() || result.value().blobs.empty()) state.SkipWithError("no blob");
    benchmark::DoNotOptimize(result.value().blobs.data());
  }
  const auto result = pipeline.process(frame.color, frame.depth, frame.intrinsics);
  state.counters["points"] = result.value().blobs.empty() ? 0 : result.value().blobs.front().points;
}
BENCHMARK(BM_PerceptionFrame)->Arg(100)->Arg(150)->Arg(200)->Unit(benchmark::kMicrosecond);

void BM_ColorMask(benchmark::State& state) {
  const RgbdFrame frame = benchFrame(distanceOf(state));
  BlobDetector detector{BlobDetectorParameters{}};
  MaskImage mask;
  for (auto _ : state) {
    benchmark::DoNotOptimize(detector.computeMask(frame.color, mask).ok());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ColorMask)->Arg(150)->Unit(benchmark::kMicrosecond);

// arg 1: 0 = contours (default), 1 = OpenCV's SimpleBlobDetector.
void BM_BlobDetection(benchmark::State& state) {
  const RgbdFrame frame = benchFrame(distanceOf(state));
  BlobDetectorParameters parameters;
  parameters.method = state.range(1) == 0 ? BlobDetectionMethod::contours : BlobDetectionMethod::simple_blob_detector;
  BlobDetector detector{parameters};
  MaskImage mask;
  if (const auto masked = detector.computeMask(frame.color, mask); !masked) state.SkipWithError(masked.message().c_str());
  for (auto _ : state) {
    auto blobs = detector.findBlobs(mask);
    if (blobs.empty()) state.SkipWithError("no blob");
    benchmark::DoNotOptimize(blobs.data());
  }
}
BENCHMARK(BM_BlobDetection)->Args({150, 0})->Args({150, 1})->Unit(benchmark::kMicrosecond);

void BM_PlaneFit(benchmark::State& state) {
  const RgbdFrame frame = benchFrame(distanceOf(state));
  BlobDetector detector{BlobDetectorParameters{}};
  MaskImage mask;
  const auto blobs = detector.detect(frame.color, mask);
  if (blobs.value().empty()) {
    state.SkipWithError("no blob");
    return;
  }
  BlobPlaneParameters plane;
  if (state.range(1) > 0) plane.ransac_iterations = static_cast<int>(state.range(1));
  Blob3dEstimator estimator{plane};
  for (auto _ : state) {
    auto blob = estimator.estimate(blobs.value().front(), mask, frame.depth, frame.intrinsics);
    if (!blob.ok()) state.SkipWithError(blob.message().c_str());
    benchmark::DoNotOptimize(blob.value().position_m.data());
  }
}
// arg 1: RANSAC iterations (0 = the default, 100); 1 shows the cost without RANSAC's search.
BENCHMARK(BM_PlaneFit)->Args({100, 0})->Args({150, 0})->Args({200, 0})->Args({200, 1})->Unit(benchmark::kMicrosecond);

// Not a timing: the accuracy over the frames of the detection test (1, 1.5,
// 2 m; five orientations up to 60 deg; bright and dim light; three seeds),
// reported as counters. arg 0: 0 = contours, 1 = SimpleBlobDetector; arg 1:
// plane region scale x 100.
void BM_DetectionAccuracy(benchmark::State& state) {
  PerceptionParameters parameters;
  parameters.detector.method =
      state.range(0) == 0 ? BlobDetectionMethod::contours : BlobDetectionMethod::simple_blob_detector;
  parameters.plane.region_scale = 0.01 * static_cast<double>(state.range(1));
  const double tilts_deg[][2] = {{0, 0}, {30, 0}, {0, 45}, {20, -30}, {0, 60}};
  double squared_error = 0.0, squared_normal = 0.0, worst_error = 0.0, worst_normal = 0.0;
  int frames = 0, missed = 0;
  for (auto _ : state) {
    for (const double distance : {1.0, 1.5, 2.0}) {
      for (const auto& tilt : tilts_deg) {
        for (const double lighting : {1.0, 0.4}) {
          for (std::uint64_t seed = 1; seed <= 3; ++seed) {
            testing::SyntheticScene scene;
            scene.discs.front().center_m = Vector3(0.1, -0.05, distance);
            scene.plane_normal = testing::tiltedNormal(degreesToRadians(tilt[0]), degreesToRadians(tilt[1]));
            scene.lighting = lighting;
            scene.seed = seed;
            const RgbdFrame frame = testing::renderSyntheticFrame(scene);
            BlobPipeline pipeline(parameters);
            const auto result = pipeline.process(frame.color, frame.depth, frame.intrinsics);
            if (!result.ok() || result.value().blobs.empty()) {
              ++missed;
              continue;
            }
            const Blob3d& blob = result.value().blobs.front();
            const double error = (blob.position_m - testing::discCenterOnPlane(scene, 0)).norm();
            const double normal = radiansToDegrees(std::acos(std::min(1.0, blob.normal.dot(scene.plane_normal))));
            squared_error += error * error;
            squared_normal += normal * normal;
            worst_error = std::max(worst_error, error);
            worst_normal = std::max(worst_normal, normal);
            ++frames;
          }
        }
      }
    }
  }
  state.counters["rmse_mm"] = 1e3 * std::sqrt(squared_error / std::max(frames, 1));
  state.counters["max_mm"] = 1e3 * worst_error;
  state.counters["normal_rms_deg"] = std::sqrt(squared_normal / std::max(frames, 1));
  state.counters["normal_max_deg"] = worst_normal;
  state.counters["missed"] = missed;
}
BENCHMARK(BM_DetectionAccuracy)->Args({0, 150})->Args({1, 150})->Args({0, 100})->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
