#include "bondline/agents/perception/blob_world_estimator.hpp"

namespace bondline::perception {

BlobWorldEstimator::BlobWorldEstimator(const BlobKalmanParameters& kalman, const Pose& camera_in_body)
    : transform_(camera_in_body), filter_(kalman) {}

void BlobWorldEstimator::reset() {
  filter_.reset();
  normal_sum_.setZero();
  estimate_ = WorldBlobEstimate{};
}

Result<WorldBlobEstimate, PerceptionCode> BlobWorldEstimator::update(double time_s, const std::optional<TrackedBlob>& tracked,
                                                                     const Pose& body_in_world) {
  std::optional<WorldBlob> measured;
  if (tracked && tracked->seen()) {
    const Result<WorldBlob, PerceptionCode> world =
        transform_.toWorld(tracked->blob.position_m, tracked->blob.normal, body_in_world);
    if (!world.ok()) return world.status();
    measured = world.value();
  } else if (!allFinite(body_in_world.position) || !allFinite(body_in_world.orientation)) {
    return failure(PerceptionCode::invalid_input, "non-finite odometry");
  }
  // Another blob took over the track: what was learnt is about the old one.
  const bool new_track = measured && estimate_.valid && tracked->track_id != estimate_.track_id;
  if (new_track) {
    filter_.reset();
    normal_sum_.setZero();
  }
  const Result<BlobEstimate, PerceptionCode> filtered =
      filter_.update(time_s, measured ? std::optional<Vector3>(measured->position) : std::nullopt);
  if (!filtered.ok()) return filtered.status();
  if (!filtered.value().valid) {
    normal_sum_.setZero();
    estimate_ = WorldBlobEstimate{};
    return estimate_;
  }
  if (measured) {
    // The filter has just (re)started, after a silence perhaps: so does the mean.
    if (filtered.value().started_s == time_s) normal_sum_.setZero();
    normal_sum_ += measured->normal;
    estimate_.track_id = tracked->track_id;
    estimate_.latest_measurement = *measured;
  }
  estimate_.valid = true;
  estimate_.measured = measured.has_value();
  estimate_.position = filtered.value().position;
  estimate_.velocity = filtered.value().velocity;
  estimate_.position_std = filtered.value().position_std;
  if (normal_sum_.norm() > 1e-9) {
    Pose body = body_in_world;
    body.orientation.normalize();
    const Matrix3 orientation = disambiguateBlobOrientation(blobOrientationFromNormal(normal_sum_.normalized()),
                                                            body.orientation.toRotationMatrix());
    estimate_.orientation = orientation;
    estimate_.normal = -orientation.col(0);
  }
  return estimate_;
}

}  // namespace bondline::perception
