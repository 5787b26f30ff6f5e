#include "bondline/sim/scene_raycaster.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "bondline/core/random.hpp"
#include "bondline/core/units.hpp"
#include "sensing_test_support.hpp"

namespace bondline::sim {
namespace {

TEST(SceneRaycasterTest, GivenRayTowardsWallThenHitCarriesDistanceFaceNormalAndFacePoint) {
  const SceneRaycaster scene(testing::wallWorld().bridge);
  const auto hit = scene.cast(Vector3(4.0, 0.5, 3.0), Vector3::UnitX(), 10.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->distance, 2.0, 1e-12);
  EXPECT_EQ(hit->element, 0);
  EXPECT_EQ(hit->face, testing::kWallFace);
  EXPECT_EQ(hit->face, SceneRaycaster::faceIndex(0, BoxSide::minus_x));
  EXPECT_NEAR((hit->normal - Vector3(-1.0, 0.0, 0.0)).norm(), 0.0, 1e-12);
  const SceneFace& face = scene.face(hit->face);
  EXPECT_NEAR((face.pointAt(hit->face_point) - Vector3(6.0, 0.5, 3.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(face.half_u, 4.0, 1e-12);
  EXPECT_NEAR(face.half_v, 4.0, 1e-12);
}

TEST(SceneRaycasterTest, GivenRotatedBoxWhenCastAtRandomThenHitsLieOnTheReportedFaceAndAreNearest) {
  BridgeElement girder{"girder", Vector3(1.0, 2.5, 7.6), Vector3(3.0, 0.8, 0.6),
                       quaternionFromEuler(0.2, degreesToRadians(22.0), 0.4), SurfaceMaterial{}};
  const SceneRaycaster scene({girder});
  RandomStream random(3, "raycaster_test");
  int hits = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Vector3 origin = girder.center + random.gaussianVector(2.0) + Vector3(0.0, 0.0, 3.0);
    const Vector3 target = girder.center + random.gaussianVector(0.5);
    const Vector3 direction = (target - origin).normalized();
    const auto hit = scene.cast(origin, direction, 100.0);
    if (!hit || hit->isGround()) continue;
    ++hits;
    const SceneFace& face = scene.face(hit->face);
    // On the face's plane, inside its rectangle, facing the ray.
    EXPECT_NEAR((hit->point - face.center).dot(face.normal), 0.0, 1e-9);
    EXPECT_LE(std::abs(hit->face_point.x()), face.half_u + 1e-9);
    EXPECT_LE(std::abs(hit->face_point.y()), face.half_v + 1e-9);
    EXPECT_LT(direction.dot(face.normal), 0.0);
    // Nothing of the box lies before the hit: a point just before it is outside.
    const Vector3 before = hit->point - 1e-6 * direction;
    const Vector3 local = girder.orientation.conjugate() * (before - girder.center);
    EXPECT_TRUE((local.cwiseAbs() - 0.5 * girder.size).maxCoeff() > 0.0);
  }
  EXPECT_GT(hits, 200);
}

TEST(SceneRaycasterTest, GivenRayFromInsideBoxOrAwayOrTooShortThenNoBoxHit) {
  const SceneRaycaster scene(testing::wallWorld().bridge);
  EXPECT_FALSE(scene.cast(Vector3(7.0, 0.0, 4.0), Vector3::UnitX(), 10.0).has_value());
  EXPECT_FALSE(scene.cast(Vector3(4.0, 0.0, 4.0), -Vector3::UnitX(), 10.0).has_value());
  EXPECT_FALSE(scene.cast(Vector3(4.0, 0.0, 4.0), Vector3::UnitX(), 1.99).has_value());
}

TEST(SceneRaycasterTest, GivenRayDownwardsThenGroundIsHitWithWorldCoordinates) {
  const SceneRaycaster scene({});
  const Vector3 direction = Vector3(1.0, 0.0, -1.0).normalized();
  const auto hit = scene.cast(Vector3(0.0, 1.0, 2.0), direction, 10.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_TRUE(hit->isGround());
  EXPECT_NEAR(hit->distance, 2.0 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(hit->face_point.x(), 2.0, 1e-12);
  EXPECT_NEAR(hit->face_point.y(), 1.0, 1e-12);
  EXPECT_FALSE(scene.cast(Vector3(0.0, 0.0, 2.0), Vector3::UnitZ(), 10.0).has_value());
}

TEST(SceneRaycasterTest, GivenBoxFacesThenEachFrameIsRightHandedWithOutwardNormal) {
  BridgeElement element{"box", Vector3(1.0, 2.0, 3.0), Vector3(1.0, 2.0, 3.0), quaternionFromEuler(0.3, -0.2, 1.1), {}};
  for (const SceneFace& face : boxFaces(element, 0)) {
    EXPECT_NEAR((face.u_axis.cross(face.v_axis) - face.normal).norm(), 0.0, 1e-12);
    EXPECT_GT((face.center - element.center).dot(face.normal), 0.0);
    const Pose frame = face.frame();
    EXPECT_NEAR((frame.orientation * Vector3::UnitZ() - face.normal).norm(), 0.0, 1e-9);
  }
}

}  // namespace
}  // namespace bondline::sim
