#include "bondline/sim/rgbd_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "bondline/core/random.hpp"

namespace bondline::sim {
namespace {

// Depth noise: 4 pixels per 64-bit draw, 12 bits each; colour noise: 2 pixels
// (6 channels) per draw, 10 bits each. Quantile tables this fine are smooth
// enough for sensor noise (the largest entries are 3.5 and 3.1 sigma).
constexpr int kDepthTableBits = 12;
constexpr std::size_t kDepthTableSize = std::size_t{1} << kDepthTableBits;
constexpr std::uint64_t kDepthIndexMask = kDepthTableSize - 1;
constexpr int kColorTableBits = 10;
constexpr std::size_t kColorTableSize = std::size_t{1} << kColorTableBits;
constexpr std::uint64_t kColorIndexMask = kColorTableSize - 1;
constexpr std::size_t kSrgbTableSize = 8192;
constexpr double kNearClip = 0.01;        // m: nearer than any camera of ours can focus
constexpr double kFarClip = 1e4;          // m: the ground towards the horizon
constexpr double kEdgeMargin = 1e-6;      // m: faces of one box overlap by this, so no pixel slips between them

// Standard normal CDF inverted by bisection on erfc: slow, but run once per
// table entry at construction.
double standardNormalQuantile(double probability) {
  double low = -10.0;
  double high = 10.0;
  for (int i = 0; i < 200 && high - low > 1e-13; ++i) {
    const double middle = 0.5 * (low + high);
    if (0.5 * std::erfc(-middle / std::sqrt(2.0)) < probability) {
      low = middle;
    } else {
      high = middle;
    }
  }
  return 0.5 * (low + high);
}

// Quantiles at (i + 1/2) / n, rescaled so that the table, drawn uniformly, has
// exactly zero mean and unit variance.
std::vector<float> unitGaussianTable(std::size_t size) {
  std::vector<double> values(size);
  double sum_squares = 0.0;
  for (std::size_t i = 0; i < size; ++i) {
    values[i] = standardNormalQuantile((static_cast<double>(i) + 0.5) / static_cast<double>(size));
    sum_squares += values[i] * values[i];
  }
  const double scale = 1.0 / std::sqrt(sum_squares / static_cast<double>(size));
  std::vector<float> table(size);
  for (std::size_t i = 0; i < size; ++i) table[i] = static_cast<float>(values[i] * scale);
  return table;
}

std::uint64_t splitMix(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double affine(const std::array<double, 3>& coefficients, double x, double y) {
  return coefficients[0] * x + coefficients[1] * y + coefficients[2];
}

// Colour arithmetic in fixed point, 1/32 of a level, offset by 128 levels so
// that base + noise indexes a table that rounds and clamps to 0..255: per
// channel a load, an add and a load, no float conversions or branches. A
// fixed-point value S stands for the level (S + 1/2) / 32 - 128, so no value
// falls on a rounding tie and the rounding is unbiased.
constexpr int kFixedScale = 32;
constexpr int kFixedBias = 128 * kFixedScale;
constexpr std::size_t kByteTableSize = 512 * kFixedScale;  // levels -128 .. 383
constexpr double kNoiseLimit = 120.0;                       // levels: 3.7 sigma at the largest colour noise

std::int32_t toFixed(double level) {
  return static_cast<std::int32_t>(std::floor(std::clamp(level, -5.0, 260.0) * kFixedScale)) + kFixedBias;
}

// One pixel: three channels from 30 random bits.
[[gnu::always_inline]] inline void shadePixel(const std::int32_t* base, const std::int16_t* noise,
                                              const std::uint8_t* to_byte, std::uint64_t bits, std::uint8_t* pixel) {
  pixel[0] = to_byte[base[0] + noise[bits & kColorIndexMask]];
  pixel[1] = to_byte[base[1] + noise[(bits >> kColorTableBits) & kColorIndexMask]];
  pixel[2] = to_byte[base[2] + noise[(bits >> (2 * kColorTableBits)) & kColorIndexMask]];
}

}  // namespace

RgbdRenderer::RgbdRenderer(const WorldParameters& world, const CameraParameters& camera, std::uint64_t seed)
    : camera_(camera),
      intrinsics_(camera.intrinsics),
      scene_(world.bridge),
      unit_gaussian_(unitGaussianTable(kDepthTableSize)) {
  // The renderer's own stream seeds a SplitMix64 state that every frame
  // advances: a pure function of the seed and the sequence of calls.
  noise_state_ = RandomStream(seed, "rgbd_renderer").nextRaw();
  const LightingParameters& light = camera.lighting;
  const Vector3 towards_light = light.direction_to_light.normalized();
  const auto shading = [&](const Vector3& normal) {
    return light.level * (light.ambient + light.diffuse * std::max(0.0, normal.dot(towards_light)));
  };
  surface_albedo_.push_back(world.ground.color);
  surface_shading_.push_back(shading(Vector3::UnitZ()));
  for (const SceneFace& face : scene_.faces()) {
    surface_albedo_.push_back(world.bridge[static_cast<std::size_t>(face.element)].material.color);
    surface_shading_.push_back(shading(face.normal));
  }
  for (std::size_t i = 0; i < surface_albedo_.size(); ++i) {
    std::array<std::int32_t, 3> srgb{};
    for (int c = 0; c < 3; ++c) {
      srgb[static_cast<std::size_t>(c)] = toFixed(linearToSrgb(surface_albedo_[i][c] * surface_shading_[i]));
    }
    surface_srgb_.push_back(srgb);
  }
  for (int c = 0; c < 3; ++c) {
    sky_srgb_[static_cast<std::size_t>(c)] = toFixed(linearToSrgb(light.sky_color[c] * light.level));
  }
  views_.resize(surface_albedo_.size());
  const double cos_grazing = std::cos(camera.grazing_hole_angle);
  cos_grazing_squared_ = cos_grazing * cos_grazing;

  const std::size_t pixels = static_cast<std::size_t>(intrinsics_.width) * static_cast<std::size_t>(intrinsics_.height);
  inverse_depth_.assign(pixels, 0.0F);
  surface_.assign(pixels, kSky);
  for (int x = 0; x < intrinsics_.width; ++x) {
    column_ray_.push_back(static_cast<float>((x - intrinsics_.cx) / intrinsics_.fx));
  }
  for (int y = 0; y < intrinsics_.height; ++y) row_ray_.push_back(static_cast<float>((y - intrinsics_.cy) / intrinsics_.fy));
  for (const float value : unitGaussianTable(kColorTableSize)) {
    const double level = std::clamp(value * camera.color_noise, -kNoiseLimit, kNoiseLimit);
    color_noise_.push_back(static_cast<std::int16_t>(std::lround(level * kFixedScale)));
  }
  to_byte_.resize(kByteTableSize);
  for (std::size_t i = 0; i < kByteTableSize; ++i) {
    const double level = (static_cast<double>(i) + 0.5 - kFixedBias) / kFixedScale;
    to_byte_[i] = static_cast<std::uint8_t>(std::clamp(std::floor(level + 0.5), 0.0, 255.0));
  }
  linear_to_srgb_fixed_.resize(kSrgbTableSize);
  for (std::size_t i = 0; i < kSrgbTableSize; ++i) {
    linear_to_srgb_fixed_[i] = toFixed(linearToSrgb(static_cast<double>(i) / (kSrgbTableSize - 1)));
  }
}

void RgbdRenderer::prepareSurfaces(const Pose& camera_in_world) {
  const Matrix3 world_to_camera = camera_in_world.orientation.normalized().toRotationMatrix().transpose();
  const Vector3& eye = camera_in_world.position;
  const double fx = intrinsics_.fx;
  const double fy = intrinsics_.fy;
  const double cx = intrinsics_.cx;
  const double cy = intrinsics_.cy;
  // A camera-frame direction w dotted with r(x, y) as affine coefficients.
  const auto rayDot = [&](const Vector3& w) {
    return std::array<double, 3>{w.x() / fx, w.y() / fy, w.z() - w.x() * cx / fx - w.y() * cy / fy};
  };
  const auto prepare = [&](SurfaceView& view, const Vector3& normal, const Vector3& centre, const Vector3& u_axis,
                           const Vector3& v_axis) {
    const Vector3 normal_camera = world_to_camera * normal;
    view.plane_offset = normal.dot(centre - eye);
    view.front_facing = view.plane_offset < 0.0;
    if (!view.front_facing) return;
    const std::array<double, 3> dot_normal = rayDot(normal_camera);
    for (int i = 0; i < 3; ++i) view.inverse_depth[static_cast<std::size_t>(i)] = dot_normal[static_cast<std::size_t>(i)] / view.plane_offset;
    view.ray_dot_u = rayDot(world_to_camera * u_axis);
    view.ray_dot_v = rayDot(world_to_camera * v_axis);
    view.offset_u = u_axis.dot(eye - centre);
    view.offset_v = v_axis.dot(eye - centre);
  };
  prepare(views_[kGround], Vector3::UnitZ(), Vector3::Zero(), Vector3::UnitX(), Vector3::UnitY());
  const std::vector<SceneFace>& faces = scene_.faces();
  for (std::size_t i = 0; i < faces.size(); ++i) {
    prepare(views_[i + 1], faces[i].normal, faces[i].center, faces[i].u_axis, faces[i].v_axis);
  }
}

bool RgbdRenderer::rowSpan(const SurfaceView& view, int y, const FaceRectangle* rectangle, int& first,
                           int& last) const {
  const auto [a0, b0, c0] = view.inverse_depth;
  // Along the row: inverse depth = a0 x + row0, u_c . r = au x + rowu, v_c . r = av x + rowv.
  const double row0 = b0 * y + c0;
  double low = 0.0;
  double high = intrinsics_.width - 1.0;
  bool empty = false;
  // Keeps alpha x + beta >= 0.
  const auto keep = [&](double alpha, double beta) {
    if (std::fabs(alpha) < 1e-15) {
      if (beta < 0.0) empty = true;
    } else if (alpha > 0.0) {
      low = std::max(low, -beta / alpha);
    } else {
      high = std::min(high, -beta / alpha);
    }
  };
  keep(a0, row0 - 1.0 / kFarClip);
  keep(-a0, 1.0 / kNearClip - row0);
  if (rectangle) {
    // low <= (dot / inverse depth) + offset <= high, times the positive inverse depth.
    const double low_u = rectangle->min_u - view.offset_u;
    const double high_u = rectangle->max_u - view.offset_u;
    const double low_v = rectangle->min_v - view.offset_v;
    const double high_v = rectangle->max_v - view.offset_v;
    const double au = view.ray_dot_u[0];
    const double rowu = view.ray_dot_u[1] * y + view.ray_dot_u[2];
    const double av = view.ray_dot_v[0];
    const double rowv = view.ray_dot_v[1] * y + view.ray_dot_v[2];
    keep(au - low_u * a0, rowu - low_u * row0);
    keep(high_u * a0 - au, high_u * row0 - rowu);
    keep(av - low_v * a0, rowv - low_v * row0);
    keep(high_v * a0 - av, high_v * row0 - rowv);
  }
  if (empty || low > high) return false;
  first = static_cast<int>(std::ceil(low));
  last = static_cast<int>(std::floor(high));
  return first <= last;
}

void RgbdRenderer::rasteriseSurface(std::uint16_t surface, const FaceRectangle* rectangle) {
  const SurfaceView& view = views_[surface];
  const int width = intrinsics_.width;
  const float slope = static_cast<float>(view.inverse_depth[0]);
  for (int y = 0; y < intrinsics_.height; ++y) {
    int first = 0;
    int last = -1;
    if (!rowSpan(view, y, rectangle, first, last)) continue;
    float* depth_row = inverse_depth_.data() + static_cast<std::size_t>(y) * width;
    std::uint16_t* surface_row = surface_.data() + static_cast<std::size_t>(y) * width;
    const float start = static_cast<float>(view.inverse_depth[1] * y + view.inverse_depth[2]);
    for (int x = first; x <= last; ++x) {
      const float inverse_depth = slope * static_cast<float>(x) + start;
      if (inverse_depth > depth_row[x]) {
        depth_row[x] = inverse_depth;
        surface_row[x] = surface;
      }
    }
  }
}

void RgbdRenderer::rasterise(const Pose& camera_in_world) {
  prepareSurfaces(camera_in_world);
  std::fill(inverse_depth_.begin(), inverse_depth_.end(), 0.0F);
  std::fill(surface_.begin(), surface_.end(), kSky);
  if (views_[kGround].front_facing) rasteriseSurface(kGround, nullptr);
  const std::vector<SceneFace>& faces = scene_.faces();
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const auto surface = static_cast<std::uint16_t>(i + 1);
    // Faces of one box overlap by a hair, so no pixel centre slips between them.
    const FaceRectangle rectangle{-faces[i].half_u - kEdgeMargin, faces[i].half_u + kEdgeMargin,
                                  -faces[i].half_v - kEdgeMargin, faces[i].half_v + kEdgeMargin};
    if (views_[surface].front_facing) rasteriseSurface(surface, &rectangle);
  }
}

FacePoint RgbdRenderer::facePointAt(const SurfaceView& view, double x, double y, double inverse_depth) const {
  const double depth = 1.0 / inverse_depth;
  return FacePoint(depth * affine(view.ray_dot_u, x, y) + view.offset_u,
                   depth * affine(view.ray_dot_v, x, y) + view.offset_v);
}

void RgbdRenderer::shadeColor(const PaintMap& paint, ColorImage& out) {
  const int width = intrinsics_.width;
  const int height = intrinsics_.height;
  out.width = width;
  out.height = height;
  out.rgb.resize(static_cast<std::size_t>(width) * height * 3);
  // Every pixel gets its surface's shaded colour plus noise; pixels of a
  // painted face inside the span of its painted rectangle are then redone.
  // The hot loop: locals only (the byte stores may alias anything reached
  // through a member), two pixels per random draw.
  std::uint64_t state = noise_state_;
  const std::int16_t* noise = color_noise_.data();
  const std::uint8_t* to_byte = to_byte_.data();
  const std::array<std::int32_t, 3>* palette = surface_srgb_.data();
  const std::int32_t* sky = sky_srgb_.data();
  const auto baseOf = [&](std::uint16_t surface) { return surface == kSky ? sky : palette[surface].data(); };
  for (int y = 0; y < height; ++y) {
    const std::uint16_t* surface_row = surface_.data() + static_cast<std::size_t>(y) * width;
    std::uint8_t* pixel = out.rgb.data() + static_cast<std::size_t>(y) * width * 3;
    int x = 0;
    for (; x + 1 < width; x += 2, pixel += 6) {
      const std::uint64_t bits = splitMix(state);
      shadePixel(baseOf(surface_row[x]), noise, to_byte, bits, pixel);
      shadePixel(baseOf(surface_row[x + 1]), noise, to_byte, bits >> (3 * kColorTableBits), pixel + 3);
    }
    if (x < width) shadePixel(baseOf(surface_row[x]), noise, to_byte, splitMix(state), pixel);
  }
  const Vector3 paint_linear = paint.parameters().color_linear;
  const float table_scale = static_cast<float>(kSrgbTableSize - 1);
  for (std::size_t face = 0; face < scene_.faces().size(); ++face) {
    const auto surface = static_cast<std::uint16_t>(face + 1);
    if (!paint.hasPaint(static_cast<int>(face)) || !views_[surface].front_facing) continue;
    const PaintMap::Bounds& bounds = paint.paintedBounds(static_cast<int>(face));
    const FaceRectangle rectangle{bounds.min.x(), bounds.max.x(), bounds.min.y(), bounds.max.y()};
    const PaintMap::FaceReader reader = paint.reader(static_cast<int>(face));
    const SurfaceView& view = views_[surface];
    const Vector3& albedo = surface_albedo_[surface];
    const double shade = surface_shading_[surface];
    for (int y = 0; y < height; ++y) {
      int first = 0;
      int last = -1;
      if (!rowSpan(view, y, &rectangle, first, last)) continue;
      const std::uint16_t* surface_row = surface_.data() + static_cast<std::size_t>(y) * width;
      const float* depth_row = inverse_depth_.data() + static_cast<std::size_t>(y) * width;
      for (int x = first; x <= last; ++x) {
        if (surface_row[x] != surface) continue;
        const float coverage = reader.coverage(facePointAt(view, x, y, depth_row[x]));
        if (coverage <= 0.0F) continue;
        std::array<std::int32_t, 3> painted{};
        for (int c = 0; c < 3; ++c) {
          const double linear = shade * ((1.0 - coverage) * albedo[c] + coverage * paint_linear[c]);
          const auto index = static_cast<std::size_t>(std::clamp(linear, 0.0, 1.0) * table_scale + 0.5);
          painted[static_cast<std::size_t>(c)] = linear_to_srgb_fixed_[index];
        }
        shadePixel(painted.data(), noise, to_byte, splitMix(state),
                   out.rgb.data() + (static_cast<std::size_t>(y) * width + x) * 3);
      }
    }
  }
  noise_state_ = state;
}

void RgbdRenderer::measureDepth(const PaintMap& paint, DepthImage& out) {
  const int width = intrinsics_.width;
  const int height = intrinsics_.height;
  out.width = width;
  out.height = height;
  out.depth_m.resize(static_cast<std::size_t>(width) * height);
  const auto min_range = static_cast<float>(camera_.min_range);
  const auto max_range = static_cast<float>(camera_.max_range);
  const auto coefficient = static_cast<float>(camera_.depth_noise_coefficient);
  const auto cos_squared = static_cast<float>(cos_grazing_squared_);
  plane_offset_.resize(views_.size());
  for (std::size_t i = 0; i < views_.size(); ++i) plane_offset_[i] = static_cast<float>(views_[i].plane_offset);
  // The hot loop on locals, four pixels per random draw. A sky pixel has
  // inverse depth 0, so its depth is infinite and fails the range test.
  std::uint64_t state = noise_state_;
  const float* gaussian = unit_gaussian_.data();
  const float* offsets = plane_offset_.data();
  const float* column_ray = column_ray_.data();
  const auto measure = [&](std::uint16_t surface, float inverse_depth, float column, float row_squared,
                           std::uint64_t bits) {
    const float depth = 1.0F / inverse_depth;
    // n_c . r = inverse depth * d_c; the incidence angle's cosine is that over |r|.
    const float normal_dot_ray = inverse_depth * offsets[surface == kSky ? 0 : surface];
    const float ray_squared = column * column + row_squared;
    const bool valid = depth >= min_range && depth <= max_range && normal_dot_ray * normal_dot_ray >= cos_squared * ray_squared;
    return valid ? depth + coefficient * depth * depth * gaussian[bits & kDepthIndexMask] : 0.0F;
  };
  for (int y = 0; y < height; ++y) {
    const std::uint16_t* surface_row = surface_.data() + static_cast<std::size_t>(y) * width;
    const float* inverse_row = inverse_depth_.data() + static_cast<std::size_t>(y) * width;
    float* depth_row = out.depth_m.data() + static_cast<std::size_t>(y) * width;
    const float row_squared = row_ray_[static_cast<std::size_t>(y)] * row_ray_[static_cast<std::size_t>(y)] + 1.0F;
    int x = 0;
    for (; x + 3 < width; x += 4) {
      const std::uint64_t bits = splitMix(state);
      for (int k = 0; k < 4; ++k) {
        depth_row[x + k] = measure(surface_row[x + k], inverse_row[x + k], column_ray[x + k], row_squared,
                                   bits >> (16 * k));
      }
    }
    for (; x < width; ++x) depth_row[x] = measure(surface_row[x], inverse_row[x], column_ray[x], row_squared, splitMix(state));
  }
  noise_state_ = state;
  // The resin film brings the surface nearer: only inside painted rectangles.
  for (std::size_t face = 0; face < scene_.faces().size(); ++face) {
    const auto surface = static_cast<std::uint16_t>(face + 1);
    if (!paint.hasPaint(static_cast<int>(face)) || !views_[surface].front_facing) continue;
    const PaintMap::Bounds& bounds = paint.paintedBounds(static_cast<int>(face));
    const FaceRectangle rectangle{bounds.min.x(), bounds.max.x(), bounds.min.y(), bounds.max.y()};
    const PaintMap::FaceReader reader = paint.reader(static_cast<int>(face));
    const SurfaceView& view = views_[surface];
    const double thickness_per_kg = 1.0 / (paint.parameters().resin_density * paint.parameters().cell_size *
                                           paint.parameters().cell_size);
    for (int y = 0; y < height; ++y) {
      int first = 0;
      int last = -1;
      if (!rowSpan(view, y, &rectangle, first, last)) continue;
      const std::uint16_t* surface_row = surface_.data() + static_cast<std::size_t>(y) * width;
      const float* inverse_row = inverse_depth_.data() + static_cast<std::size_t>(y) * width;
      float* depth_row = out.depth_m.data() + static_cast<std::size_t>(y) * width;
      for (int x = first; x <= last; ++x) {
        if (surface_row[x] != surface || depth_row[x] == 0.0F) continue;
        const PaintCell* cell = reader.cell(facePointAt(view, x, y, inverse_row[x]));
        if (!cell) continue;
        const double normal_dot_ray = std::fabs(inverse_row[x] * view.plane_offset);
        depth_row[x] -= static_cast<float>(cell->mass_kg * thickness_per_kg / normal_dot_ray);
      }
    }
  }
}

void RgbdRenderer::checkPaint(const PaintMap& paint) const {
  if (paint.faces().size() != scene_.faces().size()) {
    throw std::invalid_argument("RgbdRenderer: the paint map belongs to a different scene");
  }
}

void RgbdRenderer::renderColor(const PaintMap& paint, const Pose& camera_in_world, double stamp_s, ColorImage& out) {
  checkPaint(paint);
  rasterise(camera_in_world);
  shadeColor(paint, out);
  out.stamp_s = stamp_s;
}

void RgbdRenderer::renderDepth(const PaintMap& paint, const Pose& camera_in_world, double stamp_s, DepthImage& out) {
  checkPaint(paint);
  rasterise(camera_in_world);
  measureDepth(paint, out);
  out.stamp_s = stamp_s;
}

void RgbdRenderer::render(const PaintMap& paint, const Pose& camera_in_world, double stamp_s, RgbdFrame& out) {
  checkPaint(paint);
  rasterise(camera_in_world);
  shadeColor(paint, out.color);
  measureDepth(paint, out.depth);
  out.color.stamp_s = stamp_s;
  out.depth.stamp_s = stamp_s;
  out.intrinsics = intrinsics_;
  out.camera_in_world = camera_in_world;
}

}  // namespace bondline::sim
