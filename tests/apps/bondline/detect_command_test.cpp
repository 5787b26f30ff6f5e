// `bondline detect` as a user runs it: the built executable on PNG files
// written here from a synthetic frame of known truth.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bondline/image_io/png_file.hpp"
#include "support/perception_test_support.hpp"
#include "uniform_png.hpp"
#include "support/painted_bridge_scene.hpp"
#include "support/child_process.hpp"
#include "support/scratch_directory.hpp"

namespace bondline {
namespace {

using ::testing::HasSubstr;
using testing::CommandResult;
using testing::runBondline;

constexpr const char* kIntrinsics = " --fx 615 --fy 615 --cx 320 --cy 240";

class DetectCommandTest : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const { return (directory_ / name).string(); }

  // 8-bit RGB colour; depth in millimetres, 16-bit.
  void writeFrame(const RgbdFrame& frame, const std::string& color_name, const std::string& depth_name) const {
    const auto color = image_io::writeColorPng(path(color_name), frame.color);
    ASSERT_TRUE(color.ok()) << color.message();
    const auto depth = image_io::writeDepthPng(path(depth_name), frame.depth, 0.001);
    ASSERT_TRUE(depth.ok()) << depth.message();
  }

  // A uniform image of any channel count and bit depth (the bad-input cases).
  void writeUniform(const std::string& name, int width, int height, int channels, int bit_depth, int value) const {
    const auto written = image_io::writePng(path(name), testing::uniformPng(width, height, channels, bit_depth, value));
    ASSERT_TRUE(written.ok()) << written.message();
  }

  CommandResult detect(const std::string& color, const std::string& depth, const std::string& extra = "",
                       bool with_stderr = true) const {
    return runBondline("detect --color " + path(color) + " --depth " + path(depth) + kIntrinsics + extra, with_stderr);
  }

  const testing::ScratchDirectory directory_;
};

TEST_F(DetectCommandTest, GivenASyntheticFrameThenTheJsonMatchesTheTruth) {
  testing::SyntheticScene scene;
  scene.discs.front().center_m = Vector3(0.15, 0.05, 1.6);
  scene.plane_normal = testing::tiltedNormal(degreesToRadians(20.0), degreesToRadians(-25.0));
  writeFrame(testing::renderSyntheticFrame(scene), "C.png", "D.png");
  const CommandResult run = detect("C.png", "D.png", "", false);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json json = nlohmann::json::parse(run.output);
  ASSERT_TRUE(json.contains("time_ms"));
  EXPECT_GT(json["time_ms"].get<double>(), 0.0);
  ASSERT_EQ(json["blobs"].size(), 1u);
  const nlohmann::json& blob = json["blobs"][0];
  for (const char* key : {"u", "v", "radius_px", "position_m", "normal", "points", "inlier_ratio"}) {
    EXPECT_TRUE(blob.contains(key)) << key;
  }
  const Vector3 truth = testing::discCenterOnPlane(scene, 0);
  const Vector3 position(blob["position_m"][0], blob["position_m"][1], blob["position_m"][2]);
  const Vector3 normal(blob["normal"][0], blob["normal"][1], blob["normal"][2]);
  EXPECT_LT((position - truth).norm(), 0.01);
  EXPECT_NEAR(normal.norm(), 1.0, 1e-9);
  EXPECT_LT(testing::angleDegrees(normal, scene.plane_normal), 1.0);
  EXPECT_NEAR(blob["u"].get<double>(), 615.0 * truth.x() / truth.z() + 320.0, 2.0);
  EXPECT_NEAR(blob["v"].get<double>(), 615.0 * truth.y() / truth.z() + 240.0, 2.0);
  EXPECT_GT(blob["points"].get<int>(), 1000);
  EXPECT_GT(blob["inlier_ratio"].get<double>(), 0.9);
}

TEST_F(DetectCommandTest, GivenAFrameOfTheSimulatedCameraThenTheJsonMatchesTheRenderersTruth) {
  // The reference bridge, a 12.5 cm disc of resin on the pier wall, seen from
  // 1.3 m at 10 deg of yaw with the camera's depth noise; depth saved in mm.
  testing::PaintedBridgeScene scene(11);
  scene.paintDiscOnPierWall(0.0, 3.0, 0.0625);
  const Pose body = testing::PaintedBridgeScene::bodyPose(Vector3(4.55, 0.2, 3.1), degreesToRadians(-10.0));
  RgbdFrame frame;
  frame.intrinsics = scene.camera().intrinsics;
  scene.render(body, body, 0.0, frame.color, frame.depth);
  writeFrame(frame, "C.png", "D.png");
  const CommandResult run = detect("C.png", "D.png", "", false);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json json = nlohmann::json::parse(run.output);
  ASSERT_EQ(json["blobs"].size(), 1u);
  const nlohmann::json& blob = json["blobs"][0];
  const Pose camera = scene.cameraInWorld(body);
  const Vector3 truth = camera.inverse().transformPoint(scene.paintCentroid());
  const Vector3 truth_normal = camera.orientation.conjugate() * -Vector3::UnitX();
  const Vector3 position(blob["position_m"][0], blob["position_m"][1], blob["position_m"][2]);
  const Vector3 normal(blob["normal"][0], blob["normal"][1], blob["normal"][2]);
  EXPECT_LT((position - truth).norm(), 0.01);
  EXPECT_LT(testing::angleDegrees(normal, truth_normal), 1.0);
  const CameraIntrinsics& k = scene.camera().intrinsics;
  EXPECT_NEAR(blob["u"].get<double>(), k.fx * truth.x() / truth.z() + k.cx, 2.0);
  EXPECT_NEAR(blob["v"].get<double>(), k.fy * truth.y() / truth.z() + k.cy, 2.0);
  EXPECT_NEAR(blob["radius_px"].get<double>(), k.fx * 0.0625 / truth.z(), 0.1 * k.fx * 0.0625 / truth.z());
  EXPECT_GT(blob["inlier_ratio"].get<double>(), 0.9);
}

TEST_F(DetectCommandTest, GivenTwoBlobsThenTheLargerComesFirst) {
  testing::SyntheticScene scene;
  scene.discs.push_back(testing::SyntheticDisc{Vector3(-0.45, 0.0, 1.5), 0.18});
  writeFrame(testing::renderSyntheticFrame(scene), "C.png", "D.png");
  const CommandResult run = detect("C.png", "D.png", "", false);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json json = nlohmann::json::parse(run.output);
  ASSERT_EQ(json["blobs"].size(), 2u);
  EXPECT_GT(json["blobs"][0]["radius_px"].get<double>(), json["blobs"][1]["radius_px"].get<double>());
  EXPECT_LT(json["blobs"][0]["position_m"][0].get<double>(), -0.3);
}

TEST_F(DetectCommandTest, GivenNoPaintThenAnEmptyListAndStatusZero) {
  testing::SyntheticScene scene;
  scene.discs.front().radius_m = 0.0;
  writeFrame(testing::renderSyntheticFrame(scene), "C.png", "D.png");
  const CommandResult run = detect("C.png", "D.png", "", false);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(nlohmann::json::parse(run.output)["blobs"].empty());
}

TEST_F(DetectCommandTest, GivenOtherHsvThresholdsThenTheOrangeBlobIsNotFound) {
  writeFrame(testing::renderSyntheticFrame(testing::SyntheticScene{}), "C.png", "D.png");
  const CommandResult run = detect("C.png", "D.png", " --hsv-lo 100,150,50 --hsv-hi 120,255,255", false);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(nlohmann::json::parse(run.output)["blobs"].empty());
}

TEST_F(DetectCommandTest, GivenAMissingFileThenStatusTwoNamesIt) {
  writeFrame(testing::renderSyntheticFrame(testing::SyntheticScene{}), "C.png", "D.png");
  const CommandResult run = detect("C.png", "missing.png");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.output, HasSubstr("--depth"));
  EXPECT_THAT(run.output, HasSubstr("missing.png: no such file"));
}

TEST_F(DetectCommandTest, GivenAFileThatIsNotAnImageThenStatusTwo) {
  writeFrame(testing::renderSyntheticFrame(testing::SyntheticScene{}), "C.png", "D.png");
  std::ofstream(path("garbage.png")) << "this is not a PNG";
  const CommandResult run = detect("garbage.png", "D.png");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.output, HasSubstr("garbage.png: cannot read the file as an image"));
}

TEST_F(DetectCommandTest, GivenImagesOfDifferentSizesThenStatusTwoGivesBothSizes) {
  writeFrame(testing::renderSyntheticFrame(testing::SyntheticScene{}), "C.png", "D.png");
  writeUniform("small.png", 320, 240, 1, 16, 1500);
  const CommandResult run = detect("C.png", "small.png");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.output, HasSubstr("is 320x240 but --color"));
  EXPECT_THAT(run.output, HasSubstr("is 640x480"));
}

TEST_F(DetectCommandTest, GivenWrongChannelCountsThenStatusTwo) {
  writeFrame(testing::renderSyntheticFrame(testing::SyntheticScene{}), "C.png", "D.png");
  writeUniform("grey.png", 640, 480, 1, 8, 128);
  const CommandResult grey = detect("grey.png", "D.png");
  EXPECT_EQ(grey.exit_code, 2);
  EXPECT_THAT(grey.output, HasSubstr("--color"));
  EXPECT_THAT(grey.output, HasSubstr("1 channel(s); expected 3"));
  writeUniform("depth3.png", 640, 480, 3, 16, 1500);
  const CommandResult depth = detect("C.png", "depth3.png");
  EXPECT_EQ(depth.exit_code, 2);
  EXPECT_THAT(depth.output, HasSubstr("depth3.png: 3 channels; expected 1"));
}

TEST_F(DetectCommandTest, GivenWrongBitDepthsThenStatusTwo) {
  writeFrame(testing::renderSyntheticFrame(testing::SyntheticScene{}), "C.png", "D.png");
  writeUniform("depth8.png", 640, 480, 1, 8, 150);
  const CommandResult depth = detect("C.png", "depth8.png");
  EXPECT_EQ(depth.exit_code, 2);
  EXPECT_THAT(depth.output, HasSubstr("depth8.png: 8-bit depth; expected 16-bit"));
  writeUniform("color16.png", 640, 480, 3, 16, 30000);
  const CommandResult color = detect("color16.png", "D.png");
  EXPECT_EQ(color.exit_code, 2);
  EXPECT_THAT(color.output, HasSubstr("color16.png: 16-bit colour; expected 8-bit"));
}

TEST_F(DetectCommandTest, GivenBadFlagValuesThenStatusTwoNamesTheFlag) {
  writeFrame(testing::renderSyntheticFrame(testing::SyntheticScene{}), "C.png", "D.png");
  const struct {
    const char* arguments;
    const char* message;
  } cases[] = {
      {" --hsv-lo 5,150", "--hsv-lo: expected h,s,v (three numbers), got '5,150'"},
      {" --hsv-lo a,b,c", "--hsv-lo: expected h,s,v"},
      {" --hsv-lo 200,150,50", "--hsv-lo: hue must be in 0-180"},
      {" --hsv-hi 22,300,255", "--hsv-hi: saturation and value must be in 0-255"},
      {" --hsv-lo 5,200,50 --hsv-hi 22,100,255", "--hsv-lo: saturation and value must not exceed --hsv-hi's"},
      {" --depth-scale 0", "--depth-scale: must be > 0, got 0"},
  };
  for (const auto& bad : cases) {
    const CommandResult run = detect("C.png", "D.png", bad.arguments);
    EXPECT_EQ(run.exit_code, 2) << bad.arguments;
    EXPECT_THAT(run.output, HasSubstr(bad.message)) << bad.arguments;
  }
  const CommandResult fx = runBondline("detect --color " + path("C.png") + " --depth " + path("D.png") +
                                       " --fx abc --fy 615 --cx 320 --cy 240");
  EXPECT_EQ(fx.exit_code, 2);
  EXPECT_THAT(fx.output, HasSubstr("--fx: 'abc' is not a finite number"));
  const CommandResult no_cy = runBondline("detect --color " + path("C.png") + " --depth " + path("D.png") +
                                          " --fx 615 --fy 615 --cx 320");
  EXPECT_EQ(no_cy.exit_code, 2);
  EXPECT_THAT(no_cy.output, HasSubstr("--cy: required"));
}

TEST_F(DetectCommandTest, GivenHelpThenTheOutputContractIsExplained) {
  const CommandResult run = runBondline("detect --help");
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_THAT(run.output, HasSubstr("--hsv-lo"));
  EXPECT_THAT(run.output, HasSubstr("\"position_m\": [x, y, z]"));
  EXPECT_THAT(run.output, HasSubstr("toward the camera"));
}

}  // namespace
}  // namespace bondline
