#include "bondline/sim/paint_map.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "bondline/core/random.hpp"
#include "sensing_test_support.hpp"

namespace bondline::sim {
namespace {

class PaintMapTest : public ::testing::Test {
 protected:
  SceneRaycaster scene{testing::wallWorld().bridge};
  PaintParameters parameters;  // 2 mm cells
  const SceneFace& wall() const { return scene.face(testing::kWallFace); }
};

TEST_F(PaintMapTest, GivenNoDepositThenEverythingIsEmpty) {
  const PaintMap paint(scene, parameters);
  EXPECT_EQ(paint.totalMass(), 0.0);
  EXPECT_FALSE(paint.centroid().has_value());
  EXPECT_FALSE(paint.firstDepositTime().has_value());
  EXPECT_EQ(paint.paintedArea(), 0.0);
  EXPECT_FALSE(paint.hasPaint(testing::kWallFace));
  EXPECT_EQ(paint.coverage(testing::kWallFace, FacePoint::Zero()), 0.0);
  EXPECT_EQ(paint.patchOverlap(testing::kWallFace, FacePoint::Zero(), 0.0, 0.04).painted_fraction, 0.0);
}

TEST_F(PaintMapTest, GivenDepositsThenMassCentroidAreaAndTimesFollow) {
  PaintMap paint(scene, parameters);
  // Equal masses at two points 0.1 m apart along u, each in its own cell.
  paint.deposit(testing::kWallFace, FacePoint(-0.0501, 0.0201), 1e-4, 3.0);
  paint.deposit(testing::kWallFace, FacePoint(0.0501, 0.0201), 1e-4, 2.0);
  paint.deposit(testing::kWallFace, FacePoint(0.0505, 0.0205), 2e-4, 5.0);  // same cell as the second
  EXPECT_NEAR(paint.totalMass(), 4e-4, 1e-15);
  EXPECT_NEAR(paint.paintedArea(), 2 * 0.002 * 0.002, 1e-15);
  EXPECT_EQ(paint.paintedCellCount(), 2u);
  EXPECT_DOUBLE_EQ(*paint.firstDepositTime(), 2.0);
  EXPECT_DOUBLE_EQ(*paint.lastDepositTime(), 5.0);
  // The worklife of a cell starts at its first deposit.
  EXPECT_DOUBLE_EQ(paint.cell(testing::kWallFace, FacePoint(0.0501, 0.0201))->first_deposit_s, 2.0);
  // Centroid: cell centres are at u = -0.051 and u = 0.051, v = 0.021, weighted 1:3.
  const Vector3 expected = wall().pointAt(FacePoint(0.25 * -0.051 + 0.75 * 0.051, 0.021));
  EXPECT_NEAR((*paint.centroid() - expected).norm(), 0.0, 1e-12);
  EXPECT_NEAR(paint.centroid()->x(), 6.0, 1e-12);  // on the wall
}

TEST_F(PaintMapTest, GivenThickFilmThenCoverageSaturatesAndBlendIsThePaint) {
  PaintMap paint(scene, parameters);
  const FacePoint point(1.0, -2.0);
  const double cell_area = parameters.cell_size * parameters.cell_size;
  // One hiding thickness: coverage 1 - 1/e.
  paint.deposit(testing::kWallFace, point, parameters.hiding_thickness * parameters.resin_density * cell_area, 0.0);
  EXPECT_NEAR(paint.coverage(testing::kWallFace, point), 1.0 - std::exp(-1.0), 1e-6);
  EXPECT_NEAR(paint.thickness(testing::kWallFace, point), parameters.hiding_thickness, 1e-9);
  paint.deposit(testing::kWallFace, point, 20 * parameters.hiding_thickness * parameters.resin_density * cell_area, 0.0);
  EXPECT_NEAR(paint.coverage(testing::kWallFace, point), 1.0, 1e-6);
  const Vector3 blended = paint.blend(testing::kWallFace, point, Vector3(0.6, 0.6, 0.6));
  EXPECT_NEAR((blended - parameters.color_linear).norm(), 0.0, 1e-6);
  // Neighbouring cell untouched.
  EXPECT_EQ(paint.coverage(testing::kWallFace, point + FacePoint(0.002, 0.0)), 0.0);
}

TEST_F(PaintMapTest, GivenPointOutsideFaceThenDepositLandsInTheEdgeCell) {
  PaintMap paint(scene, parameters);
  paint.deposit(testing::kWallFace, FacePoint(4.0, -4.0), 1e-5, 0.0);  // exactly on a corner
  ASSERT_TRUE(paint.hasPaint(testing::kWallFace));
  const PaintMap::Bounds& bounds = paint.paintedBounds(testing::kWallFace);
  EXPECT_LE(bounds.max.x(), 4.0 + 1e-12);
  EXPECT_GE(bounds.min.y(), -4.0 - 1e-12);
  EXPECT_NE(paint.cell(testing::kWallFace, FacePoint(3.999, -3.999)), nullptr);
}

TEST_F(PaintMapTest, GivenInvalidDepositsThenTheyAreIgnored) {
  PaintMap paint(scene, parameters);
  paint.deposit(testing::kWallFace, FacePoint::Zero(), -1e-5, 0.0);
  paint.deposit(testing::kWallFace, FacePoint::Zero(), std::nan(""), 0.0);
  paint.deposit(testing::kWallFace, FacePoint(std::nan(""), 0.0), 1e-5, 0.0);
  paint.deposit(99, FacePoint::Zero(), 1e-5, 0.0);
  EXPECT_EQ(paint.revision(), 0u);
  EXPECT_EQ(paint.totalMass(), 0.0);
}

TEST_F(PaintMapTest, GivenPaintedSquareWhenPatchesOverlapItThenFractionIsTheOverlapArea) {
  PaintMap paint(scene, parameters);
  // A 10 cm square of paint, [0, 0.1) x [0, 0.1), first touched at t = 1 and later.
  for (int j = 0; j < 50; ++j) {
    for (int i = 0; i < 50; ++i) {
      paint.deposit(testing::kWallFace, FacePoint((i + 0.5) * 0.002, (j + 0.5) * 0.002), 1e-6, 1.0 + 0.001 * i);
    }
  }
  EXPECT_NEAR(paint.paintedArea(), 0.01, 1e-12);
  // Fully inside.
  const PatchOverlap inside = paint.patchOverlap(testing::kWallFace, FacePoint(0.05, 0.05), 0.3, 0.04);
  EXPECT_NEAR(inside.painted_fraction, 1.0, 1e-12);
  EXPECT_NEAR(inside.mass_kg, 1e-6 / (0.002 * 0.002) * 0.04 * 0.04, 1e-9);
  EXPECT_NEAR(inside.mean_thickness_m, 1e-6 / (0.002 * 0.002) / parameters.resin_density, 1e-9);
  ASSERT_TRUE(inside.first_deposit_s.has_value());
  EXPECT_GE(*inside.first_deposit_s, 1.0);
  // Centred on the square's corner, unrotated: a quarter on paint.
  EXPECT_NEAR(paint.patchOverlap(testing::kWallFace, FacePoint(0.1, 0.1), 0.0, 0.04).painted_fraction, 0.25, 0.01);
  // Centred on an edge, turned 45 degrees: half.
  EXPECT_NEAR(paint.patchOverlap(testing::kWallFace, FacePoint(0.05, 0.1), 0.785398, 0.04).painted_fraction, 0.5,
              0.02);
  // Off the paint.
  const PatchOverlap outside = paint.patchOverlap(testing::kWallFace, FacePoint(0.5, 0.5), 0.0, 0.04);
  EXPECT_EQ(outside.painted_fraction, 0.0);
  EXPECT_FALSE(outside.first_deposit_s.has_value());
  // The earliest deposit under a patch at the square's left edge is the first one.
  EXPECT_NEAR(*paint.patchOverlap(testing::kWallFace, FacePoint(0.0, 0.05), 0.0, 0.02).first_deposit_s, 1.0, 1e-12);
}

TEST_F(PaintMapTest, GivenThickBlobInThinOversprayWhenAMinimumFilmIsSetThenOnlyTheBlobCounts) {
  PaintMap paint(scene, parameters);
  // A 4 cm square of 0.5 mm film, [0, 0.04)^2, deposited at t = 2, inside a
  // 20 cm square of one-droplet overspray (2e-7 kg per 2 mm cell: 43 um)
  // deposited at t = 1.
  const double cell_area = 0.002 * 0.002;
  const double thick_mass = 5e-4 * parameters.resin_density * cell_area;
  for (int j = -50; j < 50; ++j) {
    for (int i = -50; i < 50; ++i) {
      const FacePoint centre((i + 0.5) * 0.002, (j + 0.5) * 0.002);
      paint.deposit(testing::kWallFace, centre, 2e-7, 1.0);
      if (i >= 0 && i < 20 && j >= 0 && j < 20) paint.deposit(testing::kWallFace, centre, thick_mass, 2.0);
    }
  }
  // WHEN a 4 cm patch sits half over the blob (centred on its right edge)
  const FacePoint on_edge(0.04, 0.02);
  const PatchOverlap any_film = paint.patchOverlap(testing::kWallFace, on_edge, 0.0, 0.04);
  const PatchOverlap bondable = paint.patchOverlap(testing::kWallFace, on_edge, 0.0, 0.04, 1e-4);
  // THEN every cell holding resin counts without a minimum, half with 0.1 mm
  EXPECT_NEAR(any_film.painted_fraction, 1.0, 1e-12);
  EXPECT_NEAR(bondable.painted_fraction, 0.5, 0.02);
  EXPECT_NEAR(*any_film.first_deposit_s, 1.0, 1e-12);
  EXPECT_NEAR(*bondable.first_deposit_s, 1.0, 1e-12);  // the thick cells' first droplet came at t = 1
  // and the mass under the patch is the same either way
  EXPECT_NEAR(bondable.mass_kg, any_film.mass_kg, 1e-15);
  // A patch entirely on overspray is over no bondable film.
  EXPECT_EQ(paint.patchOverlap(testing::kWallFace, FacePoint(-0.1, -0.1) + FacePoint(0.03, 0.03), 0.0, 0.04, 1e-4)
                .painted_fraction,
            0.0);
}

TEST_F(PaintMapTest, GivenRandomDepositsOnBothSidesOfOriginThenCellsAndTotalsAgree) {
  PaintMap paint(scene, parameters);
  RandomStream random(5, "paint_map_test");
  double mass = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const FacePoint point(random.uniform(-0.2, 0.2), random.uniform(-0.2, 0.2));
    const double m = random.uniform(1e-7, 1e-6);
    paint.deposit(testing::kWallFace, point, m, random.uniform(0.0, 10.0));
    mass += m;
    ASSERT_NE(paint.cell(testing::kWallFace, point), nullptr);
  }
  double cell_mass = 0.0;
  std::size_t cells = 0;
  paint.forEachCell(testing::kWallFace, [&](const FacePoint& centre, const PaintCell& cell) {
    cell_mass += cell.mass_kg;
    ++cells;
    EXPECT_EQ(paint.cell(testing::kWallFace, centre), &cell);
  });
  EXPECT_EQ(cells, paint.paintedCellCount());
  EXPECT_NEAR(cell_mass, mass, 1e-6 * mass);
  EXPECT_NEAR(paint.totalMass(), mass, 1e-12);
}

}  // namespace
}  // namespace bondline::sim
