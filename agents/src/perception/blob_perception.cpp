#include "bondline/agents/perception/blob_perception.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "bondline/core/units.hpp"

namespace bondline::perception {
namespace {

using WallClock = std::chrono::steady_clock;

double millisecondsSince(WallClock::time_point start) {
  return std::chrono::duration<double, std::milli>(WallClock::now() - start).count();
}

// A camera's frames come on its rate's grid: no frame of one stream follows
// another sooner than (nearly) a period, so a pair can go out as soon as both
// halves are in, instead of waiting a frame for proof. The margin allows for
// a real camera's jitter.
SynchronizerParameters withCameraPeriod(SynchronizerParameters parameters, const CameraParameters& camera) {
  if (parameters.min_frame_period_s <= 0.0 && camera.rate_hz > 0.0) {
    parameters.min_frame_period_s = 0.9 / camera.rate_hz;
  }
  return parameters;
}

// The attitude after turning at body rates `angular_velocity` for `dt`.
Quaternion integrateAttitude(const Quaternion& orientation, const Vector3& angular_velocity, double dt) {
  const Vector3 rotation = angular_velocity * dt;
  const double angle = rotation.norm();
  if (angle < 1e-12) return orientation;
  return (orientation * Quaternion(Eigen::AngleAxisd(angle, rotation / angle))).normalized();
}

}  // namespace

BlobPerception::BlobPerception(const PerceptionParameters& parameters, const CameraParameters& camera,
                               std::string vehicle_id)
    : parameters_(parameters),
      intrinsics_(camera.intrinsics),
      vehicle_id_(std::move(vehicle_id)),
      synchronizer_(withCameraPeriod(parameters.synchronizer, camera)),
      pipeline_(parameters),
      world_(parameters.kalman, camera.opticalInBody()) {}

void BlobPerception::reset() {
  synchronizer_.reset();
  pipeline_.resetTracker();
  world_.reset();
  poses_.clear();
  estimate_ = PerceptionEstimate{};
  counters_ = PerceptionCounters{};
  radius_sum_m_ = 0.0;
  radius_count_ = 0;
  last_detection_stamp_s_ = 0.0;
  fresh_ = false;
}

PerceptionInput PerceptionInput::take(SensorReadings& readings, const control::VehicleEstimate& estimate) {
  PerceptionInput input;
  if (readings.odometry) {
    input.pose = EstimatedPose{readings.odometry->time_s, estimate.pose, estimate.linear_velocity,
                               estimate.angular_velocity};
  }
  input.color_image = std::move(readings.color_image);
  input.depth_image = std::move(readings.depth_image);
  return input;
}

void BlobPerception::recordPose(const EstimatedPose& sample) {
  if (!std::isfinite(sample.time_s) || !allFinite(sample.pose.position) || !allFinite(sample.pose.orientation) ||
      !allFinite(sample.linear_velocity) || !allFinite(sample.angular_velocity) ||
      sample.pose.orientation.norm() < 1e-9) {
    return;
  }
  if (!poses_.empty() && sample.time_s <= poses_.back().time_s) return;
  poses_.push_back(EstimatedPose{sample.time_s, Pose{sample.pose.position, sample.pose.orientation.normalized()},
                                 sample.linear_velocity, sample.angular_velocity});
  while (poses_.size() > 2 && poses_.front().time_s < sample.time_s - parameters_.frame_pose.history_s) {
    poses_.pop_front();
  }
}

std::optional<Pose> BlobPerception::poseAt(double time_s) const {
  if (poses_.empty() || !std::isfinite(time_s)) return std::nullopt;
  const double limit = parameters_.frame_pose.max_extrapolation_s;
  const auto extrapolate = [&](const EstimatedPose& sample) -> std::optional<Pose> {
    const double dt = time_s - sample.time_s;
    if (std::abs(dt) > limit) return std::nullopt;
    return Pose{sample.pose.position + dt * sample.linear_velocity,
                integrateAttitude(sample.pose.orientation, sample.angular_velocity, dt)};
  };
  if (time_s >= poses_.back().time_s) return extrapolate(poses_.back());
  if (time_s <= poses_.front().time_s) return extrapolate(poses_.front());
  const auto after = std::upper_bound(poses_.begin(), poses_.end(), time_s,
                                      [](double t, const EstimatedPose& sample) { return t < sample.time_s; });
  const EstimatedPose& later = *after;
  const EstimatedPose& earlier = *std::prev(after);
  const double share = (time_s - earlier.time_s) / (later.time_s - earlier.time_s);
  return Pose{earlier.pose.position + share * (later.pose.position - earlier.pose.position),
              earlier.pose.orientation.slerp(share, later.pose.orientation).normalized()};
}

std::vector<PerceptionFrameReport> BlobPerception::absorb(const SensorReadings& readings,
                                                          const control::VehicleEstimate& estimate) {
  SensorReadings frames;  // copies: the caller keeps its readings
  frames.odometry = readings.odometry;
  frames.color_image = readings.color_image;
  frames.depth_image = readings.depth_image;
  return absorb(PerceptionInput::take(frames, estimate));
}

std::vector<PerceptionFrameReport> BlobPerception::absorb(PerceptionInput input) {
  if (input.pose) recordPose(*input.pose);
  if (input.color_image) {
    ++counters_.color_frames;
    if (!synchronizer_.pushFirst(std::move(*input.color_image))) ++counters_.rejected_frames;
  }
  if (input.depth_image) {
    ++counters_.depth_frames;
    if (!synchronizer_.pushSecond(std::move(*input.depth_image))) ++counters_.rejected_frames;
  }
  std::vector<PerceptionFrameReport> reports;
  while (auto pair = synchronizer_.takePair()) reports.push_back(process(std::move(pair->first), pair->second));
  counters_.synchronizer = synchronizer_.counters();
  return reports;
}

double BlobPerception::radiusOnSurface(const Blob3d& blob) const {
  // A pixel at camera-frame point P on a plane of normal n covers z^3 / (fx fy |n . P|).
  const Vector3& point = blob.position_m;
  const double facing = std::abs(blob.normal.normalized().dot(point));
  if (!(facing > 1e-9)) return 0.0;
  const double pixel_area = point.z() * point.z() * point.z() / (intrinsics_.fx * intrinsics_.fy * facing);
  return std::sqrt(std::max(blob.image.area_px, 0.0) * pixel_area / kPi);
}

PerceptionFrameReport BlobPerception::process(ColorImage color, const DepthImage& depth) {
  const WallClock::time_point start = WallClock::now();
  PerceptionFrameReport report;
  report.color_stamp_s = color.stamp_s;
  report.depth_stamp_s = depth.stamp_s;
  ++counters_.frames;
  const std::optional<Pose> body_in_world = poseAt(color.stamp_s);
  if (!body_in_world) {
    ++counters_.frames_without_pose;
    report.estimate = estimate_;
    last_color_ = std::move(color);
    return report;
  }
  report.has_pose = true;
  report.body_in_world = *body_in_world;
  const Result<FrameDetections, PerceptionCode> detections = pipeline_.process(color, depth, intrinsics_);
  if (!detections.ok()) {
    ++counters_.failed_frames;
    report.status = detections.status();
    report.estimate = estimate_;
    last_color_ = std::move(color);
    return report;
  }
  report.pipeline_times = detections.value().times;
  report.blobs = static_cast<int>(detections.value().blobs.size());
  const WallClock::time_point world_start = WallClock::now();
  const std::optional<TrackedBlob>& tracked = detections.value().tracked;
  const Result<WorldBlobEstimate, PerceptionCode> world = world_.update(color.stamp_s, tracked, *body_in_world);
  if (!world.ok()) {
    ++counters_.failed_frames;
    report.status = world.status();
    report.estimate = estimate_;
    last_color_ = std::move(color);
    return report;
  }
  report.detected = world.value().measured;
  if (report.detected) {
    ++counters_.detected_frames;
    report.measured_blob = tracked->blob.image;
  }
  updateEstimate(world.value(), tracked, report.detected, color.stamp_s);
  estimate_.frame_stamp_s = color.stamp_s;
  report.world_ms = millisecondsSince(world_start);
  report.estimate = estimate_;
  fresh_ = true;
  last_color_ = std::move(color);
  report.total_ms = millisecondsSince(start);
  return report;
}

void BlobPerception::updateEstimate(const WorldBlobEstimate& world, const std::optional<TrackedBlob>& tracked,
                                    bool detected, double stamp_s) {
  if (!world.valid) {
    estimate_ = PerceptionEstimate{};
    radius_sum_m_ = 0.0;
    radius_count_ = 0;
    return;
  }
  // The filter starts afresh on a new track, and after a silence longer than
  // its reset: then so do the lock, the detection run and the radius mean.
  const bool restarted = !estimate_.valid || world.track_id != estimate_.track_id ||
                         (detected && stamp_s - last_detection_stamp_s_ > parameters_.kalman.reset_silence_s);
  if (restarted) {
    estimate_.locked = false;
    estimate_.consecutive_detections = 0;
    radius_sum_m_ = 0.0;
    radius_count_ = 0;
  }
  if (detected) {
    ++estimate_.consecutive_detections;
    last_detection_stamp_s_ = stamp_s;
    const double radius = radiusOnSurface(tracked->blob);
    if (radius > 0.0) {
      radius_sum_m_ += radius;
      ++radius_count_;
    }
  } else {
    estimate_.consecutive_detections = 0;
  }
  estimate_.valid = true;
  estimate_.track_id = world.track_id;
  estimate_.position = world.position;
  estimate_.velocity = world.velocity;
  estimate_.normal = world.normal;
  estimate_.position_std_m = world.position_std;
  estimate_.radius_m = radius_count_ > 0 ? radius_sum_m_ / radius_count_ : 0.0;
  const BlobLockParameters& lock = parameters_.lock;
  if (world.position_std > lock.max_position_std_m) {
    estimate_.locked = false;
  } else if (estimate_.consecutive_detections >= lock.min_consecutive_detections) {
    estimate_.locked = true;
  }
}

std::optional<DetectionMessage> BlobPerception::takeDetection(double time_s) {
  if (!fresh_) return std::nullopt;
  fresh_ = false;
  if (!estimate_.valid || !std::isfinite(time_s)) return std::nullopt;
  if (time_s - estimate_.frame_stamp_s > parameters_.kalman.reset_silence_s) return std::nullopt;
  DetectionMessage message;
  message.vehicle_id = vehicle_id_;
  message.time_s = time_s;
  message.position = estimate_.position;
  message.normal = estimate_.normal;
  message.radius_m = estimate_.radius_m;
  message.track_id = estimate_.track_id;
  message.locked = estimate_.locked;
  return message;
}

}  // namespace bondline::perception
