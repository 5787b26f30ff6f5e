#pragma once
// PNG files in and out, on libpng: what `bondline detect` reads, what the
// scenario runner saves, what the tests write. OpenCV's image codecs would do
// the same but pull GDAL, poppler and HDF5 (~140 shared libraries) into every
// executable that links them, and the `bondline` binary's start with them.
//
// Read: any PNG; palette images become RGB (RGBA with transparency), grey
// below 8 bits becomes 8-bit; 8 and 16 bits stay as stored (16-bit samples in
// host order). Write: 8 or 16 bits, 1 (grey), 2 (grey + alpha), 3 (RGB) or
// 4 (RGBA) channels. Errors are values (core/result.hpp): the message starts
// with the file's path and names the problem (cannot open, not a PNG, corrupt,
// bit depth, channels).
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "bondline/core/result.hpp"
#include "bondline/core/rgbd_image.hpp"

namespace bondline::image_io {

enum class ImageIoCode {
  ok,
  cannot_open,         // the file cannot be opened (missing, permissions)
  not_png,             // no PNG signature
  corrupt,             // libpng gave up while decoding or encoding
  unsupported_format,  // a bit depth or channel count the caller does not take
  invalid_image,       // the image to write is inconsistent (sizes, buffer)
  cannot_write,        // the file cannot be created or written
};

const char* toString(ImageIoCode code);

// Samples row-major, interleaved in channel order: grey; grey, alpha; R, G, B;
// R, G, B, A. `samples8` holds them when bit_depth is 8, `samples16` when 16.
struct PngImage {
  int width = 0;
  int height = 0;
  int channels = 0;   // 1..4
  int bit_depth = 0;  // 8 or 16
  std::vector<std::uint8_t> samples8;
  std::vector<std::uint16_t> samples16;

  std::size_t sampleCount() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * static_cast<std::size_t>(channels);
  }
};

Result<PngImage, ImageIoCode> readPng(const std::string& path);
// The same into `image`, whose buffers are reused (a recording read frame by
// frame allocates once); on failure `image` holds nothing usable.
Status<ImageIoCode> readPng(const std::string& path, PngImage& image);

// What readPng would give, from the header alone (nothing decoded): the size,
// and channels and bit depth after the same expansion. For checking a whole
// recording before the first frame is processed.
struct PngInfo {
  int width = 0;
  int height = 0;
  int channels = 0;
  int bit_depth = 0;
};
Result<PngInfo, ImageIoCode> readPngInfo(const std::string& path);

Status<ImageIoCode> writePng(const std::string& path, const PngImage& image);

// 8-bit RGB or RGBA (the alpha is dropped) as a colour image. Otherwise
// unsupported_format: "<path>: 16-bit colour; expected 8-bit" or
// "<path>: 1 channel(s); expected 3 (colour) or 4 (colour with alpha)".
Result<ColorImage, ImageIoCode> toColorImage(const std::string& path, const PngImage& image);
Status<ImageIoCode> toColorImage(const std::string& path, const PngImage& image, ColorImage& color);
// 16-bit grey as depth: metres = value * depth_scale, 0 = no data. Otherwise
// "<path>: 3 channels; expected 1" or "<path>: 8-bit depth; expected 16-bit unsigned".
Result<DepthImage, ImageIoCode> toDepthImage(const std::string& path, const PngImage& image, double depth_scale);
Status<ImageIoCode> toDepthImage(const std::string& path, const PngImage& image, double depth_scale, DepthImage& depth);
// The conversions' format checks on a header alone, with the same messages:
// ok when toColorImage (toDepthImage) would take the file.
Status<ImageIoCode> checkColorFormat(const std::string& path, const PngInfo& info);
Status<ImageIoCode> checkDepthFormat(const std::string& path, const PngInfo& info);

Result<ColorImage, ImageIoCode> readColorPng(const std::string& path);
Result<DepthImage, ImageIoCode> readDepthPng(const std::string& path, double depth_scale);

// 8-bit RGB.
Status<ImageIoCode> writeColorPng(const std::string& path, const ColorImage& image);
// 16-bit grey, value = round(metres / depth_scale) clamped to 1..65535; 0 where
// the depth is 0 or not finite (no data).
Status<ImageIoCode> writeDepthPng(const std::string& path, const DepthImage& image, double depth_scale);

}  // namespace bondline::image_io
