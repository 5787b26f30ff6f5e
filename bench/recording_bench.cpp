// What a frame of a recording costs the pipeline, read from PNG files as
// `bondline detect --frames` reads them, and why the command reads them as it
// does (issue 17). BlobPipeline::process on the recording's frames; only the
// detection is timed (the reading is paused out of both the wall and the CPU
// column).
//   mode 0  hot: each frame detected 8 times in a row, the last 7 timed: the
//           pipeline benchmark's loop over these frames (its reference figure)
//   mode 1  each frame decoded right before its detection (--read-ahead 1)
//   mode 2  16 frames decoded, then detected back to back where they were decoded
//   mode 3  as 2, each copied into the same staged buffers just before its
//           detection (the command's default, --read-ahead 16)
//
//   bondline_recording_bench [--recording=DIR] [benchmark flags]
//
// DIR: a recording of bondline_detect_frames (<n>_color.png, <n>_depth.png,
// intrinsics.json; depth in mm). Without it, 32 synthetic frames of
// perception_bench's kind (the wall 1 to 2 m away) are written to a scratch
// folder. "On one core": run under `taskset -c 0`.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "bondline/agents/perception/blob_pipeline.hpp"
#include "bondline/core/units.hpp"
#include "bondline/image_io/png_file.hpp"
#include "support/synthetic_rgbd_frame.hpp"

namespace {

using namespace bondline;

constexpr int kSyntheticFrames = 32;
constexpr std::size_t kBatch = 16;
constexpr int kHotRepeats = 8;  // per frame in mode 0; the first is not timed

std::string g_recording_folder;  // from --recording=; empty: a synthetic one

class Recording {
 public:
  Recording() {
    if (g_recording_folder.empty()) {
      folder_ = std::filesystem::temp_directory_path() / ("bondline-recording-bench-" + std::to_string(::getpid()));
      owned_ = true;
      writeSynthetic();
    } else {
      folder_ = g_recording_folder;
      std::ifstream file(folder_ / "intrinsics.json");
      const nlohmann::json k = nlohmann::json::parse(file, nullptr, false);
      if (k.is_object()) {
        intrinsics_ = CameraIntrinsics{k.value("width", 0), k.value("height", 0), k.value("fx", 0.0),
                                       k.value("fy", 0.0), k.value("cx", 0.0), k.value("cy", 0.0)};
      }
      while (std::filesystem::exists(colorPath(frames_))) ++frames_;
    }
  }
  ~Recording() {
    if (!owned_) return;
    std::error_code ignored;
    std::filesystem::remove_all(folder_, ignored);
  }
  Recording(const Recording&) = delete;
  Recording& operator=(const Recording&) = delete;

  int frames() const { return frames_; }
  const CameraIntrinsics& intrinsics() const { return intrinsics_; }

  // As the command: depth first, then colour, into reused buffers.
  bool read(int i, ColorImage& color, DepthImage& depth) {
    return image_io::readPng(depthPath(i), depth_file_).ok() &&
           image_io::toDepthImage(depthPath(i), depth_file_, 0.001, depth).ok() &&
           image_io::readPng(colorPath(i), color_file_).ok() &&
           image_io::toColorImage(colorPath(i), color_file_, color).ok();
  }

 private:
  std::string stem(int i) const {
    char text[16];
    std::snprintf(text, sizeof text, "%06d", i);
    return text;
  }
  std::string colorPath(int i) const { return (folder_ / (stem(i) + "_color.png")).string(); }
  std::string depthPath(int i) const { return (folder_ / (stem(i) + "_depth.png")).string(); }

  void writeSynthetic() {
    std::filesystem::create_directories(folder_);
    for (int i = 0; i < kSyntheticFrames; ++i) {
      testing::SyntheticScene scene;
      scene.discs.front().center_m = Vector3(0.1, -0.05, 1.0 + static_cast<double>(i) / (kSyntheticFrames - 1));
      scene.plane_normal = testing::tiltedNormal(0.0, degreesToRadians(30.0));
      scene.seed = 1 + static_cast<std::uint64_t>(i);
      const RgbdFrame frame = testing::renderSyntheticFrame(scene);
      std::ignore = image_io::writeColorPng(colorPath(i), frame.color);
      std::ignore = image_io::writeDepthPng(depthPath(i), frame.depth, 0.001);
      intrinsics_ = frame.intrinsics;
    }
    frames_ = kSyntheticFrames;
  }

  std::filesystem::path folder_;
  bool owned_ = false;
  int frames_ = 0;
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

void stage(const Slot& from, Slot& to) {
  to.color.width = from.color.width;
  to.color.height = from.color.height;
  to.color.rgb.assign(from.color.rgb.begin(), from.color.rgb.end());
  to.depth.width = from.depth.width;
  to.depth.height = from.depth.height;
  to.depth.depth_m.assign(from.depth.depth_m.begin(), from.depth.depth_m.end());
}

void BM_RecordingFrame(benchmark::State& state) {
  Recording& frames = recording();
  if (frames.frames() == 0) {
    state.SkipWithError("no frames in the recording");
    return;
  }
  const int mode = static_cast<int>(state.range(0));
  perception::BlobPipeline pipeline{PerceptionParameters{}};
  std::vector<Slot> batch(kBatch);
  Slot staged;
  int next = 0;          // the next frame of the recording to read
  std::size_t slot = 0;  // the next decoded frame of the batch to detect
  std::size_t decoded = 0;
  int repeats_left = 0;  // mode 0: detections of the staged frame still to time
  for (auto _ : state) {
    const Slot* input = &staged;
    state.PauseTiming();
    if (mode == 0 && repeats_left == 0) {
      std::ignore = frames.read(next++ % frames.frames(), staged.color, staged.depth);
      std::ignore = pipeline.process(staged.color, staged.depth, frames.intrinsics());  // not timed: makes it hot
      repeats_left = kHotRepeats - 1;
    }
    if (mode == 0) --repeats_left;
    if (mode == 1) std::ignore = frames.read(next++ % frames.frames(), staged.color, staged.depth);
    if (mode >= 2) {
      if (slot == decoded) {
        for (decoded = 0; decoded < batch.size(); ++decoded) {
          std::ignore = frames.read(next++ % frames.frames(), batch[decoded].color, batch[decoded].depth);
        }
        slot = 0;
      }
      input = &batch[slot++];
      if (mode == 3) {
        stage(*input, staged);
        input = &staged;
      }
    }
    state.ResumeTiming();
    auto result = pipeline.process(input->color, input->depth, frames.intrinsics());
    if (!result.ok() || result.value().blobs.empty()) state.SkipWithError("no blob");
    benchmark::DoNotOptimize(result.value().blobs.data());
  }
}
// Mode 0: 7 x 100 timed detections (a 100-frame recording once); modes 1-3:
// 200 (the reading, paused, costs ~13 ms a frame).
BENCHMARK(BM_RecordingFrame)->Arg(0)->Iterations(700)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RecordingFrame)->DenseRange(1, 3)->Iterations(200)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  // --recording=DIR is ours; the rest go to the benchmark library.
  std::vector<char*> arguments;
  for (int i = 0; i < argc; ++i) {
    constexpr const char* kFlag = "--recording=";
    if (std::strncmp(argv[i], kFlag, std::strlen(kFlag)) == 0) {
      g_recording_folder = argv[i] + std::strlen(kFlag);
    } else {
      arguments.push_back(argv[i]);
    }
  }
  int count = static_cast<int>(arguments.size());
  benchmark::Initialize(&count, arguments.data());
  if (benchmark::ReportUnrecognizedArguments(count, arguments.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
