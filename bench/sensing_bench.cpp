// Costs of the simulated sensing: one RGB-D frame at 640 x 480 (colour, depth,
// both from one rasterisation) on the reference bridge, against a per-pixel
// ray cast of the same scene, and one physics step of spraying.
#include <benchmark/benchmark.h>

#include "bondline/sim/rgbd_renderer.hpp"
#include "bondline/sim/spray_nozzle.hpp"

namespace {

using namespace bondline;
using namespace bondline::sim;

struct SensingScene {
  WorldParameters world;
  SceneRaycaster scene;
  PaintMap paint;
  SensingScene() : world(referenceWorld()), scene(world.bridge), paint(scene, PaintParameters::fromSprayer({})) {
    // A blob on the pier wall, sprayed for 1.5 s from 1 m.
    SprayerPayloadParameters sprayer;
    sprayer.nozzle_position = Vector3::Zero();
    SprayNozzle nozzle(sprayer, world.gravity, 1, "bench");
    const Pose body{Vector3(5.0, 0.0, 3.0), quaternionFromEuler(0.0, 0.0, 0.3)};
    for (int k = 1; k <= 1500; ++k) {
      nozzle.update(true, body, Vector3::Zero(), Vector3::Zero(), k * 0.001, 0.001, scene, paint);
    }
  }
  static WorldParameters referenceWorld() {
    WorldParameters world;
    world.bridge = defaultBridge();
    return world;
  }
};

Pose opticalPose(const Vector3& position, double yaw, double pitch) {
  return Pose{position, (quaternionFromEuler(0.0, pitch, yaw) * mountToOpticalRotation()).normalized()};
}

// 0: 1.5 m from the pier wall with the blob in view (the detection pass);
// 1: a wide view of pier, deck, sky and ground.
Pose benchmarkPose(int view) {
  return view == 0 ? opticalPose(Vector3(4.5, -0.8, 2.5), 0.45, -0.25) : opticalPose(Vector3(2.0, -2.5, 5.0), 0.5, -0.35);
}

void BM_RenderColor(benchmark::State& state) {
  const SensingScene setup;
  RgbdRenderer renderer(setup.world, CameraParameters{}, 1);
  const Pose pose = benchmarkPose(static_cast<int>(state.range(0)));
  ColorImage image;
  for (auto _ : state) {
    renderer.renderColor(setup.paint, pose, 0.0, image);
    benchmark::DoNotOptimize(image.rgb.data());
  }
}
BENCHMARK(BM_RenderColor)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_RenderDepth(benchmark::State& state) {
  const SensingScene setup;
  RgbdRenderer renderer(setup.world, CameraParameters{}, 1);
  const Pose pose = benchmarkPose(static_cast<int>(state.range(0)));
  DepthImage image;
  for (auto _ : state) {
    renderer.renderDepth(setup.paint, pose, 0.0, image);
    benchmark::DoNotOptimize(image.depth_m.data());
  }
}
BENCHMARK(BM_RenderDepth)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_RenderColorAndDepthOnePose(benchmark::State& state) {
  const SensingScene setup;
  RgbdRenderer renderer(setup.world, CameraParameters{}, 1);
  const Pose pose = benchmarkPose(static_cast<int>(state.range(0)));
  RgbdFrame frame;
  for (auto _ : state) {
    renderer.render(setup.paint, pose, 0.0, frame);
    benchmark::DoNotOptimize(frame.depth.depth_m.data());
  }
}
BENCHMARK(BM_RenderColorAndDepthOnePose)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The baseline the rasteriser replaces: one analytic ray cast per pixel
// against every box and the ground, depth only, no noise.
void BM_PerPixelRaycastDepth(benchmark::State& state) {
  const SensingScene setup;
  const CameraIntrinsics k;
  const Pose pose = benchmarkPose(static_cast<int>(state.range(0)));
  std::vector<float> depth(static_cast<std::size_t>(k.width) * k.height);
  for (auto _ : state) {
    for (int y = 0; y < k.height; ++y) {
      for (int x = 0; x < k.width; ++x) {
        const Vector3 ray = pose.orientation * Vector3((x - k.cx) / k.fx, (y - k.cy) / k.fy, 1.0);
        const double length = ray.norm();
        const auto hit = setup.scene.cast(pose.position, ray / length, 1e4);
        depth[static_cast<std::size_t>(y) * k.width + x] = hit ? static_cast<float>(hit->distance / length) : 0.0F;
      }
    }
    benchmark::DoNotOptimize(depth.data());
  }
}
BENCHMARK(BM_PerPixelRaycastDepth)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// One 1 ms physics step of spraying at the default 20 000 droplets/s (20 droplets).
void BM_SprayStep(benchmark::State& state) {
  SensingScene setup;
  SprayerPayloadParameters sprayer;
  sprayer.resin_mass = 1e9;  // never runs dry
  SprayNozzle nozzle(sprayer, setup.world.gravity, 2, "bench_step");
  const Pose body{Vector3(4.75, 0.0, 3.0), Quaternion::Identity()};
  double time = 0.0;
  for (auto _ : state) {
    time += 0.001;
    benchmark::DoNotOptimize(
        nozzle.update(true, body, Vector3::Zero(), Vector3::Zero(), time, 0.001, setup.scene, setup.paint).droplets);
  }
}
BENCHMARK(BM_SprayStep)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
