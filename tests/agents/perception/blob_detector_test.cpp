#include "bondline/agents/perception/blob_detector.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "bondline/core/units.hpp"
#include "support/synthetic_rgbd_frame.hpp"

namespace bondline::perception {
namespace {

using testing::renderSyntheticFrame;
using testing::SyntheticDisc;
using testing::SyntheticScene;

SyntheticScene sceneAt(double distance_m, double lighting = 1.0, std::uint64_t seed = 1) {
  SyntheticScene scene;
  scene.discs.front().center_m = Vector3(0.1, -0.05, distance_m);
  scene.lighting = lighting;
  scene.seed = seed;
  return scene;
}

std::vector<ImageBlob> detect(const SyntheticScene& scene, const BlobDetectorParameters& parameters = {}) {
  BlobDetector detector(parameters);
  MaskImage mask;
  const RgbdFrame frame = renderSyntheticFrame(scene);
  auto result = detector.detect(frame.color, mask);
  EXPECT_TRUE(result.ok()) << result.message();
  return result.value();
}

TEST(BlobDetectorTest, GivenAFaceOnDiscThenCentreAndRadiusMatchItsProjection) {
  for (const double distance : {1.0, 1.5, 2.0}) {
    const SyntheticScene scene = sceneAt(distance);
    const std::vector<ImageBlob> blobs = detect(scene);
    ASSERT_EQ(blobs.size(), 1u) << distance;
    const Vector3& center = scene.discs.front().center_m;
    const double u = scene.intrinsics.fx * center.x() / center.z() + scene.intrinsics.cx;
    const double v = scene.intrinsics.fy * center.y() / center.z() + scene.intrinsics.cy;
    const double radius = scene.intrinsics.fx * scene.discs.front().radius_m / center.z();
    EXPECT_NEAR(blobs[0].u, u, 0.3) << distance;
    EXPECT_NEAR(blobs[0].v, v, 0.3) << distance;
    EXPECT_NEAR(blobs[0].radius_px, radius, 0.03 * radius + 0.6) << distance;
    EXPECT_NEAR(blobs[0].area_px, kPi * radius * radius, 0.06 * kPi * radius * radius) << distance;
    // A disc's moments: variance r^2/4 in every direction.
    EXPECT_NEAR(blobs[0].covariance_uu, 0.25 * radius * radius, 0.06 * 0.25 * radius * radius);
    EXPECT_NEAR(blobs[0].covariance_uv, 0.0, 0.01 * radius * radius);
  }
}

TEST(BlobDetectorTest, GivenBrightToDimLightThenTheDefaultThresholdsFindTheOrangeDisc) {
  for (const double lighting : {1.3, 1.0, 0.6, 0.35, 0.25}) {
    const std::vector<ImageBlob> blobs = detect(sceneAt(1.5, lighting, 3));
    ASSERT_EQ(blobs.size(), 1u) << "lighting " << lighting;
    EXPECT_NEAR(blobs[0].radius_px, 615.0 * 0.125 / 1.5, 2.0) << "lighting " << lighting;
  }
}

TEST(BlobDetectorTest, GivenNoPaintThenNoBlob) {
  SyntheticScene scene = sceneAt(1.5);
  scene.discs.front().radius_m = 0.0;
  EXPECT_TRUE(detect(scene).empty());
}

TEST(BlobDetectorTest, GivenAnotherColourThenTheDefaultThresholdsIgnoreItAndMatchingOnesFindIt) {
  SyntheticScene scene = sceneAt(1.5);
  scene.paint_rgb = {30, 90, 220};  // blue: hue about 109 in OpenCV units
  EXPECT_TRUE(detect(scene).empty());
  BlobDetectorParameters blue;
  blue.hsv_low = HsvColor{100.0, 150.0, 50.0};
  blue.hsv_high = HsvColor{120.0, 255.0, 255.0};
  EXPECT_EQ(detect(scene, blue).size(), 1u);
}

TEST(BlobDetectorTest, GivenAWrappingHueRangeThenARedDiscIsFound) {
  SyntheticScene scene = sceneAt(1.5);
  scene.paint_rgb = {220, 20, 40};  // red just below 180/0
  BlobDetectorParameters red;
  red.hsv_low = HsvColor{170.0, 150.0, 50.0};
  red.hsv_high = HsvColor{10.0, 255.0, 255.0};
  EXPECT_EQ(detect(scene, red).size(), 1u);
}

TEST(BlobDetectorTest, GivenTwoDiscsThenTheLargerComesFirst) {
  SyntheticScene scene = sceneAt(1.5);
  scene.discs.push_back(SyntheticDisc{Vector3(-0.4, 0.1, 1.5), 0.18});
  const std::vector<ImageBlob> blobs = detect(scene);
  ASSERT_EQ(blobs.size(), 2u);
  EXPECT_GT(blobs[0].area_px, blobs[1].area_px);
  EXPECT_LT(blobs[0].u, 320.0);  // the larger one is on the left
}

TEST(BlobDetectorTest, GivenBlobsBelowTheAreaLimitThenTheyAreIgnored) {
  SyntheticScene scene = sceneAt(1.5);
  scene.discs.front().radius_m = 0.01;  // ~4 px radius: ~50 px^2
  EXPECT_TRUE(detect(scene).empty());
}

TEST(BlobDetectorTest, GivenATiltedDiscThenTheMomentsDescribeItsEllipse) {
  SyntheticScene scene = sceneAt(1.5);
  scene.discs.front().center_m = Vector3(0.0, 0.0, 1.5);  // on the axis: perspective keeps the ratio
  scene.plane_normal = testing::tiltedNormal(0.0, degreesToRadians(60.0));  // foreshortened along u
  const std::vector<ImageBlob> blobs = detect(scene);
  ASSERT_EQ(blobs.size(), 1u);
  const double ratio = blobs[0].covariance_uu / blobs[0].covariance_vv;
  EXPECT_NEAR(ratio, 0.25, 0.02);  // cos^2(60 deg)
}

// The specular highlight of glossy resin makes a hole in the mask at the
// blob's centre. SimpleBlobDetector tests the mask at the centre and loses
// the blob; the contour detector keeps it, centred.
TEST(BlobDetectorTest, GivenAHighlightAtTheCentreThenOnlyTheContourDetectorKeepsTheBlob) {
  SyntheticScene scene = sceneAt(1.5);
  scene.discs.front().highlight_radius_m = 0.02;
  const std::vector<ImageBlob> by_contours = detect(scene);
  ASSERT_EQ(by_contours.size(), 1u);
  EXPECT_NEAR(by_contours[0].radius_px, 615.0 * 0.125 / 1.5, 2.0);
  BlobDetectorParameters simple;
  simple.method = BlobDetectionMethod::simple_blob_detector;
  EXPECT_TRUE(detect(scene, simple).empty());
}

TEST(BlobDetectorTest, GivenTheSimpleBlobDetectorThenAPlainDiscIsFoundAsByContours) {
  const SyntheticScene scene = sceneAt(1.5);
  BlobDetectorParameters simple;
  simple.method = BlobDetectionMethod::simple_blob_detector;
  const std::vector<ImageBlob> a = detect(scene);
  const std::vector<ImageBlob> b = detect(scene, simple);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_NEAR(a[0].u, b[0].u, 0.5);
  EXPECT_NEAR(a[0].v, b[0].v, 0.5);
  EXPECT_NEAR(a[0].radius_px, b[0].radius_px, 1.5);
}

// The mask is computed coarse to fine; it must equal a full-resolution
// segmentation wherever there is paint.
TEST(BlobDetectorTest, GivenTheCoarseToFineMaskThenEveryPaintPixelIsMarked) {
  const SyntheticScene scene = sceneAt(1.0, 0.5, 5);
  const RgbdFrame frame = renderSyntheticFrame(scene);
  BlobDetector detector{BlobDetectorParameters{}};
  MaskImage mask;
  ASSERT_TRUE(detector.computeMask(frame.color, mask).ok());
  const Vector3& center = scene.discs.front().center_m;
  const double u0 = 615.0 * center.x() / center.z() + 320.0, v0 = 615.0 * center.y() / center.z() + 240.0;
  const double radius = 615.0 * scene.discs.front().radius_m / center.z();
  int inside = 0, marked_inside = 0, marked_outside = 0;
  for (int v = 0; v < mask.height; ++v) {
    for (int u = 0; u < mask.width; ++u) {
      const double distance = std::hypot(u - u0, v - v0);
      if (distance < radius - 1.0) {
        ++inside;
        marked_inside += mask.at(u, v) != 0;
      } else if (distance > radius + 1.0) {
        marked_outside += mask.at(u, v) != 0;
      }
    }
  }
  EXPECT_EQ(marked_inside, inside);
  EXPECT_EQ(marked_outside, 0);
}

TEST(BlobDetectorTest, GivenAColourBufferOfTheWrongSizeThenTheFrameIsRejected) {
  ColorImage image;
  image.width = 640;
  image.height = 480;
  image.rgb.resize(640 * 480);  // one byte per pixel
  BlobDetector detector{BlobDetectorParameters{}};
  MaskImage mask;
  const auto result = detector.detect(image, mask);
  EXPECT_EQ(result.code(), PerceptionCode::invalid_input);
  EXPECT_NE(result.message().find("expected 3 per pixel"), std::string::npos);
}

}  // namespace
}  // namespace bondline::perception
