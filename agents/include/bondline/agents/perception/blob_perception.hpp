#pragma once
// The manipulator's on-board blob perception (paper section 6, Figure 6) as
// one component: colour and depth frames as they come out of the hardware
// interface are paired by the approximate-time synchroniser, each pair runs
// through the BlobPipeline (mask, blobs, plane fit, tracker), the tracked blob
// goes into the world with the vehicle's own odometry at the frame's exposure
// and the camera's mount, and the BlobWorldEstimator filters it.
//
// The vehicle's pose at an exposure is interpolated in the odometry absorbed
// over the last FramePoseParameters::history_s (linear in position, slerp in
// attitude; extrapolated with the sample's velocities by at most
// max_extrapolation_s). The pose of the call itself would be wrong by the
// vehicle's motion between exposure and delivery.
//
// Lock: the estimate is `locked` once BlobLockParameters::min_consecutive_detections
// frames in a row measured the tracked blob and the filter's position standard
// deviation is within max_position_std_m; it stays locked through a missed
// frame while the deviation stays within the bound, and unlocks when the
// deviation grows past it (a dropout), the filter resets (silence) or another
// track takes over.
//
// Time is an argument: frames carry their exposure stamps, odometry its own,
// takeDetection the caller's clock. Stage times are wall-clock measurements
// for reports only; nothing depends on them.
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "bondline/agents/control/flight_control_stack.hpp"
#include "bondline/agents/perception/approximate_time_synchronizer.hpp"
#include "bondline/agents/perception/blob_pipeline.hpp"
#include "bondline/agents/perception/blob_world_estimator.hpp"
#include "bondline/core/camera_parameters.hpp"
#include "bondline/core/mission_messages.hpp"
#include "bondline/agents/perception/perception_parameters.hpp"
#include "bondline/core/vehicle_hardware.hpp"

namespace bondline::perception {

// The world estimate after the latest processed frame.
struct PerceptionEstimate {
  bool valid = false;                   // the filter holds a blob
  bool locked = false;                  // converged (see the header comment)
  int track_id = 0;
  Vector3 position = Vector3::Zero();   // m, world, filtered
  Vector3 velocity = Vector3::Zero();   // m/s, the filter's drift state
  Vector3 normal = -Vector3::UnitX();   // outward unit normal, world, facing the vehicle
  double position_std_m = 0.0;          // per axis, from the filter
  double radius_m = 0.0;                // mean blob radius since the filter (re)started
  int consecutive_detections = 0;       // frames in a row that measured the tracked blob
  double frame_stamp_s = 0.0;           // colour stamp of the frame it was last updated with
};

// What one colour-depth pair did.
struct PerceptionFrameReport {
  double color_stamp_s = 0.0;
  double depth_stamp_s = 0.0;
  bool has_pose = false;          // odometry covered the exposure
  bool detected = false;          // the tracked blob was measured in this frame
  Status<PerceptionCode> status;  // a stage's failure (the frame then changes nothing)
  int blobs = 0;                  // 3-D blobs found
  std::optional<ImageBlob> measured_blob;  // the tracked blob in this frame's image, when detected
  Pose body_in_world;             // the interpolated pose used (valid when has_pose)
  StageTimes pipeline_times;      // wall clock
  double world_ms = 0.0;          // world transform and filter, wall clock
  double total_ms = 0.0;          // the whole pair, wall clock
  PerceptionEstimate estimate;    // after this frame
};

struct PerceptionCounters {
  std::uint64_t color_frames = 0;       // received
  std::uint64_t depth_frames = 0;
  std::uint64_t rejected_frames = 0;    // non-finite or out-of-order stamps
  std::uint64_t frames = 0;             // pairs processed (with or without a pose)
  std::uint64_t detected_frames = 0;    // pairs that measured the tracked blob
  std::uint64_t frames_without_pose = 0;
  std::uint64_t failed_frames = 0;      // a stage rejected the pair
  SynchronizerCounters synchronizer;
};

// The agent's estimate at an odometry sample's stamp: what the perception
// interpolates a frame's pose in.
struct EstimatedPose {
  double time_s = 0.0;  // the odometry sample's stamp
  Pose pose;
  Vector3 linear_velocity = Vector3::Zero();   // world
  Vector3 angular_velocity = Vector3::Zero();  // body
};

// What the perception takes from one hardware read, and nothing else: a
// fraction of the readings and the estimate, so that queueing it per
// odometry sample (OffTickPerception) stays cheap.
struct PerceptionInput {
  std::optional<EstimatedPose> pose;  // with an odometry sample
  std::optional<ColorImage> color_image;
  std::optional<DepthImage> depth_image;

  // `estimate`: the agent's, after absorbing `readings` (its pose is taken as
  // the pose at the odometry sample's stamp). The frames are moved out.
  static PerceptionInput take(SensorReadings& readings, const control::VehicleEstimate& estimate);
};

class BlobPerception {
 public:
  BlobPerception(const PerceptionParameters& parameters, const CameraParameters& camera, std::string vehicle_id);

  // Takes the readings of one hardware read(): odometry (with `estimate`, the
  // agent's estimate after absorbing these readings, whose pose is taken as the
  // pose at the odometry sample's stamp) and colour and depth frames. Returns
  // a report for each pair processed, oldest first (usually none or one).
  std::vector<PerceptionFrameReport> absorb(const SensorReadings& readings, const control::VehicleEstimate& estimate);
  std::vector<PerceptionFrameReport> absorb(PerceptionInput input);

  const PerceptionEstimate& estimate() const { return estimate_; }
  const PerceptionCounters& counters() const { return counters_; }
  // The colour image of the latest processed pair (for saving a frame).
  const ColorImage& lastColorImage() const { return last_color_; }

  // The estimate as a detection message stamped `time_s` (the caller's
  // clock), once per processed frame: none when no frame was processed since
  // the last call, when there is no valid estimate, or when the latest frame is
  // older than the filter's reset silence at `time_s`.
  std::optional<DetectionMessage> takeDetection(double time_s);

  // Forgets frames, poses, tracks and the estimate (a new search).
  void reset();

  const std::string& vehicleId() const { return vehicle_id_; }
  const CameraIntrinsics& intrinsics() const { return intrinsics_; }

 private:
  void recordPose(const EstimatedPose& pose);
  std::optional<Pose> poseAt(double time_s) const;
  PerceptionFrameReport process(ColorImage color, const DepthImage& depth);
  void updateEstimate(const WorldBlobEstimate& world, const std::optional<TrackedBlob>& tracked, bool detected,
                      double stamp_s);
  double radiusOnSurface(const Blob3d& blob) const;

  PerceptionParameters parameters_;
  CameraIntrinsics intrinsics_;
  std::string vehicle_id_;
  ApproximateTimeSynchronizer<ColorImage, DepthImage> synchronizer_;
  BlobPipeline pipeline_;
  BlobWorldEstimator world_;
  std::deque<EstimatedPose> poses_;
  PerceptionEstimate estimate_;
  PerceptionCounters counters_;
  ColorImage last_color_;
  double radius_sum_m_ = 0.0;
  int radius_count_ = 0;
  double last_detection_stamp_s_ = 0.0;
  bool fresh_ = false;  // a frame was processed since the last takeDetection
};

}  // namespace bondline::perception
