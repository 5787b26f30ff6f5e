#pragma once
// Resin on the bridge: each face keeps what landed on it in its own 2-D
// coordinates, on a grid of millimetre-scale cells stored sparsely (16 x 16
// cell tiles in a hash map: a blob touches a few dozen tiles of a face metres
// wide). Each cell remembers its mass and when resin first reached it, since
// the resin's worklife starts then. The renderer reads the coverage, the
// mission report the centroid, the bond model how much of a sensor's face
// lands on resin.
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <unordered_map>
#include <vector>

#include "bondline/core/vehicle_parameters.hpp"
#include "bondline/sim/scene_raycaster.hpp"

namespace bondline::sim {

struct PaintParameters {
  double cell_size = 0.002;                        // m
  Vector3 color_linear{1.0, 0.1356, 0.0};          // linear RGB of the resin
  double resin_density = 1150.0;                   // kg/m^3
  double hiding_thickness = 5e-5;                  // m: coverage = 1 - exp(-thickness / this)

  static PaintParameters fromSprayer(const SprayerPayloadParameters& sprayer);
};

struct PaintCell {
  float mass_kg = 0.0F;
  float coverage = 0.0F;           // 0..1, from the film thickness
  double first_deposit_s = 0.0;    // valid once mass_kg > 0
};

// What a square patch on a face (a sensor's contact face, say) lies on.
struct PatchOverlap {
  double painted_fraction = 0.0;  // of the patch area over cells holding at least the minimum film
  double mean_thickness_m = 0.0;  // film thickness averaged over the whole patch
  double mass_kg = 0.0;           // resin under the patch (area-weighted)
  std::optional<double> first_deposit_s;  // earliest first deposit under the patch
};

// sRGB 0..255 to linear [0, 1] (IEC 61966-2-1) and back.
double srgbToLinear(double srgb_0_255);
double linearToSrgb(double linear);  // returns 0..255, unrounded

class PaintMap {
  static constexpr int kTileCells = 16;
  struct Tile {
    std::array<PaintCell, kTileCells * kTileCells> cells{};
  };
  using TileMap = std::unordered_map<std::int64_t, Tile>;

 public:
  // Painted rectangle of a face in face coordinates (cell edges), for cheap rejection.
  struct Bounds {
    FacePoint min = FacePoint::Zero();
    FacePoint max = FacePoint::Zero();
    bool empty = true;
    bool contains(const FacePoint& point) const {
      return !empty && point.x() >= min.x() && point.x() < max.x() && point.y() >= min.y() && point.y() < max.y();
    }
  };

  // Reads one face's cells, remembering the last tile it found: neighbouring
  // lookups (a renderer's pixel row) then skip the hash.
  class FaceReader {
   public:
    const PaintCell* cell(const FacePoint& point) const;
    float coverage(const FacePoint& point) const {
      const PaintCell* found = cell(point);
      return found ? found->coverage : 0.0F;
    }

   private:
    friend class PaintMap;
    FaceReader(const TileMap* tiles, double inverse_cell_size) : tiles_(tiles), inverse_cell_size_(inverse_cell_size) {}
    const TileMap* tiles_;
    double inverse_cell_size_;
    mutable std::int64_t last_key_ = 0;
    mutable const Tile* last_tile_ = nullptr;
  };

  PaintMap(const SceneRaycaster& scene, const PaintParameters& parameters);

  // Adds resin at a point of a face; points outside the face are clamped to
  // its edge cell (a droplet hitting exactly on the rim). Non-finite or
  // non-positive masses are ignored.
  void deposit(int face, const FacePoint& point, double mass_kg, double time_s);

  const PaintParameters& parameters() const { return parameters_; }
  const std::vector<SceneFace>& faces() const { return faces_; }
  bool hasPaint(int face) const { return !bounds_[static_cast<std::size_t>(face)].empty; }
  const Bounds& paintedBounds(int face) const { return bounds_[static_cast<std::size_t>(face)]; }
  FaceReader reader(int face) const;

  const PaintCell* cell(int face, const FacePoint& point) const { return reader(face).cell(point); }
  double coverage(int face, const FacePoint& point) const;
  double thickness(int face, const FacePoint& point) const;
  // The surface's linear colour with the paint over it, weighted by coverage.
  Vector3 blend(int face, const FacePoint& point, const Vector3& surface_linear) const;

  double totalMass() const { return total_mass_; }
  // Mass-weighted centroid of every cell's centre in the world; none while empty.
  std::optional<Vector3> centroid() const;
  double paintedArea() const;
  std::size_t paintedCellCount() const { return painted_cells_; }
  std::optional<double> firstDepositTime() const;
  std::optional<double> lastDepositTime() const;
  // Increases with every deposit, so a reader can tell whether anything changed.
  std::uint64_t revision() const { return revision_; }

  // A rectangle on a face, `side_u` by `side_v`, centred at `centre`, its
  // `side_u` edges turned by `angle` (rad) from the face's u axis; sampled on
  // a grid finer than the cells (at most 256 points along each edge). Only
  // cells holding a film of at least `minimum_film_m` count as painted
  // (fraction, first deposit); the mass and mean thickness take every cell.
  PatchOverlap patchOverlap(int face, const FacePoint& centre, double angle, double side_u, double side_v,
                            double minimum_film_m) const;
  // A square of side `side`.
  PatchOverlap patchOverlap(int face, const FacePoint& centre, double angle, double side,
                            double minimum_film_m = 0.0) const {
    return patchOverlap(face, centre, angle, side, side, minimum_film_m);
  }

  // Every cell holding resin on a face, with its centre in face coordinates.
  void forEachCell(int face, const std::function<void(const FacePoint&, const PaintCell&)>& visit) const;

 private:
  static std::int64_t tileKey(std::int64_t tile_u, std::int64_t tile_v) {
    return static_cast<std::int64_t>((static_cast<std::uint64_t>(tile_u) << 32) ^
                                     static_cast<std::uint32_t>(tile_v));
  }
  static std::int64_t floorDivide(std::int64_t value, std::int64_t divisor);

  PaintParameters parameters_;
  std::vector<SceneFace> faces_;
  std::vector<TileMap> tiles_;  // per face
  std::vector<Bounds> bounds_;
  double cell_area_;
  double inverse_cell_size_;
  double total_mass_ = 0.0;
  Vector3 mass_moment_ = Vector3::Zero();  // sum of mass * cell centre, world
  std::size_t painted_cells_ = 0;
  double first_deposit_s_ = 0.0;
  double last_deposit_s_ = 0.0;
  std::uint64_t revision_ = 0;
};

}  // namespace bondline::sim
