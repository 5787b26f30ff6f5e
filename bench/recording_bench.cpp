// Why a frame of a recording costs more than the pipeline's hot loop, and what
// `bondline detect --frames` does about it (issue 17): BlobPipeline::process
// on 32 synthetic 640x480 frames (perception_bench's frame, the wall 1 to 2 m
// away) read from PNG files as the command reads them, only the detection
// timed (the reading is paused out of both the wall and the CPU column).
//   mode 0  hot: one frame, over and over (BM_PerceptionFrame's loop)
//   mode 1  each frame decoded right before its detection (--read-ahead 1)
//   mode 2  16 frames decoded, then detected back to back where they were decoded
//   mode 3  as 2, each copied into the same staged buffers just before its
//           detection (the command's default, --read-ahead 16)
// "On one core": run under `taskset -c 0`.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>
#include <string>
#include <tuple>
#include <vector>

#include "bondline/agents/perception/blob_pipeline.hpp"
#include "bondline/core/units.hpp"
#include "bondline/image_io/png_file.hpp"
#include "support/synthetic_rgbd_frame.hpp"

namespace {

using namespace bondline;

constexpr int kFrames = 32;
constexpr int kBatch = 16;

// The recording, written once per process into a folder of its own.
class Recording {
 public:
  Recording() : folder_(std::filesystem::temp_directory_path() / ("bondline-recording-bench-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(folder_);
    for (int i = 0; i < kFrames; ++i) {
      testing::SyntheticScene scene;
      scene.discs.front().center_m = Vector3(0.1, -0.05, 1.0 + static_cast<double>(i) / (kFrames - 1));
      scene.plane_normal = testing::tiltedNormal(0.0, degreesToRadians(30.0));
      scene.seed = 1 + static_cast<std::uint64_t>(i);
      const RgbdFrame frame = testing::renderSyntheticFrame(scene);
      std::ignore = image_io::writeColorPng(colorPath(i), frame.color);
      std::ignore = image_io::writeDepthPng(depthPath(i), frame.depth, 0.001);
      intrinsics_ = frame.intrinsics;
    }
  }
  ~Recording() {
    std::error_code ignored;
    std::filesystem::remove_all(folder_, ignored);
  }
  Recording(const Recording&) = delete;
  Recording& operator=(const Recording&) = delete;

  std::string colorPath(int i) const { return (folder_ / (std::to_string(i) + "_color.png")).string(); }
  std::string depthPath(int i) const { return (folder_ / (std::to_string(i) + "_depth.png")).string(); }
  const CameraIntrinsics& intrinsics() const { return intrinsics_; }

  // As the command: depth first, then colour, into reused buffers.
  bool read(int i, ColorImage& color, DepthImage& depth) {
    return image_io::readPng(depthPath(i), depth_file_).ok() &&
           image_io::toDepthImage(depthPath(i), depth_file_, 0.001, depth).ok() &&
           image_io::readPng(colorPath(i), color_file_).ok() &&
           image_io::toColorImage(colorPath(i), color_file_, color).ok();
  }

 private:
  std::filesystem::path folder_;
  CameraIntrinsics intrinsics_;
  image_io::PngImage color_file_;
  image_io::PngImage depth_file_;
};

Recording& recording() {
  static Recording shared;
  return shared;
}

struct Slot {
  ColorImage color;
  DepthImage depth;
};

void BM_RecordingFrame(benchmark::State& state) {
  Recording& frames = recording();
  const int mode = static_cast<int>(state.range(0));
  perception::BlobPipeline pipeline{PerceptionParameters{}};
  std::vector<Slot> batch(kBatch);
  Slot staged;
  if (!frames.read(kFrames / 2, staged.color, staged.depth)) state.SkipWithError("cannot read the recording");
  int next = 0;          // the next frame of the recording to read
  std::size_t slot = 0;  // the next decoded frame of the batch to detect
  std::size_t decoded = 0;
  for (auto _ : state) {
    const Slot* input = &staged;
    if (mode == 1) {
      state.PauseTiming();
      std::ignore = frames.read(next++ % kFrames, staged.color, staged.depth);
      state.ResumeTiming();
    } else if (mode >= 2) {
      state.PauseTiming();
      if (slot == decoded) {
        for (decoded = 0; decoded < batch.size(); ++decoded) {
          std::ignore = frames.read(next++ % kFrames, batch[decoded].color, batch[decoded].depth);
        }
        slot = 0;
      }
      input = &batch[slot++];
      if (mode == 3) {
        staged.color.rgb.assign(input->color.rgb.begin(), input->color.rgb.end());
        staged.depth.depth_m.assign(input->depth.depth_m.begin(), input->depth.depth_m.end());
        input = &staged;
      }
      state.ResumeTiming();
    }
    auto result = pipeline.process(input->color, input->depth, frames.intrinsics());
    if (!result.ok() || result.value().blobs.empty()) state.SkipWithError("no blob");
    benchmark::DoNotOptimize(result.value().blobs.data());
  }
}
// 320 detections: ten passes over the recording (the reading, paused, costs ~13 ms a frame).
BENCHMARK(BM_RecordingFrame)->DenseRange(0, 3)->Iterations(320)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
