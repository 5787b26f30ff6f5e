#include "detect_sequence.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <numeric>

#include "bondline/image_io/png_file.hpp"

namespace bondline::apps {
namespace {

using WallClock = std::chrono::steady_clock;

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

nlohmann::ordered_json blobsJson(const perception::FrameDetections& detections) {
  nlohmann::ordered_json blobs = nlohmann::ordered_json::array();
  for (const perception::Blob3d& blob : detections.blobs) blobs.push_back(blobJson(blob));
  return blobs;
}

// Nearest rank: the smallest value with at least `share` of the values at or below it.
double nearestRank(std::vector<double> values, double share) {
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<std::size_t>(std::ceil(share * static_cast<double>(values.size())));
  return values[std::clamp<std::size_t>(rank, 1, values.size()) - 1];
}

nlohmann::ordered_json orNull(const std::vector<double>& values, double (*figure)(const std::vector<double>&)) {
  return values.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(figure(values));
}

// File names need not be UTF-8; JSON must be: bad bytes become U+FFFD.
std::string dumped(const nlohmann::ordered_json& json) {
  return json.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

Status<FrameInputCode> badInput(std::string message) { return failure(FrameInputCode::bad_input, std::move(message)); }

// The decoded files, kept from frame to frame so that reading a recording
// allocates once.
struct DecodeBuffers {
  image_io::PngImage color_file;
  image_io::PngImage depth_file;
};

// Reads one pair into `color` and `depth`, reusing their buffers.
Status<FrameInputCode> readPair(const FramePair& pair, double depth_scale, DecodeBuffers& buffers, ColorImage& color,
                                DepthImage& depth) {
  if (const auto read = image_io::readPng(pair.depth_path, buffers.depth_file); !read) return badInput(read.message());
  if (const auto converted = image_io::toDepthImage(pair.depth_path, buffers.depth_file, depth_scale, depth); !converted) {
    return badInput(converted.message());
  }
  if (const auto read = image_io::readPng(pair.color_path, buffers.color_file); !read) return badInput(read.message());
  if (const auto converted = image_io::toColorImage(pair.color_path, buffers.color_file, color); !converted) {
    return badInput(converted.message());
  }
  return {};
}

double millisecondsSince(WallClock::time_point start) {
  return std::chrono::duration<double, std::milli>(WallClock::now() - start).count();
}

struct ReadFrame {
  ColorImage color;
  DepthImage depth;
  double read_ms = 0.0;
};

// Copies a decoded frame into the buffers the pipeline reads (their sizes do
// not change within a recording, so nothing is allocated after the first).
void stage(const ReadFrame& frame, ColorImage& color, DepthImage& depth) {
  color.width = frame.color.width;
  color.height = frame.color.height;
  color.rgb.assign(frame.color.rgb.begin(), frame.color.rgb.end());
  depth.width = frame.depth.width;
  depth.height = frame.depth.height;
  depth.depth_m.assign(frame.depth.depth_m.begin(), frame.depth.depth_m.end());
}

// This thread's CPU time, ms.
double threadCpuMilliseconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return 1e3 * static_cast<double>(now.tv_sec) + 1e-6 * static_cast<double>(now.tv_nsec);
}

std::string frameLine(const FramePair& pair, const perception::FrameDetections& detections, double cpu_ms,
                      double read_ms, bool warm) {
  nlohmann::ordered_json line;
  line["frame"] = pair.name;
  line["color"] = pair.color_path;
  line["depth"] = pair.depth_path;
  line["blobs"] = blobsJson(detections);
  line["time_ms"] = detections.times.total_ms;
  line["cpu_ms"] = cpu_ms;
  line["stages_ms"] = {{"mask", detections.times.mask_ms}, {"blobs", detections.times.blobs_ms},
                       {"plane", detections.times.plane_ms}, {"tracker", detections.times.tracker_ms}};
  line["read_ms"] = read_ms;
  line["warm"] = warm;
  return dumped(line);
}

}  // namespace

std::string singleFrameJson(const perception::FrameDetections& detections) {
  nlohmann::ordered_json output;
  output["blobs"] = blobsJson(detections);
  output["time_ms"] = detections.times.total_ms;
  return dumped(output);
}

std::string summaryJson(const SequenceTimes& times) {
  const auto warmPart = [](const std::vector<double>& all) {
    return std::vector<double>(all.begin() + std::min<std::size_t>(1, all.size()), all.end());
  };
  const std::vector<double> warm = warmPart(times.detect_ms);
  const std::vector<double> warm_cpu = warmPart(times.cpu_ms);
  const auto first = [](const std::vector<double>& all) {
    return all.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(all.front());
  };
  nlohmann::ordered_json summary;
  summary["frames"] = times.detect_ms.size();
  summary["frames_with_blobs"] = times.frames_with_blobs;
  summary["cold_ms"] = first(times.detect_ms);
  summary["cold_cpu_ms"] = first(times.cpu_ms);
  summary["warm_frames"] = warm.size();
  summary["warm_median_ms"] = orNull(warm, [](const std::vector<double>& v) { return nearestRank(v, 0.5); });
  summary["warm_p90_ms"] = orNull(warm, [](const std::vector<double>& v) { return nearestRank(v, 0.9); });
  summary["warm_mean_ms"] = orNull(warm, [](const std::vector<double>& v) {
    return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  });
  summary["warm_max_ms"] = orNull(warm, [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); });
  summary["warm_cpu_median_ms"] = orNull(warm_cpu, [](const std::vector<double>& v) { return nearestRank(v, 0.5); });
  summary["warm_cpu_p90_ms"] = orNull(warm_cpu, [](const std::vector<double>& v) { return nearestRank(v, 0.9); });
  summary["read_median_ms"] = orNull(times.read_ms, [](const std::vector<double>& v) { return nearestRank(v, 0.5); });
  summary["read_total_ms"] = std::accumulate(times.read_ms.begin(), times.read_ms.end(), 0.0);
  nlohmann::ordered_json line;
  line["summary"] = summary;
  return dumped(line);
}

Status<FrameInputCode> detectSequence(const std::vector<FramePair>& pairs, const SequenceOptions& options,
                                      std::ostream& out) {
  perception::BlobPipeline pipeline(options.parameters);  // once: every frame after the first reuses its state
  SequenceTimes times;
  times.detect_ms.reserve(pairs.size());
  times.read_ms.reserve(pairs.size());
  times.cpu_ms.reserve(pairs.size());
  const std::size_t read_ahead = static_cast<std::size_t>(std::max(1, options.read_ahead));
  std::vector<ReadFrame> batch(std::min(read_ahead, pairs.size()));
  DecodeBuffers buffers;
  ColorImage staged_color;  // what the pipeline reads: the same buffers every frame
  DepthImage staged_depth;
  for (std::size_t start = 0; start < pairs.size(); start += read_ahead) {
    const std::size_t count = std::min(read_ahead, pairs.size() - start);
    // The whole batch is decoded first and then detected back to back, each
    // frame copied into the staged buffers just before (both off the clock):
    // decoding a PNG right before a detection made it 1.6-1.8x slower, and a
    // frame read from where it was decoded rather than from the staged
    // buffers 1.2-1.4x (docs/BENCHMARKS.md, "Detection over a recording").
    Status<FrameInputCode> read_failure;
    std::size_t readable = 0;
    for (; readable < count; ++readable) {
      ReadFrame& frame = batch[readable];
      const WallClock::time_point read_start = WallClock::now();
      read_failure = readPair(pairs[start + readable], options.depth_scale, buffers, frame.color, frame.depth);
      if (!read_failure) break;
      frame.read_ms = millisecondsSince(read_start);
    }
    for (std::size_t j = 0; j < readable; ++j) {
      const FramePair& pair = pairs[start + j];
      const WallClock::time_point stage_start = WallClock::now();
      stage(batch[j], staged_color, staged_depth);
      const double read_ms = batch[j].read_ms + millisecondsSince(stage_start);
      const double cpu_start = threadCpuMilliseconds();
      const auto detected = pipeline.process(staged_color, staged_depth, options.intrinsics);
      const double cpu_ms = threadCpuMilliseconds() - cpu_start;
      if (!detected.ok()) return badInput(pair.color_path + ": " + detected.message());
      const perception::FrameDetections& detections = detected.value();
      out << frameLine(pair, detections, cpu_ms, read_ms, !times.detect_ms.empty()) << '\n';
      times.detect_ms.push_back(detections.times.total_ms);
      times.cpu_ms.push_back(cpu_ms);
      times.read_ms.push_back(read_ms);
      if (!detections.blobs.empty()) ++times.frames_with_blobs;
    }
    if (!read_failure) return read_failure;
  }
  out << summaryJson(times) << '\n';
  return {};
}

}  // namespace bondline::apps
