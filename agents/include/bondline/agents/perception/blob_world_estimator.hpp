#pragma once
// The invariant end of Figure 6: the tracked blob, measured in the camera
// frame, into the world with the vehicle's odometry (world_transform.hpp),
// smoothed by the constant-velocity Kalman filter (blob_kalman_filter.hpp).
// Only a blob seen in the current frame is a measurement: the tracker's
// remembered pose is in the camera frame of an older frame, and the vehicle
// has moved since. The normal is the mean of the measured world normals since
// the filter (re)started (the surface does not turn in the world); a change
// of track starts the filter afresh.
#include <optional>

#include "bondline/agents/perception/blob_kalman_filter.hpp"
#include "bondline/agents/perception/pose_tracker.hpp"
#include "bondline/agents/perception/world_transform.hpp"

namespace bondline::perception {

struct WorldBlobEstimate {
  bool valid = false;
  bool measured = false;                   // this update carried a measurement
  int track_id = 0;
  Vector3 position = Vector3::Zero();      // m, world, filtered
  Vector3 velocity = Vector3::Zero();      // m/s
  double position_std = 0.0;               // m per axis, from the filter
  Vector3 normal = -Vector3::UnitX();      // outward, facing the vehicle
  Matrix3 orientation = Matrix3::Identity();  // eq. (22) applied with the latest body attitude
  WorldBlob latest_measurement;            // unfiltered, valid when `measured`
};

class BlobWorldEstimator {
 public:
  BlobWorldEstimator(const BlobKalmanParameters& kalman, const Pose& camera_in_body);

  Result<WorldBlobEstimate, PerceptionCode> update(double time_s, const std::optional<TrackedBlob>& tracked,
                                                   const Pose& body_in_world);

  const WorldBlobEstimate& estimate() const { return estimate_; }
  void reset();

 private:
  WorldTransform transform_;
  BlobKalmanFilter filter_;
  Vector3 normal_sum_ = Vector3::Zero();
  WorldBlobEstimate estimate_;
};

}  // namespace bondline::perception
