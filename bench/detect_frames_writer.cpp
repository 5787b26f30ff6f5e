// Writes a recording for `bondline detect --frames`: N colour/depth PNG pairs
// of known truth as a RealSense export would give them (8-bit RGB colour,
// 16-bit depth in millimetres: depth scale 0.001), with intrinsics.json and
// truth.csv (the blob's position in the camera optical frame, per frame).
//
//   bondline_detect_frames --out DIR [--frames 100] [--scene synthetic|bridge|bridge-pass] [--layout suffix|subfolders]
//
// synthetic: the frame of perception_bench (tests/support/synthetic_rgbd_frame.hpp:
//   a 0.125 m safety-orange disc on a concrete wall tilted 30 deg, depth noise
//   0.01 z^2, 2 % holes), the wall 1 m away in the first frame and 2 m in the
//   last, a new noise seed per frame.
// bridge: the simulated camera (sim::RgbdRenderer, tests/support/painted_bridge_scene.hpp)
//   hovering where rendered_perception_bench's BM_PipelineOnRenderedFrame/150
//   looks from (a 12.5 cm disc of resin on the pier wall, 1.5 m, yaw 10 deg):
//   that frame, with the camera's noise new in every exposure.
// bridge-pass: the same camera flying past the disc, 0.4 m from side to side
//   over the recording (the blob crosses a third of the image).
// Layout suffix: DIR/<nnnnnn>_color.png, DIR/<nnnnnn>_depth.png; subfolders:
// DIR/color/<nnnnnn>.png, DIR/depth/<nnnnnn>.png.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "bondline/core/units.hpp"
#include "bondline/image_io/png_file.hpp"
#include "support/painted_bridge_scene.hpp"
#include "support/synthetic_rgbd_frame.hpp"

namespace {

using namespace bondline;

struct WriterOptions {
  std::string out;
  int frames = 100;
  std::string scene = "synthetic";
  std::string layout = "suffix";
};

int usage(const char* problem) {
  std::fprintf(stderr,
               "error: %s\nusage: bondline_detect_frames --out DIR [--frames N] [--scene synthetic|bridge|bridge-pass] "
               "[--layout suffix|subfolders]\n",
               problem);
  return 2;
}

struct Frame {
  ColorImage color;
  DepthImage depth;
  Vector3 truth_m;  // camera optical frame
};

class FrameSource {
 public:
  explicit FrameSource(const WriterOptions& options) : options_(options), bridge_(3) {
    bridge_.paintDiscOnPierWall(0.0, 3.0, 0.0625);
  }

  CameraIntrinsics intrinsics() const {
    return options_.scene == "synthetic" ? testing::SyntheticScene{}.intrinsics : bridge_.camera().intrinsics;
  }

  Frame frame(int index) {
    const double progress = options_.frames > 1 ? static_cast<double>(index) / (options_.frames - 1) : 0.0;
    Frame frame;
    if (options_.scene != "synthetic") {
      // The camera (mount 0.15 m ahead of the body) 1.5 m from the wall, as rendered_perception_bench's.
      const double y = options_.scene == "bridge" ? 0.08 : -0.2 + 0.4 * progress;
      const Pose body = testing::PaintedBridgeScene::bodyPose(Vector3(6.0 - 1.5 - 0.15, y, 3.0), degreesToRadians(10.0));
      bridge_.render(body, body, index / 30.0, frame.color, frame.depth);
      frame.truth_m = bridge_.cameraInWorld(body).inverse().transformPoint(bridge_.paintCentroid());
      return frame;
    }
    testing::SyntheticScene scene;
    scene.discs.front().center_m = Vector3(0.1, -0.05, 1.0 + progress);
    scene.plane_normal = testing::tiltedNormal(0.0, degreesToRadians(30.0));
    scene.seed = 1 + static_cast<std::uint64_t>(index);
    RgbdFrame rendered = testing::renderSyntheticFrame(scene);
    frame.color = std::move(rendered.color);
    frame.depth = std::move(rendered.depth);
    frame.truth_m = testing::discCenterOnPlane(scene, 0);
    return frame;
  }

 private:
  WriterOptions options_;
  testing::PaintedBridgeScene bridge_;
};

int writeRecording(const WriterOptions& options) {
  namespace fs = std::filesystem;
  const fs::path root(options.out);
  const bool subfolders = options.layout == "subfolders";
  fs::create_directories(subfolders ? root / "color" : root);
  if (subfolders) fs::create_directories(root / "depth");
  FrameSource source(options);
  const CameraIntrinsics k = source.intrinsics();
  std::ofstream(root / "intrinsics.json") << "{\"width\": " << k.width << ", \"height\": " << k.height
                                          << ", \"fx\": " << k.fx << ", \"fy\": " << k.fy << ", \"cx\": " << k.cx
                                          << ", \"cy\": " << k.cy << "}\n";
  std::ofstream truth(root / "truth.csv");
  truth << "frame,x_m,y_m,z_m\n";
  for (int index = 0; index < options.frames; ++index) {
    char stem[16];
    std::snprintf(stem, sizeof stem, "%06d", index);
    const Frame frame = source.frame(index);
    const fs::path color = subfolders ? root / "color" / (std::string(stem) + ".png") : root / (std::string(stem) + "_color.png");
    const fs::path depth = subfolders ? root / "depth" / (std::string(stem) + ".png") : root / (std::string(stem) + "_depth.png");
    if (const auto written = image_io::writeColorPng(color.string(), frame.color); !written) {
      std::fprintf(stderr, "error: %s\n", written.message().c_str());
      return 1;
    }
    if (const auto written = image_io::writeDepthPng(depth.string(), frame.depth, 0.001); !written) {
      std::fprintf(stderr, "error: %s\n", written.message().c_str());
      return 1;
    }
    char line[128];
    std::snprintf(line, sizeof line, "%s,%.6f,%.6f,%.6f\n", stem, frame.truth_m.x(), frame.truth_m.y(), frame.truth_m.z());
    truth << line;
  }
  std::printf("%d frames (%s, %s) in %s\n", options.frames, options.scene.c_str(), options.layout.c_str(),
              options.out.c_str());
  return truth ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  WriterOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string_view flag = argv[i];
    if (i + 1 >= argc) return usage("every flag takes a value");
    const std::string value = argv[++i];
    if (flag == "--out") {
      options.out = value;
    } else if (flag == "--frames") {
      char* end = nullptr;
      const long frames = std::strtol(value.c_str(), &end, 10);
      if (end == value.c_str() || *end != '\0' || frames < 1 || frames > 100000) return usage("--frames: 1..100000");
      options.frames = static_cast<int>(frames);
    } else if (flag == "--scene" && (value == "synthetic" || value == "bridge" || value == "bridge-pass")) {
      options.scene = value;
    } else if (flag == "--layout" && (value == "suffix" || value == "subfolders")) {
      options.layout = value;
    } else {
      return usage(("unknown flag or value: " + std::string(flag) + " " + value).c_str());
    }
  }
  if (options.out.empty()) return usage("--out is required");
  return writeRecording(options);
}
