// The simulated camera and the on-board perception together, in one run, on
// the frames the spray_detect scenario sees: the reference bridge with a
// 12.5 cm disc of resin on the pier wall, a vehicle facing it at 1, 1.5 and
// 2 m camera range (yaw 10 deg). Rendering = colour and depth, each from its
// own exposure pose, as the camera takes them; perception = one colour-depth
// pair through BlobPerception (synchroniser, mask, blobs, plane fit, tracker,
// pose at exposure, world transform, Kalman filter), as the agent runs it.
// "On one core": run under `taskset -c 0`.
#include <benchmark/benchmark.h>

#include "bondline/agents/perception/blob_perception.hpp"
#include "bondline/core/units.hpp"
#include "support/painted_bridge_scene.hpp"

namespace {

using namespace bondline;
using testing::PaintedBridgeScene;

double rangeOf(const benchmark::State& state) { return 0.01 * static_cast<double>(state.range(0)); }

// The body pose whose camera (mount 0.15 m ahead) is `range` from the wall.
Pose bodyAtRange(double range) {
  return PaintedBridgeScene::bodyPose(Vector3(6.0 - range - 0.15, 0.08, 3.0), degreesToRadians(10.0));
}

PaintedBridgeScene paintedScene() {
  PaintedBridgeScene scene(3);
  scene.paintDiscOnPierWall(0.0, 3.0, 0.0625);
  return scene;
}

void BM_RenderRgbdFrame(benchmark::State& state) {
  PaintedBridgeScene scene = paintedScene();
  const Pose body = bodyAtRange(rangeOf(state));
  ColorImage color;
  DepthImage depth;
  double stamp = 0.0;
  for (auto _ : state) {
    scene.render(body, body, stamp, color, depth);
    stamp += 1.0 / 30.0;
    benchmark::DoNotOptimize(color.rgb.data());
    benchmark::DoNotOptimize(depth.depth_m.data());
  }
}
BENCHMARK(BM_RenderRgbdFrame)->Arg(100)->Arg(150)->Arg(200)->Unit(benchmark::kMicrosecond);

void BM_BlobPerceptionFrame(benchmark::State& state) {
  PaintedBridgeScene scene = paintedScene();
  const Pose body = bodyAtRange(rangeOf(state));
  perception::BlobPerception perception(PerceptionParameters{}, scene.camera(), "bench");
  SensorReadings readings;
  readings.color_image.emplace();
  readings.depth_image.emplace();
  scene.render(body, body, 0.0, *readings.color_image, *readings.depth_image);
  control::VehicleEstimate estimate;
  estimate.pose = body;
  estimate.valid = true;
  readings.odometry = OdometrySample{0.0, body, Vector3::Zero(), Vector3::Zero()};
  double stamp = 0.0;
  std::size_t pairs = 0;
  for (auto _ : state) {
    readings.odometry->time_s = stamp;
    readings.color_image->stamp_s = stamp;
    readings.depth_image->stamp_s = stamp + 0.003;
    const auto reports = perception.absorb(readings, estimate);
    pairs += reports.size();
    stamp += 1.0 / 30.0;
    benchmark::DoNotOptimize(reports.data());
  }
  if (pairs != static_cast<std::size_t>(state.iterations()) || perception.counters().detected_frames != pairs) {
    state.SkipWithError("a frame was not paired or not detected");
  }
  const Vector3 error = perception.estimate().position - scene.paintCentroid();
  state.counters["error_mm"] = 1e3 * error.norm();
}
BENCHMARK(BM_BlobPerceptionFrame)->Arg(100)->Arg(150)->Arg(200)->Unit(benchmark::kMicrosecond);

// The detector end alone (BlobPipeline) on the same frames, for comparison
// with the synthetic-frame figures of perception_bench.
void BM_PipelineOnRenderedFrame(benchmark::State& state) {
  PaintedBridgeScene scene = paintedScene();
  const Pose body = bodyAtRange(rangeOf(state));
  ColorImage color;
  DepthImage depth;
  scene.render(body, body, 0.0, color, depth);
  perception::BlobPipeline pipeline{PerceptionParameters{}};
  for (auto _ : state) {
    auto result = pipeline.process(color, depth, scene.camera().intrinsics);
    if (!result.ok() || result.value().blobs.empty()) state.SkipWithError("no blob");
    benchmark::DoNotOptimize(result.value().blobs.data());
  }
}
BENCHMARK(BM_PipelineOnRenderedFrame)->Arg(150)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
