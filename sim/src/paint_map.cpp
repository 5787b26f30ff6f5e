#include "bondline/sim/paint_map.hpp"

#include <algorithm>
#include <cmath>

namespace bondline::sim {

double srgbToLinear(double srgb_0_255) {
  const double c = std::clamp(srgb_0_255 / 255.0, 0.0, 1.0);
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

double linearToSrgb(double linear) {
  const double c = std::clamp(linear, 0.0, 1.0);
  return 255.0 * (c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055);
}

PaintParameters PaintParameters::fromSprayer(const SprayerPayloadParameters& sprayer) {
  PaintParameters parameters;
  parameters.cell_size = sprayer.paint_cell_size;
  parameters.color_linear = Vector3(srgbToLinear(sprayer.paint_color_srgb.x()), srgbToLinear(sprayer.paint_color_srgb.y()),
                                    srgbToLinear(sprayer.paint_color_srgb.z()));
  parameters.resin_density = sprayer.resin_density;
  parameters.hiding_thickness = sprayer.hiding_thickness;
  return parameters;
}

std::int64_t PaintMap::floorDivide(std::int64_t value, std::int64_t divisor) {
  std::int64_t quotient = value / divisor;
  if ((value % divisor != 0) && ((value < 0) != (divisor < 0))) --quotient;
  return quotient;
}

namespace {

// std::floor and the conversion in one: without SSE 4.1 in the baseline ISA,
// std::floor is a call through the PLT, a third of a cell look-up. The same
// integer for every finite value in range.
std::int64_t floorToInteger(double value) {
  const auto truncated = static_cast<std::int64_t>(value);
  return truncated - (value < static_cast<double>(truncated) ? 1 : 0);
}

}  // namespace

const PaintCell* PaintMap::FaceReader::cell(const FacePoint& point) const {
  const std::int64_t i = floorToInteger(point.x() * inverse_cell_size_);
  const std::int64_t j = floorToInteger(point.y() * inverse_cell_size_);
  // Tiles are 16 cells wide: an arithmetic shift is the floor division (C++20
  // defines >> on negative values so) and a mask the remainder, where the
  // general floorDivide costs two 64-bit divisions per look-up.
  static_assert(kTileCells == 16);
  const std::int64_t tile_u = i >> 4;
  const std::int64_t tile_v = j >> 4;
  const std::int64_t key = tileKey(tile_u, tile_v);
  if (!last_tile_ || key != last_key_) {
    const auto found = tiles_->find(key);
    if (found == tiles_->end()) return nullptr;
    last_key_ = key;
    last_tile_ = &found->second;
  }
  const PaintCell& cell = last_tile_->cells[static_cast<std::size_t>((j & 15) * kTileCells + (i & 15))];
  return cell.mass_kg > 0.0F ? &cell : nullptr;
}

PaintMap::PaintMap(const SceneRaycaster& scene, const PaintParameters& parameters)
    : parameters_(parameters),
      faces_(scene.faces()),
      tiles_(scene.faces().size()),
      bounds_(scene.faces().size()),
      cell_area_(parameters.cell_size * parameters.cell_size),
      inverse_cell_size_(1.0 / parameters.cell_size) {}

PaintMap::FaceReader PaintMap::reader(int face) const {
  return FaceReader(&tiles_[static_cast<std::size_t>(face)], inverse_cell_size_);
}

void PaintMap::deposit(int face, const FacePoint& point, double mass_kg, double time_s) {
  if (face < 0 || static_cast<std::size_t>(face) >= faces_.size()) return;
  if (!(mass_kg > 0.0) || !std::isfinite(mass_kg) || !std::isfinite(time_s) || !point.allFinite()) return;
  const SceneFace& geometry = faces_[static_cast<std::size_t>(face)];
  // A droplet exactly on the rim lands in the edge cell, never outside the face.
  const double size = parameters_.cell_size;
  const auto cellIndex = [&](double coordinate, double half) {
    const std::int64_t lowest = static_cast<std::int64_t>(std::floor(-half * inverse_cell_size_));
    const std::int64_t highest = static_cast<std::int64_t>(std::ceil(half * inverse_cell_size_)) - 1;
    return std::clamp(static_cast<std::int64_t>(std::floor(coordinate * inverse_cell_size_)), lowest, highest);
  };
  const std::int64_t i = cellIndex(point.x(), geometry.half_u);
  const std::int64_t j = cellIndex(point.y(), geometry.half_v);
  const std::int64_t tile_u = floorDivide(i, kTileCells);
  const std::int64_t tile_v = floorDivide(j, kTileCells);
  Tile& tile = tiles_[static_cast<std::size_t>(face)][tileKey(tile_u, tile_v)];
  PaintCell& cell =
      tile.cells[static_cast<std::size_t>((j - tile_v * kTileCells) * kTileCells + (i - tile_u * kTileCells))];
  if (cell.mass_kg <= 0.0F) {
    cell.first_deposit_s = time_s;
    ++painted_cells_;
  }
  cell.mass_kg += static_cast<float>(mass_kg);
  const double thickness = cell.mass_kg / (parameters_.resin_density * cell_area_);
  cell.coverage = static_cast<float>(1.0 - std::exp(-thickness / parameters_.hiding_thickness));

  const FacePoint cell_min(static_cast<double>(i) * size, static_cast<double>(j) * size);
  const FacePoint cell_centre = cell_min + FacePoint(0.5 * size, 0.5 * size);
  total_mass_ += mass_kg;
  mass_moment_ += mass_kg * geometry.pointAt(cell_centre);
  Bounds& bounds = bounds_[static_cast<std::size_t>(face)];
  if (bounds.empty) {
    bounds.min = cell_min;
    bounds.max = cell_min + FacePoint(size, size);
    bounds.empty = false;
  } else {
    bounds.min = bounds.min.cwiseMin(cell_min);
    bounds.max = bounds.max.cwiseMax(cell_min + FacePoint(size, size));
  }
  if (revision_ == 0) {
    first_deposit_s_ = time_s;
    last_deposit_s_ = time_s;
  } else {
    first_deposit_s_ = std::min(first_deposit_s_, time_s);
    last_deposit_s_ = std::max(last_deposit_s_, time_s);
  }
  ++revision_;
}

double PaintMap::coverage(int face, const FacePoint& point) const {
  if (!paintedBounds(face).contains(point)) return 0.0;
  return reader(face).coverage(point);
}

double PaintMap::thickness(int face, const FacePoint& point) const {
  if (!paintedBounds(face).contains(point)) return 0.0;
  const PaintCell* found = cell(face, point);
  return found ? found->mass_kg / (parameters_.resin_density * cell_area_) : 0.0;
}

Vector3 PaintMap::blend(int face, const FacePoint& point, const Vector3& surface_linear) const {
  const double covered = coverage(face, point);
  return (1.0 - covered) * surface_linear + covered * parameters_.color_linear;
}

std::optional<Vector3> PaintMap::centroid() const {
  if (!(total_mass_ > 0.0)) return std::nullopt;
  return Vector3(mass_moment_ / total_mass_);
}

double PaintMap::paintedArea() const { return static_cast<double>(painted_cells_) * cell_area_; }

std::optional<double> PaintMap::firstDepositTime() const {
  if (revision_ == 0) return std::nullopt;
  return first_deposit_s_;
}

std::optional<double> PaintMap::lastDepositTime() const {
  if (revision_ == 0) return std::nullopt;
  return last_deposit_s_;
}

PatchOverlap PaintMap::patchOverlap(int face, const FacePoint& centre, double angle, double side_u, double side_v,
                                    double minimum_film_m) const {
  PatchOverlap overlap;
  if (face < 0 || static_cast<std::size_t>(face) >= faces_.size() || !(side_u > 0.0) || !(side_v > 0.0) ||
      !centre.allFinite() || !std::isfinite(angle) || !hasPaint(face)) {
    return overlap;
  }
  // Two samples per cell along each edge keep the fraction within a few per
  // cent of the exact cell overlap for patches several cells wide.
  const auto samplesAlong = [this](double side) {
    return std::clamp(static_cast<int>(std::ceil(2.0 * side * inverse_cell_size_)), 2, 256);
  };
  const int samples_u = samplesAlong(side_u);
  const int samples_v = samplesAlong(side_v);
  const double spacing_u = side_u / samples_u;
  const double spacing_v = side_v / samples_v;
  const FacePoint along_u(std::cos(angle), std::sin(angle));
  const FacePoint along_v(-along_u.y(), along_u.x());
  const Bounds& bounds = paintedBounds(face);
  const FaceReader face_reader = reader(face);
  int painted = 0;
  double mass_density_sum = 0.0;  // kg/m^2 summed over samples
  const double minimum_density = minimum_film_m * parameters_.resin_density;  // kg/m^2
  for (int b = 0; b < samples_v; ++b) {
    const double v = -0.5 * side_v + (b + 0.5) * spacing_v;
    for (int a = 0; a < samples_u; ++a) {
      const double u = -0.5 * side_u + (a + 0.5) * spacing_u;
      const FacePoint point = centre + u * along_u + v * along_v;
      if (!bounds.contains(point)) continue;
      const PaintCell* found = face_reader.cell(point);
      if (!found) continue;
      const double density = found->mass_kg / cell_area_;  // kg/m^2
      mass_density_sum += density;
      if (density < minimum_density) continue;
      ++painted;
      if (!overlap.first_deposit_s || found->first_deposit_s < *overlap.first_deposit_s) {
        overlap.first_deposit_s = found->first_deposit_s;
      }
    }
  }
  const double sample_count = static_cast<double>(samples_u) * samples_v;
  overlap.painted_fraction = painted / sample_count;
  const double mean_density = mass_density_sum / sample_count;
  overlap.mass_kg = mean_density * side_u * side_v;
  overlap.mean_thickness_m = mean_density / parameters_.resin_density;
  return overlap;
}

void PaintMap::forEachCell(int face, const std::function<void(const FacePoint&, const PaintCell&)>& visit) const {
  const double size = parameters_.cell_size;
  for (const auto& [key, tile] : tiles_[static_cast<std::size_t>(face)]) {
    const auto tile_u = static_cast<std::int32_t>(static_cast<std::uint64_t>(key) >> 32);
    const auto tile_v = static_cast<std::int32_t>(static_cast<std::uint32_t>(static_cast<std::uint64_t>(key)));
    for (int b = 0; b < kTileCells; ++b) {
      for (int a = 0; a < kTileCells; ++a) {
        const PaintCell& cell = tile.cells[static_cast<std::size_t>(b * kTileCells + a)];
        if (cell.mass_kg <= 0.0F) continue;
        const FacePoint centre((static_cast<double>(tile_u) * kTileCells + a + 0.5) * size,
                               (static_cast<double>(tile_v) * kTileCells + b + 0.5) * size);
        visit(centre, cell);
      }
    }
  }
}

}  // namespace bondline::sim
