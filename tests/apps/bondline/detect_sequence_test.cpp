// `bondline detect` over a recording (--frames, --frame-list) as a user runs
// it: the built executable on folders and lists of PNG pairs written here
// from synthetic frames of known truth.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bondline/image_io/png_file.hpp"
#include "support/child_process.hpp"
#include "support/perception_test_support.hpp"
#include "uniform_png.hpp"
#include "support/scratch_directory.hpp"

namespace bondline {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::CommandResult;
using testing::runBondline;

constexpr const char* kIntrinsicsFlags = " --fx 615 --fy 615 --cx 320 --cy 240";
// Position error allowed per frame: twice the largest error measured over the
// 90 frames of BM_DetectionAccuracy (1.5 mm, docs/BENCHMARKS.md); on these
// frames the errors measured 0.2-0.9 mm (mostly along z, the fit's known bias).
constexpr double kPositionTolerance_m = 0.003;

struct Split {
  int exit_code = -1;
  std::string out;  // stdout only
  std::string err;
};

std::vector<nlohmann::json> jsonLines(const std::string& text) {
  std::vector<nlohmann::json> lines;
  std::istringstream stream(text);
  std::string line;
  while (std::getline(stream, line)) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

Vector3 positionOf(const nlohmann::json& frame) {
  const nlohmann::json& position = frame["blobs"][0]["position_m"];
  return Vector3(position[0], position[1], position[2]);
}

class DetectSequenceTest : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const { return directory_.path(name); }

  // A disc of the default paint at `center` on a wall tilted 20 deg; returns its truth.
  Vector3 writeFrame(const Vector3& center, const std::string& color_name, const std::string& depth_name,
                     std::uint64_t seed) const {
    testing::SyntheticScene scene;
    scene.discs.front().center_m = center;
    scene.plane_normal = testing::tiltedNormal(0.0, degreesToRadians(20.0));
    scene.seed = seed;
    const RgbdFrame frame = testing::renderSyntheticFrame(scene);
    std::filesystem::create_directories(std::filesystem::path(path(color_name)).parent_path());
    std::filesystem::create_directories(std::filesystem::path(path(depth_name)).parent_path());
    EXPECT_TRUE(image_io::writeColorPng(path(color_name), frame.color).ok());
    EXPECT_TRUE(image_io::writeDepthPng(path(depth_name), frame.depth, 0.001).ok());
    return testing::discCenterOnPlane(scene, 0);
  }

  void writeUniform(const std::string& name, int width, int height, int channels, int bit_depth, int value) const {
    ASSERT_TRUE(image_io::writePng(path(name), testing::uniformPng(width, height, channels, bit_depth, value)).ok());
  }

  // Three pairs <stem>_color.png/<stem>_depth.png in `folder`, named so that
  // byte order (frame_1, frame_10, frame_2) differs from natural order.
  std::map<std::string, Vector3> writeThreeFrames(const std::string& folder = "rec") const {
    std::map<std::string, Vector3> truth;
    truth["frame_10"] = writeFrame(Vector3(0.15, 0.05, 1.8), folder + "/frame_10_color.png", folder + "/frame_10_depth.png", 3);
    truth["frame_2"] = writeFrame(Vector3(-0.1, 0.0, 1.5), folder + "/frame_2_color.png", folder + "/frame_2_depth.png", 2);
    truth["frame_1"] = writeFrame(Vector3(0.05, -0.08, 1.2), folder + "/frame_1_color.png", folder + "/frame_1_depth.png", 1);
    return truth;
  }

  Split detect(const std::string& arguments) const {
    const std::string err = path("stderr.txt");
    const CommandResult run = runBondline("detect " + arguments + " 2>" + err, false);
    std::ifstream file(err);
    std::stringstream text;
    text << file.rdbuf();
    return Split{run.exit_code, run.output, text.str()};
  }

  // Exit 2, nothing on stdout, and the message on stderr.
  void expectRefused(const std::string& arguments, const std::vector<std::string>& messages) const {
    SCOPED_TRACE(arguments);
    const Split run = detect(arguments);
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_EQ(run.out, "");
    for (const std::string& message : messages) EXPECT_THAT(run.err, HasSubstr(message));
  }

  const testing::ScratchDirectory directory_;
};

TEST_F(DetectSequenceTest, GivenAFolderOfThreePairsThenOneLinePerFrameInNaturalOrderNearTheTruthAndASummary) {
  const std::map<std::string, Vector3> truth = writeThreeFrames();
  const Split run = detect("--frames " + path("rec") + kIntrinsicsFlags);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const std::vector<nlohmann::json> lines = jsonLines(run.out);
  ASSERT_EQ(lines.size(), 4u) << run.out;
  const std::vector<std::string> order = {"frame_1", "frame_2", "frame_10"};
  std::vector<double> warm_times;
  std::vector<double> warm_cpu;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const nlohmann::json& frame = lines[i];
    SCOPED_TRACE(order[i]);
    EXPECT_EQ(frame["frame"], order[i]);
    EXPECT_EQ(frame["color"], path("rec/" + order[i] + "_color.png"));
    EXPECT_EQ(frame["depth"], path("rec/" + order[i] + "_depth.png"));
    ASSERT_EQ(frame["blobs"].size(), 1u);
    EXPECT_LT((positionOf(frame) - truth.at(order[i])).norm(), kPositionTolerance_m);
    for (const char* key : {"u", "v", "radius_px", "normal", "points", "inlier_ratio"}) {
      EXPECT_TRUE(frame["blobs"][0].contains(key)) << key;
    }
    EXPECT_GT(frame["time_ms"].get<double>(), 0.0);
    EXPECT_GT(frame["cpu_ms"].get<double>(), 0.0);
    EXPECT_GT(frame["read_ms"].get<double>(), 0.0);
    const nlohmann::json& stages = frame["stages_ms"];
    EXPECT_LE(stages["mask"].get<double>() + stages["blobs"].get<double>() + stages["plane"].get<double>() +
                  stages["tracker"].get<double>(),
              frame["time_ms"].get<double>() + 1e-9);
    EXPECT_EQ(frame["warm"].get<bool>(), i > 0);
    if (i > 0) warm_times.push_back(frame["time_ms"]);
    if (i > 0) warm_cpu.push_back(frame["cpu_ms"]);
  }
  const nlohmann::json& summary = lines[3]["summary"];
  EXPECT_EQ(summary["frames"], 3);
  EXPECT_EQ(summary["frames_with_blobs"], 3);
  EXPECT_EQ(summary["warm_frames"], 2);
  EXPECT_DOUBLE_EQ(summary["cold_ms"].get<double>(), lines[0]["time_ms"].get<double>());
  EXPECT_DOUBLE_EQ(summary["cold_cpu_ms"].get<double>(), lines[0]["cpu_ms"].get<double>());
  EXPECT_DOUBLE_EQ(summary["warm_cpu_median_ms"].get<double>(), std::min(warm_cpu[0], warm_cpu[1]));
  EXPECT_DOUBLE_EQ(summary["warm_cpu_p90_ms"].get<double>(), std::max(warm_cpu[0], warm_cpu[1]));
  // Nearest rank of two: the median is the smaller, p90 the larger.
  EXPECT_DOUBLE_EQ(summary["warm_median_ms"].get<double>(), std::min(warm_times[0], warm_times[1]));
  EXPECT_DOUBLE_EQ(summary["warm_p90_ms"].get<double>(), std::max(warm_times[0], warm_times[1]));
  EXPECT_DOUBLE_EQ(summary["warm_max_ms"].get<double>(), std::max(warm_times[0], warm_times[1]));
  EXPECT_NEAR(summary["warm_mean_ms"].get<double>(), 0.5 * (warm_times[0] + warm_times[1]), 1e-9);
  EXPECT_NEAR(summary["read_total_ms"].get<double>(),
              lines[0]["read_ms"].get<double>() + lines[1]["read_ms"].get<double>() + lines[2]["read_ms"].get<double>(),
              1e-9);
}

TEST_F(DetectSequenceTest, GivenColorAndDepthSubfoldersThenTheSameFileNamesPair) {
  const Vector3 first = writeFrame(Vector3(0.05, -0.08, 1.2), "rec/color/0099.png", "rec/depth/0099.png", 1);
  const Vector3 second = writeFrame(Vector3(-0.1, 0.0, 1.5), "rec/color/100.png", "rec/depth/100.png", 2);
  std::ofstream(path("rec/color/notes.txt")) << "not a frame";
  const Split run = detect("--frames " + path("rec") + kIntrinsicsFlags);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<nlohmann::json> lines = jsonLines(run.out);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0]["frame"], "0099");  // 99 before 100
  EXPECT_EQ(lines[0]["depth"], path("rec/depth/0099.png"));
  EXPECT_EQ(lines[1]["frame"], "100");
  EXPECT_LT((positionOf(lines[0]) - first).norm(), kPositionTolerance_m);
  EXPECT_LT((positionOf(lines[1]) - second).norm(), kPositionTolerance_m);
  EXPECT_EQ(lines[2]["summary"]["frames"], 2);
}

TEST_F(DetectSequenceTest, GivenAListFileThenItsOrderAndPathsRelativeToIt) {
  const std::map<std::string, Vector3> truth = writeThreeFrames();
  writeFrame(Vector3(0.0, 0.0, 1.4), "rec/with space_color.png", "rec/with space_depth.png", 4);
  std::ofstream(path("frames.txt")) << "# colour depth\n"
                                    << "rec/frame_10_color.png rec/frame_10_depth.png\n"
                                    << "\n"
                                    << "  " << path("rec/frame_1_color.png") << "\t" << path("rec/frame_1_depth.png")
                                    << "\r\n"
                                    << "\"rec/with space_color.png\" \"rec/with space_depth.png\"\n"
                                    << "rec/frame_2_color.png rec/frame_2_depth.png\n";
  const Split run = detect("--frame-list " + path("frames.txt") + kIntrinsicsFlags);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<nlohmann::json> lines = jsonLines(run.out);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0]["frame"], "frame_10");
  EXPECT_EQ(lines[0]["color"], path("rec/frame_10_color.png"));
  EXPECT_EQ(lines[1]["frame"], "frame_1");
  EXPECT_EQ(lines[2]["frame"], "with space");
  EXPECT_EQ(lines[3]["frame"], "frame_2");
  for (int i : {0, 1, 3}) {
    EXPECT_LT((positionOf(lines[i]) - truth.at(lines[i]["frame"].get<std::string>())).norm(), kPositionTolerance_m);
  }
  EXPECT_EQ(lines[4]["summary"]["frames"], 4);
}

TEST_F(DetectSequenceTest, GivenAnIntrinsicsFileThenItReplacesTheFlagsAndItsSizeIsChecked) {
  const std::map<std::string, Vector3> truth = writeThreeFrames();
  std::ofstream(path("k.json")) << R"({"width": 640, "height": 480, "fx": 615, "fy": 615.0, "cx": 320, "cy": 240})";
  const Split run = detect("--frames " + path("rec") + " --intrinsics " + path("k.json"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<nlohmann::json> lines = jsonLines(run.out);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_LT((positionOf(lines[2]) - truth.at("frame_10")).norm(), kPositionTolerance_m);

  std::ofstream(path("small.json")) << R"({"width": 320, "height": 240, "fx": 300, "fy": 300, "cx": 160, "cy": 120})";
  expectRefused("--frames " + path("rec") + " --intrinsics " + path("small.json"),
                {path("rec/frame_1_color.png") + ": is 640x480 but the intrinsics are for 320x240"});
  expectRefused("--color " + path("rec/frame_1_color.png") + " --depth " + path("rec/frame_1_depth.png") +
                    " --intrinsics " + path("small.json"),
                {"is 640x480 but --intrinsics " + path("small.json") + " is for 320x240"});
  expectRefused("--frames " + path("rec") + " --intrinsics " + path("k.json") + " --fx 615",
                {"--fx: not with --intrinsics"});
}

TEST_F(DetectSequenceTest, GivenABadIntrinsicsFileThenEveryBadKeyIsNamedAndNothingIsWritten) {
  writeThreeFrames();
  std::ofstream(path("bad.json")) << R"({"width": 640.5, "fx": -615, "fy": "615", "cx": 700, "cy": 240, "ppx": 320})";
  const std::string output = path("out.jsonl");
  expectRefused("--frames " + path("rec") + " --intrinsics " + path("bad.json") + " --output " + output,
                {"--intrinsics " + path("bad.json"), "width: must be a whole number of pixels in 1..65535, got 640.5",
                 "height: required", "fx: must be > 0 pixels, got -615", "fy: must be a number, got \"615\"",
                 "ppx: unknown key; librealsense's ppx is cx here"});
  EXPECT_FALSE(std::filesystem::exists(output));
  EXPECT_FALSE(std::filesystem::exists(output + ".partial"));
  std::ofstream(path("range.json")) << R"({"width": 640, "height": 480, "fx": 615, "fy": 615, "cx": 700, "cy": 240})";
  expectRefused("--frames " + path("rec") + " --intrinsics " + path("range.json"),
                {"cx: must be within 0..640 (the image width), got 700"});
  std::ofstream(path("syntax.json")) << R"({"width": 640,)";
  expectRefused("--frames " + path("rec") + " --intrinsics " + path("syntax.json"),
                {path("syntax.json") + ": not valid JSON (parse error"});
  expectRefused("--frames " + path("rec") + " --intrinsics " + path("none.json"), {path("none.json") + ": no such file"});
}

TEST_F(DetectSequenceTest, GivenOutputThenTheLinesGoToTheFileWhichAFailedRunLeavesAsItWas) {
  writeThreeFrames();
  const std::string output = path("out.jsonl");
  const Split run = detect("--frames " + path("rec") + kIntrinsicsFlags + " --output " + output);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out, "");
  std::ifstream file(output);
  std::stringstream text;
  text << file.rdbuf();
  const std::vector<nlohmann::json> lines = jsonLines(text.str());
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0]["frame"], "frame_1");
  EXPECT_TRUE(lines[3].contains("summary"));

  std::ofstream(output) << "earlier results\n";
  std::filesystem::remove(path("rec/frame_2_depth.png"));
  expectRefused("--frames " + path("rec") + kIntrinsicsFlags + " --output " + output, {"frame_2_color.png"});
  std::ifstream kept(output);
  std::string line;
  std::getline(kept, line);
  EXPECT_EQ(line, "earlier results");
  EXPECT_FALSE(std::filesystem::exists(output + ".partial"));
}

TEST_F(DetectSequenceTest, GivenBadFramesThenStatusTwoNamesTheFileAndTheReasonAndNothingIsPrinted) {
  const std::string frames = " --frames " + path("rec") + kIntrinsicsFlags;
  writeThreeFrames();
  std::filesystem::remove(path("rec/frame_2_depth.png"));
  expectRefused(frames, {path("rec/frame_2_color.png") + ": no depth image " + path("rec/frame_2_depth.png")});

  writeThreeFrames();
  std::filesystem::remove(path("rec/frame_10_color.png"));
  expectRefused(frames, {path("rec/frame_10_depth.png") + ": no colour image " + path("rec/frame_10_color.png")});

  writeThreeFrames();
  writeUniform("rec/frame_2_depth.png", 320, 240, 1, 16, 1500);
  expectRefused(frames, {path("rec/frame_2_depth.png") + ": is 320x240 but " + path("rec/frame_2_color.png") +
                         " is 640x480"});

  writeThreeFrames();
  writeUniform("rec/frame_2_color.png", 320, 240, 3, 8, 100);
  writeUniform("rec/frame_2_depth.png", 320, 240, 1, 16, 1500);
  expectRefused(frames, {path("rec/frame_2_color.png") + ": is 320x240 but the first frame " +
                         path("rec/frame_1_color.png") + " is 640x480"});

  writeThreeFrames();
  writeUniform("rec/frame_10_depth.png", 640, 480, 1, 8, 150);
  writeUniform("rec/frame_2_color.png", 640, 480, 3, 16, 30000);
  expectRefused(frames, {path("rec/frame_10_depth.png") + ": 8-bit depth; expected 16-bit",
                         path("rec/frame_2_color.png") + ": 16-bit colour; expected 8-bit"});

  writeThreeFrames();
  std::ofstream(path("rec/frame_2_color.png"), std::ios::trunc) << "this is not a PNG";
  expectRefused(frames, {path("rec/frame_2_color.png") + ": not a PNG file"});

  std::filesystem::create_directories(path("empty"));
  std::ofstream(path("empty/readme.txt")) << "no frames here";
  expectRefused("--frames " + path("empty") + kIntrinsicsFlags,
                {path("empty") + ": no colour/depth pairs (expected <stem>_color.png with <stem>_depth.png"});
  expectRefused("--frames " + path("missing") + kIntrinsicsFlags, {path("missing") + ": no such folder"});

  writeThreeFrames("mixed");
  std::filesystem::create_directories(path("mixed/color"));
  std::filesystem::create_directories(path("mixed/depth"));
  expectRefused("--frames " + path("mixed") + kIntrinsicsFlags, {"keep one of the two conventions"});
}

TEST_F(DetectSequenceTest, GivenABadListOrConflictingSourcesThenStatusTwo) {
  writeThreeFrames();
  std::ofstream(path("short.txt")) << "rec/frame_1_color.png rec/frame_1_depth.png\nrec/frame_2_color.png\n"
                                   << "\"rec/frame_10_color.png rec/frame_10_depth.png\n";
  expectRefused("--frame-list " + path("short.txt") + kIntrinsicsFlags,
                {path("short.txt") + ":2: expected two paths (colour, then depth), got 1",
                 path("short.txt") + ":3: a double quote is not closed"});
  std::ofstream(path("gone.txt")) << "rec/frame_1_color.png rec/nothing.png\n";
  expectRefused("--frame-list " + path("gone.txt") + kIntrinsicsFlags, {path("rec/nothing.png") + ": no such file"});
  std::ofstream(path("blank.txt")) << "# nothing\n\n";
  expectRefused("--frame-list " + path("blank.txt") + kIntrinsicsFlags, {path("blank.txt") + ": no colour/depth pairs"});
  expectRefused("--frames " + path("rec") + " --color " + path("rec/frame_1_color.png") + kIntrinsicsFlags,
                {"give only one of them"});
  expectRefused(std::string(kIntrinsicsFlags), {"one is required"});
  expectRefused("--frames " + path("rec") + kIntrinsicsFlags + " --read-ahead 0", {"--read-ahead: must be > 0"});
}

// A file whose header is sound but whose image data is cut off passes the
// check before the run and fails when decoded: the frames before it stand,
// the bad frame prints nothing, and there is no summary.
TEST_F(DetectSequenceTest, GivenAFrameWhoseDataIsCorruptThenTheRunStopsThereWithoutASummary) {
  writeThreeFrames();
  const std::string cut = path("rec/frame_2_color.png");
  std::filesystem::resize_file(cut, std::filesystem::file_size(cut) / 2);
  for (const char* read_ahead : {"1", "8"}) {
    SCOPED_TRACE(read_ahead);
    const Split run = detect("--frames " + path("rec") + kIntrinsicsFlags + " --read-ahead " + read_ahead);
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_THAT(run.err, HasSubstr(cut + ": corrupt PNG"));
    const std::vector<nlohmann::json> lines = jsonLines(run.out);
    ASSERT_EQ(lines.size(), 1u) << run.out;
    EXPECT_EQ(lines[0]["frame"], "frame_1");
    EXPECT_THAT(run.out, Not(HasSubstr("summary")));
  }
}

TEST_F(DetectSequenceTest, GivenHelpThenTheRecordingFormsAreExplained) {
  const CommandResult run = runBondline("detect --help");
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_THAT(run.output, HasSubstr("--frames"));
  EXPECT_THAT(run.output, HasSubstr("<stem>_color.png with <stem>_depth.png"));
  EXPECT_THAT(run.output, HasSubstr("\"warm_median_ms\""));
  EXPECT_THAT(run.output, HasSubstr("--intrinsics"));
}

}  // namespace
}  // namespace bondline
