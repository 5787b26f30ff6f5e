#include "bondline/agents/perception/perception_parameters.hpp"

#include "bondline/core/parameter_loaders.hpp"

namespace bondline {

using loaders::between;
using loaders::positive;

const char* toString(BlobDetectionMethod method) {
  return method == BlobDetectionMethod::contours ? "contours" : "simple_blob_detector";
}

namespace {

HsvColor readHsv(ParameterReader& reader, std::string_view key, const HsvColor& defaults, std::string_view description) {
  const Vector3 value = reader.vector3(key, NumberRule{"", {}, {}, 0.0, 255.0, {}, description},
                                       Vector3(defaults.hue, defaults.saturation, defaults.value));
  if (value.x() > 180.0) reader.fail(key, "hue must be <= 180 (OpenCV's 8-bit convention: degrees / 2)");
  return HsvColor{value.x(), value.y(), value.z()};
}

BlobDetectorParameters readDetector(ParameterReader reader) {
  const BlobDetectorParameters d;
  BlobDetectorParameters p;
  p.hsv_low = readHsv(reader, "hsv_low", d.hsv_low, "lower HSV bound [h 0-180, s 0-255, v 0-255]");
  p.hsv_high = readHsv(reader, "hsv_high", d.hsv_high, "upper HSV bound; hue below hsv_low's wraps through 0");
  if (p.hsv_low.saturation > p.hsv_high.saturation) reader.fail("hsv_low", "saturation above hsv_high's");
  if (p.hsv_low.value > p.hsv_high.value) reader.fail("hsv_low", "value above hsv_high's");
  p.min_area_px = reader.number("min_area_px", positive("px^2", d.min_area_px, "smallest blob area"));
  p.max_area_px = reader.number("max_area_px", positive("px^2", d.max_area_px, "largest blob area"));
  if (p.min_area_px >= p.max_area_px) reader.fail("min_area_px", "must be below max_area_px");
  p.min_inertia_ratio = reader.number(
      "min_inertia_ratio", between("", d.min_inertia_ratio, 0.0, 1.0, "minor / major second moment of a blob"));
  p.max_blobs = reader.integer("max_blobs", between("", d.max_blobs, 1, 64, "largest blobs kept per frame"));
  const std::string method = reader.text("method", std::string(toString(d.method)),
                                         {"contours", "simple_blob_detector"}, "blob detection on the colour mask");
  p.method = method == "contours" ? BlobDetectionMethod::contours : BlobDetectionMethod::simple_blob_detector;
  return p;
}

BlobPlaneParameters readPlane(ParameterReader reader) {
  const BlobPlaneParameters d;
  BlobPlaneParameters p;
  p.ransac_threshold_m = reader.number(
      "ransac_threshold_m", NumberRule{"m", d.ransac_threshold_m, 0.0, {}, 0.2, {}, "RANSAC inlier distance"});
  p.ransac_iterations =
      reader.integer("ransac_iterations", between("", d.ransac_iterations, 1, 100000, "RANSAC iterations at most"));
  p.ransac_max_points = reader.integer(
      "ransac_max_points", between("", d.ransac_max_points, 10, 1000000, "RANSAC subsample size at most"));
  p.fit_max_points = reader.integer(
      "fit_max_points", between("", d.fit_max_points, 10, 10000000, "least-squares refit points at most"));
  p.region_scale = reader.number(
      "region_scale", between("", d.region_scale, 1.0, 4.0, "plane region: the blob's ellipse scaled by this"));
  p.min_points =
      reader.integer("min_points", between("", d.min_points, 3, 1000000, "fewest points with depth for a 3-D blob"));
  return p;
}

PoseTrackerParameters readTracker(ParameterReader reader) {
  const PoseTrackerParameters d;
  PoseTrackerParameters p;
  p.gate_m = reader.number("gate_m", positive("m", d.gate_m, "association distance gate"));
  p.max_unseen_frames = reader.integer(
      "max_unseen_frames", between("frames", d.max_unseen_frames, 0, 100000, "frames a track survives unseen"));
  return p;
}

BlobKalmanParameters readKalman(ParameterReader reader) {
  const BlobKalmanParameters d;
  BlobKalmanParameters p;
  p.rate_hz = reader.number("rate_hz", between("Hz", d.rate_hz, 1.0, 1000.0, "prediction rate"));
  p.acceleration_noise = reader.number(
      "acceleration_noise", positive("m/s^(3/2)", d.acceleration_noise, "process noise: root of the white-acceleration density"));
  p.measurement_noise_m =
      reader.number("measurement_noise_m", positive("m", d.measurement_noise_m, "position measurement std"));
  p.initial_velocity_std =
      reader.number("initial_velocity_std", positive("m/s", d.initial_velocity_std, "velocity std at initialisation"));
  p.reset_silence_s =
      reader.number("reset_silence_s", positive("s", d.reset_silence_s, "reset after this long without measurements"));
  return p;
}

SynchronizerParameters readSynchronizer(ParameterReader reader) {
  const SynchronizerParameters d;
  SynchronizerParameters p;
  p.max_interval_s =
      reader.number("max_interval_s", between("s", d.max_interval_s, 0.0, 1.0, "largest colour-depth stamp gap paired"));
  p.queue_size = reader.integer("queue_size", between("", d.queue_size, 1, 1000, "frames queued per stream"));
  p.min_frame_period_s = reader.number(
      "min_frame_period_s", between("s", d.min_frame_period_s, 0.0, 10.0, "lower bound on a stream's frame period; 0 = unknown"));
  return p;
}

BlobLockParameters readLock(ParameterReader reader) {
  const BlobLockParameters d;
  BlobLockParameters p;
  p.min_consecutive_detections = reader.integer(
      "min_consecutive_detections",
      between("frames", d.min_consecutive_detections, 1, 100000, "frames in a row measuring the blob before a lock"));
  p.max_position_std_m = reader.number(
      "max_position_std_m", positive("m", d.max_position_std_m, "largest filter position std that counts as locked"));
  return p;
}

FramePoseParameters readFramePose(ParameterReader reader) {
  const FramePoseParameters d;
  FramePoseParameters p;
  p.history_s = reader.number("history_s", between("s", d.history_s, 0.01, 60.0, "odometry kept to find a frame's pose"));
  p.max_extrapolation_s = reader.number(
      "max_extrapolation_s",
      between("s", d.max_extrapolation_s, 0.0, 1.0, "a frame this far outside the odometry still gets a pose"));
  return p;
}

}  // namespace

PerceptionParameters readPerceptionParameters(ParameterReader& reader) {
  const PerceptionParameters d;
  PerceptionParameters p;
  p.processing_latency_s = reader.number(
      "processing_latency_s",
      between("s", d.processing_latency_s, 0.0, 1.0,
              "simulated computing time of the perception; detections are used this long after their frames"));
  p.detector = readDetector(reader.section("detector", false, "colour segmentation and blob detection"));
  p.plane = readPlane(reader.section("plane", false, "3-D blob: RANSAC plane and centroid"));
  p.tracker = readTracker(reader.section("tracker", false, "pose tracker"));
  p.kalman = readKalman(reader.section("kalman", false, "world-frame constant-velocity Kalman filter"));
  p.synchronizer = readSynchronizer(reader.section("synchronizer", false, "colour-depth approximate-time pairing"));
  p.lock = readLock(reader.section("lock", false, "when the world estimate counts as locked"));
  p.frame_pose = readFramePose(reader.section("frame_pose", false, "the vehicle's pose at a frame's exposure"));
  return p;
}

PerceptionParameters loadPerceptionParametersText(std::string_view yaml_text, std::string_view source_name) {
  ConfigErrors errors;
  PerceptionParameters parameters;
  const auto document = parseYaml(yaml_text, source_name, errors);
  if (!document) throw ConfigError(errors);
  {
    ParameterReader root(*document, "", "", errors, nullptr);
    parameters = readPerceptionParameters(root);
  }  // the reader reports unknown keys as it goes out of scope
  if (!errors.empty()) throw ConfigError(errors);
  return parameters;
}

}  // namespace bondline
