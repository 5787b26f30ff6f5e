#include "bondline/image_io/png_file.hpp"

#include <png.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace bondline::image_io {
namespace {

// libpng reports errors by longjmp out of the failing call. Only trivially
// destructible objects live in the functions that call setjmp (and in the
// frames libpng jumps over), so the jump skips no destructor; the C++ side
// allocates before and cleans up after.
struct ErrorContext {
  char message[256];
};

void onPngError(png_structp png, png_const_charp message) {
  auto* context = static_cast<ErrorContext*>(png_get_error_ptr(png));
  std::snprintf(context->message, sizeof context->message, "%s", message != nullptr ? message : "unknown error");
  png_longjmp(png, 1);
}

void onPngWarning(png_structp, png_const_charp) {}  // a warning (an odd chunk, say) does not stop decoding

constexpr bool kLittleEndianHost = std::endian::native == std::endian::little;
constexpr std::size_t kMaxPixels = std::size_t{1} << 28;  // 268 M pixels: larger is refused before allocating

struct Header {
  png_uint_32 width;
  png_uint_32 height;
  int channels;
  int bit_depth;
  std::size_t row_bytes;
};

bool readHeader(png_structp png, png_infop info, std::FILE* file, Header* header) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, file);
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  const int color_type = png_get_color_type(png, info);
  const int bit_depth = png_get_bit_depth(png, info);
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color_type == PNG_COLOR_TYPE_GRAY && bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS) != 0) png_set_tRNS_to_alpha(png);
  // PNG stores 16-bit samples big-endian.
  if (bit_depth == 16 && kLittleEndianHost) png_set_swap(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  header->width = png_get_image_width(png, info);
  header->height = png_get_image_height(png, info);
  header->channels = png_get_channels(png, info);
  header->bit_depth = png_get_bit_depth(png, info);
  header->row_bytes = png_get_rowbytes(png, info);
  return true;
}

bool readRows(png_structp png, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  return true;
}

struct WriteSpec {
  png_uint_32 width;
  png_uint_32 height;
  int bit_depth;
  int color_type;
};

bool writeAll(png_structp png, png_infop info, std::FILE* file, const WriteSpec* spec, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, file);
  png_set_IHDR(png, info, spec->width, spec->height, spec->bit_depth, spec->color_type, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // Level 3: a 640x480 frame in a few milliseconds, within 10 % of the default's size.
  png_set_compression_level(png, 3);
  png_write_info(png, info);
  if (spec->bit_depth == 16 && kLittleEndianHost) png_set_swap(png);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  return true;
}

class ReadHandles {
 public:
  ~ReadHandles() {
    if (png != nullptr) png_destroy_read_struct(&png, info != nullptr ? &info : nullptr, nullptr);
    if (file != nullptr) std::fclose(file);
  }
  std::FILE* file = nullptr;
  png_structp png = nullptr;
  png_infop info = nullptr;
  ErrorContext error{};
};

class WriteHandles {
 public:
  ~WriteHandles() {
    if (png != nullptr) png_destroy_write_struct(&png, info != nullptr ? &info : nullptr);
    if (file != nullptr) std::fclose(file);
  }
  std::FILE* file = nullptr;
  png_structp png = nullptr;
  png_infop info = nullptr;
  ErrorContext error{};
};

std::string channelText(int channels) { return std::to_string(channels) + (channels == 1 ? " channel" : " channels"); }

Status<ImageIoCode> fileFailure(ImageIoCode code, const std::string& path, const std::string& problem) {
  return failure(code, path + ": " + problem);
}

Status<ImageIoCode> writeFailure(const std::string& path, ImageIoCode code, const std::string& problem) {
  std::error_code ignored;
  std::filesystem::remove(path, ignored);  // no half-written file is left behind
  return fileFailure(code, path, problem);
}

PngInfo infoOf(const PngImage& image) { return PngInfo{image.width, image.height, image.channels, image.bit_depth}; }

// Opens the file and reads up to the image data: the header after expansion.
Status<ImageIoCode> openForReading(const std::string& path, ReadHandles& handles, Header& header) {
  handles.file = std::fopen(path.c_str(), "rb");
  if (handles.file == nullptr) {
    return fileFailure(ImageIoCode::cannot_open, path, std::string("cannot open the file (") + std::strerror(errno) + ")");
  }
  png_byte signature[8] = {};
  if (std::fread(signature, 1, sizeof signature, handles.file) != sizeof signature ||
      png_sig_cmp(signature, 0, sizeof signature) != 0) {
    return fileFailure(ImageIoCode::not_png, path, "not a PNG file");
  }
  handles.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &handles.error, onPngError, onPngWarning);
  if (handles.png != nullptr) handles.info = png_create_info_struct(handles.png);
  if (handles.png == nullptr || handles.info == nullptr) {
    return fileFailure(ImageIoCode::corrupt, path, "libpng could not start (out of memory)");
  }
  if (!readHeader(handles.png, handles.info, handles.file, &header)) {
    return fileFailure(ImageIoCode::corrupt, path, std::string("corrupt PNG (") + handles.error.message + ")");
  }
  if (header.width == 0 || header.height == 0 ||
      static_cast<std::size_t>(header.width) * header.height > kMaxPixels) {
    return fileFailure(ImageIoCode::unsupported_format, path,
                       std::to_string(header.width) + "x" + std::to_string(header.height) + " is too large");
  }
  if (header.bit_depth != 8 && header.bit_depth != 16) {
    return fileFailure(ImageIoCode::unsupported_format, path,
                       std::to_string(header.bit_depth) + "-bit samples after expansion");
  }
  return {};
}

}  // namespace

const char* toString(ImageIoCode code) {
  switch (code) {
    case ImageIoCode::ok: return "ok";
    case ImageIoCode::cannot_open: return "cannot_open";
    case ImageIoCode::not_png: return "not_png";
    case ImageIoCode::corrupt: return "corrupt";
    case ImageIoCode::unsupported_format: return "unsupported_format";
    case ImageIoCode::invalid_image: return "invalid_image";
    case ImageIoCode::cannot_write: return "cannot_write";
  }
  return "unknown";
}

Status<ImageIoCode> readPng(const std::string& path, PngImage& image) {
  ReadHandles handles;
  Header header{};
  if (Status<ImageIoCode> opened = openForReading(path, handles, header); !opened) return opened;
  image.width = static_cast<int>(header.width);
  image.height = static_cast<int>(header.height);
  image.channels = header.channels;
  image.bit_depth = header.bit_depth;
  const std::size_t expected_row_bytes =
      static_cast<std::size_t>(image.width) * image.channels * (image.bit_depth / 8);
  if (header.row_bytes != expected_row_bytes) {
    return fileFailure(ImageIoCode::corrupt, path, "unexpected row size");
  }
  png_bytep data = nullptr;
  if (image.bit_depth == 8) {
    image.samples8.resize(image.sampleCount());
    image.samples16.clear();
    data = image.samples8.data();
  } else {
    image.samples16.resize(image.sampleCount());
    image.samples8.clear();
    data = reinterpret_cast<png_bytep>(image.samples16.data());
  }
  std::vector<png_bytep> rows(header.height);
  for (png_uint_32 row = 0; row < header.height; ++row) rows[row] = data + row * expected_row_bytes;
  if (!readRows(handles.png, rows.data())) {
    return fileFailure(ImageIoCode::corrupt, path, std::string("corrupt PNG (") + handles.error.message + ")");
  }
  return {};
}

Result<PngImage, ImageIoCode> readPng(const std::string& path) {
  PngImage image;
  if (Status<ImageIoCode> read = readPng(path, image); !read) return read;
  return image;
}

Result<PngInfo, ImageIoCode> readPngInfo(const std::string& path) {
  ReadHandles handles;
  Header header{};
  if (Status<ImageIoCode> opened = openForReading(path, handles, header); !opened) return opened;
  return PngInfo{static_cast<int>(header.width), static_cast<int>(header.height), header.channels, header.bit_depth};
}

Status<ImageIoCode> writePng(const std::string& path, const PngImage& image) {
  if (image.width <= 0 || image.height <= 0) {
    return fileFailure(ImageIoCode::invalid_image, path, "image size must be positive");
  }
  if (image.channels < 1 || image.channels > 4) {
    return fileFailure(ImageIoCode::invalid_image, path, channelText(image.channels) + "; expected 1 to 4");
  }
  if (image.bit_depth != 8 && image.bit_depth != 16) {
    return fileFailure(ImageIoCode::invalid_image, path,
                       std::to_string(image.bit_depth) + "-bit samples; expected 8 or 16");
  }
  const std::size_t samples = image.sampleCount();
  const std::size_t held = image.bit_depth == 8 ? image.samples8.size() : image.samples16.size();
  if (held != samples) {
    return fileFailure(ImageIoCode::invalid_image, path,
                       std::to_string(held) + " samples for " + std::to_string(samples));
  }
  static constexpr int kColorTypes[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                                        PNG_COLOR_TYPE_RGB_ALPHA};
  const WriteSpec spec{static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), image.bit_depth,
                       kColorTypes[image.channels - 1]};
  const std::size_t row_bytes = static_cast<std::size_t>(image.width) * image.channels * (image.bit_depth / 8);
  // libpng takes non-const rows but only reads them when writing.
  auto* data = image.bit_depth == 8
                   ? const_cast<png_bytep>(image.samples8.data())
                   : reinterpret_cast<png_bytep>(const_cast<std::uint16_t*>(image.samples16.data()));
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  for (std::size_t row = 0; row < rows.size(); ++row) rows[row] = data + row * row_bytes;

  {
    WriteHandles handles;
    handles.file = std::fopen(path.c_str(), "wb");
    if (handles.file == nullptr) {
      return fileFailure(ImageIoCode::cannot_write, path,
                         std::string("cannot create the file (") + std::strerror(errno) + ")");
    }
    handles.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &handles.error, onPngError, onPngWarning);
    if (handles.png != nullptr) handles.info = png_create_info_struct(handles.png);
    if (handles.png == nullptr || handles.info == nullptr) {
      return writeFailure(path, ImageIoCode::cannot_write, "libpng could not start (out of memory)");
    }
    if (!writeAll(handles.png, handles.info, handles.file, &spec, rows.data())) {
      std::string problem = std::string("cannot encode the PNG (") + handles.error.message + ")";
      return writeFailure(path, ImageIoCode::cannot_write, problem);
    }
    const bool flushed = std::fflush(handles.file) == 0 && std::ferror(handles.file) == 0;
    const int close_status = std::fclose(handles.file);
    handles.file = nullptr;
    if (!flushed || close_status != 0) {
      return writeFailure(path, ImageIoCode::cannot_write, std::string("cannot write the file (") + std::strerror(errno) + ")");
    }
  }
  return {};
}

Status<ImageIoCode> checkColorFormat(const std::string& path, const PngInfo& info) {
  if (info.bit_depth != 8) {
    return fileFailure(ImageIoCode::unsupported_format, path,
                       std::to_string(info.bit_depth) + "-bit colour; expected 8-bit");
  }
  if (info.channels != 3 && info.channels != 4) {
    return fileFailure(ImageIoCode::unsupported_format, path,
                       std::to_string(info.channels) + " channel(s); expected 3 (colour) or 4 (colour with alpha)");
  }
  return {};
}

Status<ImageIoCode> checkDepthFormat(const std::string& path, const PngInfo& info) {
  if (info.channels != 1) {
    return fileFailure(ImageIoCode::unsupported_format, path, channelText(info.channels) + "; expected 1");
  }
  if (info.bit_depth != 16) {
    return fileFailure(ImageIoCode::unsupported_format, path,
                       std::to_string(info.bit_depth) + "-bit depth; expected 16-bit unsigned");
  }
  return {};
}

Status<ImageIoCode> toColorImage(const std::string& path, const PngImage& image, ColorImage& color) {
  if (Status<ImageIoCode> format = checkColorFormat(path, infoOf(image)); !format) return format;
  color.width = image.width;
  color.height = image.height;
  const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;
  if (image.channels == 3) {
    color.rgb.assign(image.samples8.begin(), image.samples8.end());
  } else {
    color.rgb.resize(pixels * 3);
    for (std::size_t pixel = 0; pixel < pixels; ++pixel) {
      std::memcpy(&color.rgb[3 * pixel], &image.samples8[4 * pixel], 3);
    }
  }
  return {};
}

Result<ColorImage, ImageIoCode> toColorImage(const std::string& path, const PngImage& image) {
  ColorImage color;
  if (Status<ImageIoCode> converted = toColorImage(path, image, color); !converted) return converted;
  return color;
}

Status<ImageIoCode> toDepthImage(const std::string& path, const PngImage& image, double depth_scale, DepthImage& depth) {
  if (Status<ImageIoCode> format = checkDepthFormat(path, infoOf(image)); !format) return format;
  if (!(depth_scale > 0.0) || !std::isfinite(depth_scale)) {
    return fileFailure(ImageIoCode::unsupported_format, path, "depth scale must be a positive number");
  }
  depth.width = image.width;
  depth.height = image.height;
  depth.depth_m.resize(image.samples16.size());
  for (std::size_t i = 0; i < image.samples16.size(); ++i) {
    depth.depth_m[i] = static_cast<float>(image.samples16[i] * depth_scale);  // 0 stays 0: no data
  }
  return {};
}

Result<DepthImage, ImageIoCode> toDepthImage(const std::string& path, const PngImage& image, double depth_scale) {
  DepthImage depth;
  if (Status<ImageIoCode> converted = toDepthImage(path, image, depth_scale, depth); !converted) return converted;
  return depth;
}

Result<ColorImage, ImageIoCode> readColorPng(const std::string& path) {
  Result<PngImage, ImageIoCode> file = readPng(path);
  if (!file.ok()) return std::move(file).status();
  return toColorImage(path, file.value());
}

Result<DepthImage, ImageIoCode> readDepthPng(const std::string& path, double depth_scale) {
  Result<PngImage, ImageIoCode> file = readPng(path);
  if (!file.ok()) return std::move(file).status();
  return toDepthImage(path, file.value(), depth_scale);
}

Status<ImageIoCode> writeColorPng(const std::string& path, const ColorImage& image) {
  if (image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3) {
    return fileFailure(ImageIoCode::invalid_image, path, "colour buffer does not match its size");
  }
  PngImage file;
  file.width = image.width;
  file.height = image.height;
  file.channels = 3;
  file.bit_depth = 8;
  file.samples8 = image.rgb;
  return writePng(path, file);
}

Status<ImageIoCode> writeDepthPng(const std::string& path, const DepthImage& image, double depth_scale) {
  if (!(depth_scale > 0.0) || !std::isfinite(depth_scale)) {
    return fileFailure(ImageIoCode::invalid_image, path, "depth scale must be a positive number");
  }
  if (image.depth_m.size() != static_cast<std::size_t>(image.width) * image.height) {
    return fileFailure(ImageIoCode::invalid_image, path, "depth buffer does not match its size");
  }
  PngImage file;
  file.width = image.width;
  file.height = image.height;
  file.channels = 1;
  file.bit_depth = 16;
  file.samples16.resize(image.depth_m.size());
  for (std::size_t i = 0; i < image.depth_m.size(); ++i) {
    const double metres = image.depth_m[i];
    if (!std::isfinite(metres) || metres <= 0.0) continue;  // no data
    const double value = std::round(metres / depth_scale);
    file.samples16[i] = static_cast<std::uint16_t>(std::clamp(value, 1.0, 65535.0));
  }
  return writePng(path, file);
}

}  // namespace bondline::image_io
