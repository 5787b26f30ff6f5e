#include "detect_command.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <utility>
#include <vector>

#include "bondline/agents/perception/blob_pipeline.hpp"
#include "bondline/agents/perception/perception_parameters.hpp"
#include "bondline/image_io/png_file.hpp"
#include "camera_intrinsics_file.hpp"
#include "detect_frames.hpp"
#include "detect_sequence.hpp"

namespace bondline::apps {

const char* const kDetectHelpFooter =
    "One frame (--color, --depth): one JSON object on stdout, camera optical frame (x right, y down,\n"
    "z forward), largest blob first:\n"
    "  {\"blobs\": [{\"u\", \"v\", \"radius_px\", \"position_m\": [x, y, z], \"normal\": [nx, ny, nz],\n"
    "              \"points\", \"inlier_ratio\"}], \"time_ms\"}\n"
    "  u, v: blob centroid in pixels (pixel centres at integers); radius_px: radius of the disc of\n"
    "  the blob's area; position_m: the paint's area centroid on the fitted plane; normal: unit,\n"
    "  toward the camera; points: depth points the plane was fitted to; inlier_ratio: share of them\n"
    "  consistent with the plane; time_ms: the detection itself (not reading the files).\n"
    "  Blobs with too few depth points are left out. No blob: \"blobs\": [] and exit status 0.\n"
    "A recording (--frames DIR or --frame-list FILE): one pipeline for all frames, one JSON line per\n"
    "frame, in order, then a summary line:\n"
    "  {\"frame\", \"color\", \"depth\", \"blobs\": [...as above...], \"time_ms\", \"cpu_ms\",\n"
    "   \"stages_ms\": {\"mask\", \"blobs\", \"plane\", \"tracker\"}, \"read_ms\", \"warm\"}\n"
    "  {\"summary\": {\"frames\", \"frames_with_blobs\", \"cold_ms\", \"cold_cpu_ms\", \"warm_frames\",\n"
    "               \"warm_median_ms\", \"warm_p90_ms\", \"warm_mean_ms\", \"warm_max_ms\",\n"
    "               \"warm_cpu_median_ms\", \"warm_cpu_p90_ms\", \"read_median_ms\", \"read_total_ms\"}}\n"
    "  time_ms: the detection's wall time; cpu_ms: its CPU time (without waits for the core);\n"
    "  read_ms: reading, decoding and staging both images (off the detection clock); warm: not the first\n"
    "  frame of the run (the pipeline's buffers and OpenCV's and PCL's state exist); cold_ms: the first.\n"
    "  Frames are read --read-ahead at a time (default 16), then detected back to back.\n"
    "  DIR holds <stem>_color.png with <stem>_depth.png, or subfolders color/ and depth/ with the same\n"
    "  file names; frames sorted by name, digit runs by value (frame_2 before frame_10). FILE: one\n"
    "  pair per line, colour path then depth path (relative to FILE's folder; \"quoted\" if a path has\n"
    "  spaces; '#' comments); frames in the file's order. Every file's header is checked first.\n"
    "Intrinsics: --fx --fy --cx --cy (the size is the images'), or --intrinsics FILE, a JSON object\n"
    "  {\"width\": 640, \"height\": 480, \"fx\": 615, \"fy\": 615, \"cx\": 320, \"cy\": 240}\n"
    "  (exactly these keys; the images must be of its size; every bad key is named).\n"
    "HSV thresholds use OpenCV's 8-bit convention: h 0-180 (degrees / 2), s and v 0-255; the defaults\n"
    "(5,150,50 to 22,255,255) match safety orange, sRGB (255, 103, 0), from bright to dim light.\n"
    "A hue range with h-lo > h-hi wraps through 0 (reds).\n"
    "--output FILE: the same lines into FILE, which is replaced only when the run completes.\n"
    "Exit status: 0 done, 2 bad input (missing or unreadable file, missing pair half, size mismatch,\n"
    "wrong channels or bit depth, empty folder, bad flag or intrinsics value), with the problem on\n"
    "stderr and nothing on stdout for it (a recording: nothing at all when the headers show it; a frame\n"
    "whose data turns out corrupt stops the run after the lines before it, without a summary).";

namespace {

constexpr int kExitDone = 0;
constexpr int kExitBadInput = 2;
constexpr int kMostReadAhead = 64;  // 64 frames of 640x480 held: 140 MB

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

// The output lines: stdout, or a file that replaces FILE only once the run
// has completed (a run that stops on bad input leaves FILE as it was).
class OutputTarget {
 public:
  explicit OutputTarget(const std::string& path) : path_(path) {
    if (path_.empty()) return;
    partial_path_ = path_ + ".partial";
    file_.open(partial_path_, std::ios::trunc);
    if (!file_) throw InputError{"--output " + path_ + ": cannot create " + partial_path_};
  }
  ~OutputTarget() {
    if (partial_path_.empty() || committed_) return;
    file_.close();
    std::error_code ignored;
    std::filesystem::remove(partial_path_, ignored);
  }
  OutputTarget(const OutputTarget&) = delete;
  OutputTarget& operator=(const OutputTarget&) = delete;

  std::ostream& stream() { return path_.empty() ? std::cout : file_; }

  void commit() {
    if (path_.empty()) {
      std::cout.flush();
      return;
    }
    file_.close();
    if (!file_) throw InputError{"--output " + path_ + ": cannot write " + partial_path_};
    std::error_code error;
    std::filesystem::rename(partial_path_, path_, error);
    if (error) throw InputError{"--output " + path_ + ": cannot replace the file (" + error.message() + ")"};
    committed_ = true;
  }

 private:
  std::string path_;
  std::string partial_path_;
  std::ofstream file_;
  bool committed_ = false;
};

// Either the four flags (the size then comes from the images) or the file.
struct IntrinsicsChoice {
  CameraIntrinsics intrinsics;
  bool size_known = false;  // from --intrinsics
};

IntrinsicsChoice chooseIntrinsics(const DetectOptions& options) {
  IntrinsicsChoice choice;
  if (!options.intrinsics_path.empty()) {
    for (const auto& [flag, value] : {std::pair{"--fx", &options.fx}, std::pair{"--fy", &options.fy},
                                      std::pair{"--cx", &options.cx}, std::pair{"--cy", &options.cy}}) {
      if (!value->empty()) throw InputError{std::string(flag) + ": not with --intrinsics (give one or the other)"};
    }
    Result<CameraIntrinsics, IntrinsicsFileCode> file = readIntrinsicsFile(options.intrinsics_path);
    if (!file.ok()) {
      std::string message = "--intrinsics " + file.message();
      if (file.issues().size() > 1) {
        message = "--intrinsics " + options.intrinsics_path + ":";
        for (const FieldIssue& issue : file.issues()) message += "\n  " + issue.text();
      }
      throw InputError{message};
    }
    choice.intrinsics = file.value();
    choice.size_known = true;
    return choice;
  }
  choice.intrinsics.fx = requireNumber("--fx", options.fx, true);
  choice.intrinsics.fy = requireNumber("--fy", options.fy, true);
  choice.intrinsics.cx = requireNumber("--cx", options.cx, false);
  choice.intrinsics.cy = requireNumber("--cy", options.cy, false);
  return choice;
}

PerceptionParameters chooseParameters(const DetectOptions& options) {
  PerceptionParameters parameters;
  if (!options.hsv_low.empty()) parameters.detector.hsv_low = parseHsv("--hsv-lo", options.hsv_low);
  if (!options.hsv_high.empty()) parameters.detector.hsv_high = parseHsv("--hsv-hi", options.hsv_high);
  const HsvColor& low = parameters.detector.hsv_low;
  const HsvColor& high = parameters.detector.hsv_high;
  if (low.saturation > high.saturation || low.value > high.value) {
    throw InputError{"--hsv-lo: saturation and value must not exceed --hsv-hi's"};
  }
  return parameters;
}

void detectOneFrame(const DetectOptions& options, const PerceptionParameters& parameters, IntrinsicsChoice choice,
                    double depth_scale, OutputTarget& output) {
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
  CameraIntrinsics& intrinsics = choice.intrinsics;
  if (choice.size_known && (intrinsics.width != color.value().width || intrinsics.height != color.value().height)) {
    throw InputError{"--color " + options.color_path + " is " + sizeText(color_file) + " but --intrinsics " +
                     options.intrinsics_path + " is for " + std::to_string(intrinsics.width) + "x" +
                     std::to_string(intrinsics.height)};
  }
  intrinsics.width = color.value().width;
  intrinsics.height = color.value().height;

  perception::BlobPipeline pipeline(parameters);
  const auto result = pipeline.process(color.value(), depth.value(), intrinsics);
  if (!result.ok()) throw InputError{result.message()};
  output.stream() << singleFrameJson(result.value()) << "\n";
}

void detectRecording(const DetectOptions& options, const PerceptionParameters& parameters, IntrinsicsChoice choice,
                     double depth_scale, OutputTarget& output) {
  const double read_ahead_value = requireNumber("--read-ahead", options.read_ahead, true);
  if (read_ahead_value != std::floor(read_ahead_value) || read_ahead_value > kMostReadAhead) {
    throw InputError{"--read-ahead: must be a whole number of frames in 1.." + std::to_string(kMostReadAhead) + ", got " +
                     options.read_ahead};
  }
  const int read_ahead = static_cast<int>(read_ahead_value);
  const bool from_folder = !options.frames_folder.empty();
  Result<FrameListing, FrameInputCode> listing =
      from_folder ? listFrameFolder(options.frames_folder) : readFrameList(options.frame_list);
  const std::string flag = from_folder ? "--frames " : "--frame-list ";
  if (!listing.ok()) throw InputError{flag + listing.message()};
  const FrameSize expected{choice.intrinsics.width, choice.intrinsics.height};
  const Result<FrameSize, FrameInputCode> size =
      checkFrameHeaders(listing.value().pairs, choice.size_known ? &expected : nullptr);
  if (!size.ok()) throw InputError{flag + (from_folder ? options.frames_folder : options.frame_list) + ":\n" + size.message()};
  choice.intrinsics.width = size.value().width;
  choice.intrinsics.height = size.value().height;
  if (listing.value().ignored_files > 0) {
    std::cerr << "note: " << options.frames_folder << ": " << listing.value().ignored_files
              << " file(s) not part of a colour/depth pair left out (the first: " << listing.value().first_ignored_file
              << ")\n";
  }
  SequenceOptions sequence;
  sequence.parameters = parameters;
  sequence.intrinsics = choice.intrinsics;
  sequence.depth_scale = depth_scale;
  sequence.read_ahead = read_ahead;
  const Status<FrameInputCode> run = detectSequence(listing.value().pairs, sequence, output.stream());
  if (!run.ok()) throw InputError{run.message()};
}

int detect(const DetectOptions& options) {
  const bool one_frame = !options.color_path.empty() || !options.depth_path.empty();
  const int sources = int{one_frame} + int{!options.frames_folder.empty()} + int{!options.frame_list.empty()};
  if (sources == 0) throw InputError{"--color and --depth, --frames or --frame-list: one is required"};
  if (sources > 1) throw InputError{"--color/--depth, --frames and --frame-list: give only one of them"};
  const IntrinsicsChoice intrinsics = chooseIntrinsics(options);
  const double depth_scale = requireNumber("--depth-scale", options.depth_scale, true);
  const PerceptionParameters parameters = chooseParameters(options);
  OutputTarget output(options.output_path);
  if (one_frame) {
    detectOneFrame(options, parameters, intrinsics, depth_scale, output);
  } else {
    detectRecording(options, parameters, intrinsics, depth_scale, output);
  }
  output.commit();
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
