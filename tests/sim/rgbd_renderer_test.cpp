#include "bondline/sim/rgbd_renderer.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "bondline/core/units.hpp"
#include "sensing_test_support.hpp"

namespace bondline::sim {
namespace {

using testing::cameraLooking;
using testing::noiselessCamera;
using testing::wallWorld;

// The ray of pixel (x, y) in the world, not normalised (optical z component 1).
Vector3 pixelRay(const CameraIntrinsics& k, const Pose& camera, int x, int y) {
  return camera.orientation * Vector3((x - k.cx) / k.fx, (y - k.cy) / k.fy, 1.0);
}

class RgbdRendererTest : public ::testing::Test {
 protected:
  WorldParameters world = wallWorld();
  SceneRaycaster scene{world.bridge};
  PaintMap paint{scene, PaintParameters{}};

  // A square of thick resin (10 mg per 2 mm cell) centred on the wall point (6, 0, 4).
  void paintSquare(double side) {
    const double cell = paint.parameters().cell_size;
    const int cells = static_cast<int>(std::lround(side / cell));
    for (int j = 0; j < cells; ++j) {
      for (int i = 0; i < cells; ++i) {
        paint.deposit(testing::kWallFace, FacePoint((i + 0.5) * cell - 0.5 * side, (j + 0.5) * cell - 0.5 * side), 1e-5,
                      0.0);
      }
    }
  }
};

TEST_F(RgbdRendererTest, GivenObliqueWallThenEachPixelDepthIsTheAnalyticRayPlaneDistance) {
  RgbdRenderer renderer(world, noiselessCamera(), 1);
  const Pose camera = cameraLooking(Vector3(4.3, -0.4, 3.0), 0.35, -0.1);
  DepthImage depth;
  renderer.renderDepth(paint, camera, 1.5, depth);
  ASSERT_EQ(depth.width, 640);
  ASSERT_EQ(depth.height, 480);
  EXPECT_DOUBLE_EQ(depth.stamp_s, 1.5);
  const CameraIntrinsics& k = renderer.camera().intrinsics;
  int checked = 0;
  for (int y = 0; y < k.height; y += 7) {
    for (int x = 0; x < k.width; x += 7) {
      const Vector3 ray = pixelRay(k, camera, x, y);
      // Ray-plane x = 6: the optical z of the hit is (6 - x0) / ray.x, since ray has optical z = 1.
      const double expected = (6.0 - camera.position.x()) / ray.x();
      ASSERT_NEAR(depth.at(x, y), expected, 2e-6 * expected) << "pixel " << x << ", " << y;
      ++checked;
    }
  }
  EXPECT_GT(checked, 6000);
}

TEST_F(RgbdRendererTest, GivenReferenceBridgeThenEveryPixelAgreesWithTheRaycaster) {
  // Surfaces, depth and holes of the whole image against an independent per-pixel ray cast.
  WorldParameters reference;
  reference.bridge = defaultBridge();
  const SceneRaycaster raycaster(reference.bridge);
  const PaintMap empty(raycaster, PaintParameters{});
  const CameraParameters parameters = noiselessCamera();
  RgbdRenderer renderer(reference, parameters, 1);
  const CameraIntrinsics& k = parameters.intrinsics;
  for (const Pose& camera : {cameraLooking(Vector3(3.0, 1.5, 6.0), 0.4, -0.5), cameraLooking(Vector3(4.5, -1.0, 2.0), -0.3, 0.2),
                             cameraLooking(Vector3(-2.0, 2.4, 6.5), 0.0, -0.9)}) {
    DepthImage depth;
    renderer.renderDepth(empty, camera, 0.0, depth);
    int disagreements = 0;
    int measured = 0;
    for (int y = 0; y < k.height; ++y) {
      for (int x = 0; x < k.width; ++x) {
        const Vector3 ray = pixelRay(k, camera, x, y);
        const auto hit = raycaster.cast(camera.position, ray.normalized(), 1e4);
        double expected = 0.0;
        bool borderline = false;
        if (hit) {
          const double z = hit->distance / ray.norm();
          const double incidence = std::acos(std::min(1.0, std::fabs(hit->normal.dot(ray.normalized()))));
          borderline = std::fabs(incidence - parameters.grazing_hole_angle) < 1e-4 ||
                       std::fabs(z - parameters.min_range) < 1e-5 || std::fabs(z - parameters.max_range) < 1e-4;
          if (incidence <= parameters.grazing_hole_angle && z >= parameters.min_range && z <= parameters.max_range) {
            expected = z;
          }
        }
        const double rendered = depth.at(x, y);
        if (borderline) continue;
        if (expected > 0.0) ++measured;
        // A pixel centre on a box edge may land on either face; allow a handful.
        if (std::fabs(rendered - expected) > 1e-5 * std::max(1.0, expected)) ++disagreements;
      }
    }
    EXPECT_GT(measured, 10000);
    EXPECT_LE(disagreements, 20);
  }
}

TEST_F(RgbdRendererTest, GivenNoiseModelThenDepthMeanAndSpreadMatchAtSeveralDistances) {
  CameraParameters parameters;
  parameters.depth_noise_coefficient = 0.01;
  RgbdRenderer renderer(world, parameters, 9);
  DepthImage depth;
  for (const double distance : {0.5, 1.0, 2.0, 4.0, 8.0}) {
    renderer.renderDepth(paint, cameraLooking(Vector3(6.0 - distance, 0.0, 4.0), 0.0), 0.0, depth);
    // The central 300 x 300 pixels all see the wall square on.
    double sum = 0.0;
    double sum_squares = 0.0;
    double lag_product = 0.0;
    int n = 0;
    for (int y = 90; y < 390; ++y) {
      for (int x = 170; x < 470; ++x) {
        const double error = depth.at(x, y) - distance;
        sum += error;
        sum_squares += error * error;
        lag_product += error * (depth.at(x + 1, y) - distance);
        ++n;
      }
    }
    const double sigma = 0.01 * distance * distance;
    const double mean = sum / n;
    const double standard_deviation = std::sqrt(sum_squares / n - mean * mean);
    // Five standard errors: of the mean sigma / sqrt(n), of the standard deviation sigma / sqrt(2n).
    EXPECT_NEAR(mean, 0.0, 5.0 * sigma / std::sqrt(n)) << "at " << distance << " m";
    EXPECT_NEAR(standard_deviation, sigma, 5.0 * sigma / std::sqrt(2.0 * n)) << "at " << distance << " m";
    // Neighbouring pixels independent: correlation within five standard errors of 0.
    EXPECT_NEAR(lag_product / n / (sigma * sigma), 0.0, 5.0 / std::sqrt(n)) << "at " << distance << " m";
  }
}

TEST_F(RgbdRendererTest, GivenGrazingViewOfWallThenPixelsBeyondTheHoleAngleHaveNoDepth) {
  const CameraParameters parameters = noiselessCamera();
  RgbdRenderer renderer(world, parameters, 1);
  // Close to the wall, looking along it: incidence grows towards the image's left.
  const Pose camera = cameraLooking(Vector3(5.0, -3.5, 4.0), 1.2);
  DepthImage depth;
  renderer.renderDepth(paint, camera, 0.0, depth);
  const CameraIntrinsics& k = parameters.intrinsics;
  int holes = 0;
  int measured = 0;
  for (int x = 0; x < k.width; ++x) {
    const Vector3 ray = pixelRay(k, camera, x, 240).normalized();
    if (ray.x() <= 0.0) continue;
    const double incidence = std::acos(ray.x());  // the wall's normal is -x
    if (std::fabs(incidence - parameters.grazing_hole_angle) < 1e-3) continue;
    if (incidence > parameters.grazing_hole_angle) {
      EXPECT_EQ(depth.at(x, 240), 0.0F) << "column " << x;
      ++holes;
    } else {
      EXPECT_GT(depth.at(x, 240), 0.0F) << "column " << x;
      ++measured;
    }
  }
  EXPECT_GT(holes, 30);
  EXPECT_GT(measured, 30);
}

TEST_F(RgbdRendererTest, GivenWallNearerThanMinimumOrBeyondMaximumRangeThenDepthIsMissing) {
  RgbdRenderer renderer(world, noiselessCamera(), 1);
  DepthImage depth;
  renderer.renderDepth(paint, cameraLooking(Vector3(5.8, 0.0, 4.0), 0.0), 0.0, depth);  // 0.2 m
  EXPECT_EQ(depth.at(320, 240), 0.0F);
  renderer.renderDepth(paint, cameraLooking(Vector3(5.65, 0.0, 4.0), 0.0), 0.0, depth);  // 0.35 m
  EXPECT_NEAR(depth.at(320, 240), 0.35F, 1e-6);
  renderer.renderDepth(paint, cameraLooking(Vector3(-4.5, 0.0, 4.0), 0.0), 0.0, depth);  // 10.5 m
  EXPECT_EQ(depth.at(320, 240), 0.0F);
  renderer.renderDepth(paint, cameraLooking(Vector3(-3.5, 0.0, 4.0), 0.0), 0.0, depth);  // 9.5 m
  EXPECT_NEAR(depth.at(320, 240), 9.5F, 1e-5);
  // Sky: nothing hit.
  renderer.renderDepth(paint, cameraLooking(Vector3(0.0, 0.0, 4.0), 3.14159), 0.0, depth);
  EXPECT_EQ(depth.at(320, 100), 0.0F);
}

TEST_F(RgbdRendererTest, GivenPaintOnWallThenPaintedPixelsShowThePaintUnderShadingAndOthersTheConcrete) {
  // A thick 20 cm square of resin centred on the wall point (6, 0, 4).
  paintSquare(0.2);
  ASSERT_GT(paint.coverage(testing::kWallFace, FacePoint(0.0, 0.0)), 0.999);
  for (const double level : {1.0, 0.5}) {
    CameraParameters parameters = noiselessCamera();
    parameters.lighting.level = level;
    RgbdRenderer renderer(world, parameters, 1);
    ColorImage color;
    renderer.renderColor(paint, cameraLooking(Vector3(4.5, 0.0, 4.0), 0.0), 2.0, color);
    EXPECT_DOUBLE_EQ(color.stamp_s, 2.0);
    const LightingParameters& light = parameters.lighting;
    const double shade =
        level * (light.ambient + light.diffuse * std::max(0.0, -light.direction_to_light.normalized().x()));
    const std::uint8_t* centre = color.pixel(320, 240);
    const Vector3 paint_linear = paint.parameters().color_linear;
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(centre[c], linearToSrgb(shade * paint_linear[c]), 1.0) << "channel " << c << ", level " << level;
    }
    // 0.3 m off the blob: concrete.
    const std::uint8_t* concrete = color.pixel(320 + 123, 240);
    const Vector3 albedo = world.bridge[0].material.color;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(concrete[c], linearToSrgb(shade * albedo[c]), 1.0);
    // Safety orange stays orange: red well above green, green above blue.
    EXPECT_GT(centre[0], centre[1] + 60);
    EXPECT_GT(centre[1], centre[2]);
  }
}

TEST_F(RgbdRendererTest, GivenColorNoiseThenChannelSpreadMatchesAndTheSeedRepeatsIt) {
  CameraParameters parameters;
  parameters.color_noise = 3.0;
  const Pose camera = cameraLooking(Vector3(4.0, 0.0, 4.0), 0.0);
  RgbdRenderer first(world, parameters, 5);
  RgbdRenderer again(world, parameters, 5);
  ColorImage a;
  ColorImage b;
  first.renderColor(paint, camera, 0.0, a);
  again.renderColor(paint, camera, 0.0, b);
  EXPECT_EQ(a.rgb, b.rgb);
  first.renderColor(paint, camera, 0.0, b);
  EXPECT_NE(a.rgb, b.rgb);  // the stream moves on
  const double base = linearToSrgb(0.62 * (parameters.lighting.ambient +
                                           parameters.lighting.diffuse *
                                               std::max(0.0, -parameters.lighting.direction_to_light.normalized().x())));
  double sum = 0.0;
  double sum_squares = 0.0;
  int n = 0;
  for (int y = 100; y < 380; ++y) {
    for (int x = 100; x < 540; ++x) {
      const double error = a.pixel(x, y)[0] - base;
      sum += error;
      sum_squares += error * error;
      ++n;
    }
  }
  const double mean = sum / n;
  // Rounding to whole levels adds 1/12 level^2 of variance.
  const double expected = std::sqrt(3.0 * 3.0 + 1.0 / 12.0);
  EXPECT_NEAR(mean, 0.0, 0.05);
  EXPECT_NEAR(std::sqrt(sum_squares / n - mean * mean), expected, 5.0 * expected / std::sqrt(2.0 * n));
}

TEST_F(RgbdRendererTest, GivenResinFilmThenDepthIsThatMuchNearer) {
  paintSquare(0.1);
  const double film = paint.thickness(testing::kWallFace, FacePoint(0.0, 0.0));
  EXPECT_GT(film, 1e-3);  // 10 mg on 4 mm^2
  RgbdRenderer renderer(world, noiselessCamera(), 1);
  DepthImage depth;
  renderer.renderDepth(paint, cameraLooking(Vector3(5.0, 0.0, 4.0), 0.0), 0.0, depth);
  EXPECT_NEAR(depth.at(320, 240), 1.0 - film, 1e-5);
  EXPECT_NEAR(depth.at(320 + 200, 240), 1.0, 1e-5);
}

TEST_F(RgbdRendererTest, GivenOnePoseThenFrameRenderEqualsSeparateColourAndDepth) {
  RgbdRenderer combined(world, noiselessCamera(), 1);
  RgbdRenderer separate(world, noiselessCamera(), 1);
  const Pose camera = cameraLooking(Vector3(4.0, 1.0, 3.0), -0.4, 0.2);
  RgbdFrame frame;
  combined.render(paint, camera, 3.0, frame);
  ColorImage color;
  DepthImage depth;
  separate.renderColor(paint, camera, 3.0, color);
  separate.renderDepth(paint, camera, 3.0, depth);
  EXPECT_EQ(frame.color.rgb, color.rgb);
  EXPECT_EQ(frame.depth.depth_m, depth.depth_m);
  EXPECT_EQ(frame.intrinsics.fx, 615.0);
  EXPECT_TRUE(frame.camera_in_world.position.isApprox(camera.position));
}

TEST_F(RgbdRendererTest, GivenPaintMapOfAnotherSceneThenRenderingRefuses) {
  RgbdRenderer renderer(world, noiselessCamera(), 1);
  WorldParameters other;
  other.bridge = defaultBridge();
  const SceneRaycaster other_scene(other.bridge);
  const PaintMap foreign(other_scene, PaintParameters{});
  ColorImage color;
  EXPECT_THROW(renderer.renderColor(foreign, cameraLooking(Vector3::Zero(), 0.0), 0.0, color), std::invalid_argument);
}

}  // namespace
}  // namespace bondline::sim
