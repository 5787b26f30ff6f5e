#include "bondline/sim/spray_nozzle.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "bondline/core/units.hpp"
#include "sensing_test_support.hpp"

namespace bondline::sim {
namespace {

// Second moments of the paint on a face, in face coordinates (u along -y of
// the world for the wall, v along z).
struct BlobShape {
  FacePoint mean = FacePoint::Zero();
  FacePoint standard_deviation = FacePoint::Zero();
};

BlobShape shapeOf(const PaintMap& paint, int face) {
  double mass = 0.0;
  FacePoint sum = FacePoint::Zero();
  FacePoint sum_squares = FacePoint::Zero();
  paint.forEachCell(face, [&](const FacePoint& centre, const PaintCell& cell) {
    mass += cell.mass_kg;
    sum += cell.mass_kg * centre;
    sum_squares += cell.mass_kg * centre.cwiseProduct(centre);
  });
  BlobShape shape;
  shape.mean = sum / mass;
  shape.standard_deviation = (sum_squares / mass - shape.mean.cwiseProduct(shape.mean)).cwiseSqrt();
  return shape;
}

class SprayNozzleTest : public ::testing::Test {
 protected:
  explicit SprayNozzleTest(double gravity = 0.0) : world(testing::wallWorld(gravity)), scene(world.bridge) {
    sprayer.nozzle_position = Vector3::Zero();
  }

  // Sprays for `duration` seconds in 1 ms steps from a body moving at `velocity`.
  void spray(SprayNozzle& nozzle, PaintMap& paint, Pose body, const Vector3& velocity, double start_s,
             double duration_s) {
    const double dt = 0.001;
    const int steps = static_cast<int>(std::lround(duration_s / dt));
    for (int k = 1; k <= steps; ++k) {
      body.position += velocity * dt;
      nozzle.update(true, body, velocity, Vector3::Zero(), start_s + k * dt, dt, scene, paint);
    }
  }

  WorldParameters world;
  SceneRaycaster scene;
  SprayerPayloadParameters sprayer;
};

class SprayNozzleUnderGravityTest : public SprayNozzleTest {
 protected:
  SprayNozzleUnderGravityTest() : SprayNozzleTest(9.80665) {}
};

TEST_F(SprayNozzleTest, GivenNozzleFacingWallThenBlobCentroidIsWhereTheAxisMeetsTheWall) {
  PaintMap paint(scene, PaintParameters::fromSprayer(sprayer));
  SprayNozzle nozzle(sprayer, world.gravity, 1, "nozzle");
  spray(nozzle, paint, Pose{Vector3(5.0, 0.3, 4.0), Quaternion::Identity()}, Vector3::Zero(), 0.0, 1.0);
  ASSERT_TRUE(paint.centroid().has_value());
  EXPECT_NEAR((*paint.centroid() - Vector3(6.0, 0.3, 4.0)).norm(), 0.0, 1.5e-3);
  // All the resin landed: 1 s at the flow rate.
  EXPECT_NEAR(paint.totalMass(), sprayer.flow_rate, 1e-6);
  EXPECT_NEAR(nozzle.resinMass(), sprayer.resin_mass - sprayer.flow_rate, 1e-6);
  EXPECT_NEAR(nozzle.lostMass(), 0.0, 1e-12);
  // A uniform disc of radius d tan(alpha): standard deviation r / 2 per axis.
  const double radius = 1.0 * std::tan(sprayer.cone_half_angle);
  const BlobShape shape = shapeOf(paint, testing::kWallFace);
  EXPECT_NEAR(shape.standard_deviation.x(), 0.5 * radius, 0.05 * 0.5 * radius);
  EXPECT_NEAR(shape.standard_deviation.y(), 0.5 * radius, 0.05 * 0.5 * radius);
  EXPECT_NEAR(paint.paintedArea(), kPi * radius * radius, 0.1 * kPi * radius * radius);
}

TEST_F(SprayNozzleUnderGravityTest, GivenGravityThenBlobDropsByTheBallisticFall) {
  PaintMap paint(scene, PaintParameters::fromSprayer(sprayer));
  SprayNozzle nozzle(sprayer, world.gravity, 1, "nozzle");
  spray(nozzle, paint, Pose{Vector3(5.0, 0.0, 4.0), Quaternion::Identity()}, Vector3::Zero(), 0.0, 0.5);
  const double flight_time = 1.0 / sprayer.droplet_speed;
  const double drop = 0.5 * world.gravity * flight_time * flight_time;  // 3.4 cm
  EXPECT_NEAR(paint.centroid()->z(), 4.0 - drop, 1.5e-3);
  EXPECT_NEAR(paint.centroid()->y(), 0.0, 1.5e-3);
}

TEST_F(SprayNozzleTest, GivenObliqueSprayThenBlobIsElongatedAlongTheTilt) {
  PaintMap paint(scene, PaintParameters::fromSprayer(sprayer));
  SprayNozzle nozzle(sprayer, world.gravity, 2, "nozzle");
  const double yaw = 0.7;
  spray(nozzle, paint, Pose{Vector3(5.0, 0.0, 4.0), quaternionFromEuler(0.0, 0.0, yaw)}, Vector3::Zero(), 0.0, 1.0);
  EXPECT_NEAR(paint.centroid()->y(), std::tan(yaw), 3e-3);
  const BlobShape shape = shapeOf(paint, testing::kWallFace);
  // A ray turned by delta more lands d / cos^2(yaw) * delta farther along the
  // tilt, while across it the spread is (d / cos(yaw)) * delta: the blob is
  // longer by 1 / cos(yaw) along the wall's horizontal (u) than up it (v).
  const double ratio = shape.standard_deviation.x() / shape.standard_deviation.y();
  EXPECT_NEAR(ratio, 1.0 / std::cos(yaw), 0.05 / std::cos(yaw));
  EXPECT_NEAR(shape.standard_deviation.y(), 0.5 * std::tan(sprayer.cone_half_angle) / std::cos(yaw), 0.002);
}

TEST_F(SprayNozzleTest, GivenMotionWhileSprayingThenBlobIsSmearedAlongTheMotion) {
  PaintMap paint(scene, PaintParameters::fromSprayer(sprayer));
  SprayNozzle nozzle(sprayer, world.gravity, 3, "nozzle");
  const Vector3 velocity(0.0, 0.5, 0.0);
  spray(nozzle, paint, Pose{Vector3(5.0, -0.25, 4.0), Quaternion::Identity()}, velocity, 0.0, 1.0);
  const BlobShape shape = shapeOf(paint, testing::kWallFace);
  // A 0.5 m sweep: a uniform smear has standard deviation 0.5 / sqrt(12) = 0.144 m.
  EXPECT_NEAR(shape.standard_deviation.x(), 0.144, 0.015);
  EXPECT_NEAR(shape.standard_deviation.y(), 0.5 * std::tan(sprayer.cone_half_angle), 0.004);
  // The droplets inherit the sideways velocity: the smear is shifted by v * flight time.
  EXPECT_NEAR(paint.centroid()->y(), 0.0 + 0.5 * (1.0 / sprayer.droplet_speed), 0.01);
}

TEST_F(SprayNozzleTest, GivenEmptyCanisterThenNothingIsDeposited) {
  sprayer.resin_mass = 0.0;
  PaintMap paint(scene, PaintParameters::fromSprayer(sprayer));
  SprayNozzle nozzle(sprayer, world.gravity, 1, "nozzle");
  spray(nozzle, paint, Pose{Vector3(5.0, 0.0, 4.0), Quaternion::Identity()}, Vector3::Zero(), 0.0, 0.5);
  EXPECT_EQ(paint.totalMass(), 0.0);
  EXPECT_EQ(paint.revision(), 0u);
  EXPECT_FALSE(nozzle.spraying());
}

TEST_F(SprayNozzleTest, GivenCanisterRunningDryThenExactlyItsResinIsSprayedAndSprayingStops) {
  sprayer.resin_mass = 0.001;  // a quarter second at the flow rate
  PaintMap paint(scene, PaintParameters::fromSprayer(sprayer));
  SprayNozzle nozzle(sprayer, world.gravity, 1, "nozzle");
  spray(nozzle, paint, Pose{Vector3(5.0, 0.0, 4.0), Quaternion::Identity()}, Vector3::Zero(), 0.0, 0.5);
  EXPECT_NEAR(paint.totalMass(), 0.001, 1e-9);
  EXPECT_EQ(nozzle.resinMass(), 0.0);
  EXPECT_FALSE(nozzle.spraying());
  EXPECT_LT(*paint.lastDepositTime(), 0.25 + 0.001 + 1.0 / sprayer.droplet_speed + 1e-3);
}

TEST_F(SprayNozzleTest, GivenSprayCommandOffOrWallOutOfRangeThenNothingLands) {
  PaintMap paint(scene, PaintParameters::fromSprayer(sprayer));
  SprayNozzle nozzle(sprayer, world.gravity, 1, "nozzle");
  nozzle.update(false, Pose{Vector3(5.0, 0.0, 4.0), Quaternion::Identity()}, Vector3::Zero(), Vector3::Zero(), 0.001,
                0.001, scene, paint);
  EXPECT_EQ(nozzle.emittedMass(), 0.0);
  // 3 m from the wall, beyond the 2 m range: emitted and lost.
  spray(nozzle, paint, Pose{Vector3(3.0, 0.0, 4.0), Quaternion::Identity()}, Vector3::Zero(), 0.0, 0.1);
  EXPECT_EQ(paint.totalMass(), 0.0);
  EXPECT_NEAR(nozzle.lostMass(), nozzle.emittedMass(), 1e-15);
  EXPECT_GT(nozzle.emittedMass(), 0.0);
}

TEST_F(SprayNozzleTest, GivenSprayAtKnownTimesThenDepositsAreStampedWithTheirArrival) {
  PaintMap paint(scene, PaintParameters::fromSprayer(sprayer));
  SprayNozzle nozzle(sprayer, world.gravity, 4, "nozzle");
  spray(nozzle, paint, Pose{Vector3(5.0, 0.0, 4.0), Quaternion::Identity()}, Vector3::Zero(), 2.0, 0.5);
  const double flight = 1.0 / sprayer.droplet_speed;  // on the axis; the cone's edge is 0.1 % longer
  EXPECT_NEAR(*paint.firstDepositTime(), 2.0 + flight, 1.5e-3);
  EXPECT_NEAR(*paint.lastDepositTime(), 2.5 + flight, 1.5e-3);
  paint.forEachCell(testing::kWallFace, [&](const FacePoint&, const PaintCell& cell) {
    EXPECT_GE(cell.first_deposit_s, *paint.firstDepositTime());
    EXPECT_LE(cell.first_deposit_s, *paint.lastDepositTime());
  });
}

TEST_F(SprayNozzleTest, GivenSameSeedThenSprayIsRepeatable) {
  const auto run = [&](std::uint64_t seed) {
    PaintMap paint(scene, PaintParameters::fromSprayer(sprayer));
    SprayNozzle nozzle(sprayer, world.gravity, seed, "nozzle");
    spray(nozzle, paint, Pose{Vector3(5.0, 0.0, 4.0), Quaternion::Identity()}, Vector3::Zero(), 0.0, 0.1);
    return *paint.centroid();
  };
  EXPECT_EQ(run(7), run(7));
  EXPECT_NE(run(7), run(8));
}

}  // namespace
}  // namespace bondline::sim
