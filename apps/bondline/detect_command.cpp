#include "detect_command.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <algorithm>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "bondline/agents/perception/blob_pipeline.hpp"
#include "bondline/agents/perception/perception_parameters.hpp"
#include "bondline/image_io/png_file.hpp"

namespace bondline::apps {

const char* const kDetectHelpFooter =
    "Output (stdout), camera optical frame (x right, y down, z forward), largest blob first:\n"
    "  {\"blobs\": [{\"u\", \"v\", \"radius_px\", \"position_m\": [x, y, z], \"normal\": [nx, ny, nz],\n"
    "              \"points\", \"inlier_ratio\"}], \"time_ms\"}\n"
    "  u, v: blob centroid in pixels (pixel centres at integers); radius_px: radius of the disc of\n"
    "  the blob's area; position_m: the paint's area centroid on the fitted plane; normal: unit,\n"
    "  toward the camera; points: depth points the plane was fitted to; inlier_ratio: share of them\n"
    "  consistent with the plane; time_ms: the detection itself (not reading the files).\n"
    "  Blobs with too few depth points are left out. No blob: \"blobs\": [] and exit status 0.\n"
    "HSV thresholds use OpenCV's 8-bit convention: h 0-180 (degrees / 2), s and v 0-255; the defaults\n"
    "(5,150,50 to 22,255,255) match safety orange, sRGB (255, 103, 0), from bright to dim light.\n"
    "A hue range with h-lo > h-hi wraps through 0 (reds).\n"
    "Exit status: 0 done, 2 bad input (unreadable file, size mismatch, wrong channels or bit depth,\n"
    "bad flag value), with the problem on stderr.";

namespace {

constexpr int kExitDone = 0;
constexpr int kExitBadInput = 2;

struct InputError {
  std::string message;
};

std::optional<double> parseNumber(std::string_view text) {
  const char* begin = text.data() + (!text.empty() && text.front() == '+' ? 1 : 0);
  const char* end = text.data() + text.size();
  double value = 0.0;
  const auto [stop, error] = std::from_chars(begin, end, value);
  if (error != std::errc{} || stop != end || begin == end || !std::isfinite(value)) return std::nullopt;
  return value;
}

double requireNumber(const std::string& flag, const std::string& text, bool positive) {
  if (text.empty()) throw InputError{flag + ": required"};
  const std::optional<double> value = parseNumber(text);
  if (!value) throw InputError{flag + ": '" + text + "' is not a finite number"};
  if (positive && !(*value > 0.0)) throw InputError{flag + ": must be > 0, got " + text};
  return *value;
}

HsvColor parseHsv(const std::string& flag, const std::string& text) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string cell = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::optional<double> value = parseNumber(cell);
    if (!value) throw InputError{flag + ": expected h,s,v (three numbers), got '" + text + "'"};
    values.push_back(*value);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (values.size() != 3) throw InputError{flag + ": expected h,s,v (three numbers), got '" + text + "'"};
  if (values[0] < 0.0 || values[0] > 180.0) throw InputError{flag + ": hue must be in 0-180, got '" + text + "'"};
  if (values[1] < 0.0 || values[1] > 255.0 || values[2] < 0.0 || values[2] > 255.0) {
    throw InputError{flag + ": saturation and value must be in 0-255, got '" + text + "'"};
  }
  return HsvColor{values[0], values[1], values[2]};
}

std::string sizeText(const image_io::PngImage& image) {
  return std::to_string(image.width) + "x" + std::to_string(image.height);
}

image_io::PngImage readImage(const std::string& flag, const std::string& path) {
  if (path.empty()) throw InputError{flag + ": required"};
  if (!std::filesystem::exists(path)) throw InputError{flag + " " + path + ": no such file"};
  Result<image_io::PngImage, image_io::ImageIoCode> image = image_io::readPng(path);
  if (!image.ok()) {
    // The library's message is "<path>: <problem>".
    const std::string problem = image.message().substr(std::min(image.message().size(), path.size() + 2));
    throw InputError{flag + " " + path + ": cannot read the file as an image (" + problem + ")"};
  }
  return std::move(image.value());
}

nlohmann::ordered_json blobJson(const perception::Blob3d& blob) {
  nlohmann::ordered_json json;
  json["u"] = blob.image.u;
  json["v"] = blob.image.v;
  json["radius_px"] = blob.image.radius_px;
  json["position_m"] = {blob.position_m.x(), blob.position_m.y(), blob.position_m.z()};
  json["normal"] = {blob.normal.x(), blob.normal.y(), blob.normal.z()};
  json["points"] = blob.points;
  json["inlier_ratio"] = blob.inlier_ratio;
  return json;
}

int detect(const DetectOptions& options) {
  CameraIntrinsics intrinsics;
  intrinsics.fx = requireNumber("--fx", options.fx, true);
  intrinsics.fy = requireNumber("--fy", options.fy, true);
  intrinsics.cx = requireNumber("--cx", options.cx, false);
  intrinsics.cy = requireNumber("--cy", options.cy, false);
  const double depth_scale = requireNumber("--depth-scale", options.depth_scale, true);
  PerceptionParameters parameters;
  if (!options.hsv_low.empty()) parameters.detector.hsv_low = parseHsv("--hsv-lo", options.hsv_low);
  if (!options.hsv_high.empty()) parameters.detector.hsv_high = parseHsv("--hsv-hi", options.hsv_high);
  const HsvColor& low = parameters.detector.hsv_low;
  const HsvColor& high = parameters.detector.hsv_high;
  if (low.saturation > high.saturation || low.value > high.value) {
    throw InputError{"--hsv-lo: saturation and value must not exceed --hsv-hi's"};
  }

  const image_io::PngImage color_file = readImage("--color", options.color_path);
  const image_io::PngImage depth_file = readImage("--depth", options.depth_path);
  if (color_file.width != depth_file.width || color_file.height != depth_file.height) {
    throw InputError{"--depth " + options.depth_path + " is " + sizeText(depth_file) + " but --color " +
                     options.color_path + " is " + sizeText(color_file) + ": they must be aligned pixel for pixel"};
  }
  Result<ColorImage, image_io::ImageIoCode> color = image_io::toColorImage(options.color_path, color_file);
  if (!color.ok()) throw InputError{"--color " + color.message()};
  Result<DepthImage, image_io::ImageIoCode> depth = image_io::toDepthImage(options.depth_path, depth_file, depth_scale);
  if (!depth.ok()) throw InputError{"--depth " + depth.message()};
  intrinsics.width = color.value().width;
  intrinsics.height = color.value().height;

  perception::BlobPipeline pipeline(parameters);
  const auto result = pipeline.process(color.value(), depth.value(), intrinsics);
  if (!result.ok()) throw InputError{result.message()};
  nlohmann::ordered_json output;
  output["blobs"] = nlohmann::ordered_json::array();
  for (const perception::Blob3d& blob : result.value().blobs) output["blobs"].push_back(blobJson(blob));
  output["time_ms"] = result.value().times.total_ms;
  std::cout << output.dump() << "\n";
  return kExitDone;
}

}  // namespace

int runDetectCommand(const DetectOptions& options) {
  try {
    return detect(options);
  } catch (const InputError& error) {
    std::cerr << "error: " << error.message << "\n";
    return kExitBadInput;
  }
}

}  // namespace bondline::apps
