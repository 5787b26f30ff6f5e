#include "bondline/agents/perception/pose_tracker.hpp"

#include <algorithm>
#include <tuple>

namespace bondline::perception {

PoseTracker::PoseTracker(const PoseTrackerParameters& parameters) : parameters_(parameters) {}

void PoseTracker::reset() {
  tracks_.clear();
  next_id_ = 1;
  current_id_ = 0;
}

std::optional<TrackedBlob> PoseTracker::current() const {
  for (const Track& track : tracks_) {
    if (track.id == current_id_) return TrackedBlob{track.id, track.blob, track.unseen_frames};
  }
  return std::nullopt;
}

Result<std::optional<TrackedBlob>, PerceptionCode> PoseTracker::update(const std::vector<Blob3d>& detections) {
  for (const Blob3d& detection : detections) {
    if (!allFinite(detection.position_m)) {
      return failure(PerceptionCode::invalid_input, "a detection's position is not finite");
    }
  }
  // Greedy nearest-neighbour: the closest (track, detection) pair within the
  // gate first, each used once.
  std::vector<std::tuple<double, std::size_t, std::size_t>> candidates;
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    for (std::size_t d = 0; d < detections.size(); ++d) {
      const double distance = (tracks_[t].blob.position_m - detections[d].position_m).norm();
      if (distance <= parameters_.gate_m) candidates.emplace_back(distance, t, d);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<bool> track_matched(tracks_.size(), false);
  std::vector<bool> detection_matched(detections.size(), false);
  for (const auto& [distance, t, d] : candidates) {
    if (track_matched[t] || detection_matched[d]) continue;
    track_matched[t] = detection_matched[d] = true;
    tracks_[t].blob = detections[d];
    tracks_[t].unseen_frames = 0;
    ++tracks_[t].seen_frames;
  }
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    if (!track_matched[t]) ++tracks_[t].unseen_frames;
  }
  std::erase_if(tracks_, [&](const Track& track) { return track.unseen_frames > parameters_.max_unseen_frames; });
  for (std::size_t d = 0; d < detections.size(); ++d) {
    if (!detection_matched[d]) tracks_.push_back(Track{next_id_++, detections[d], 0, 1});
  }
  const bool current_alive = std::any_of(tracks_.begin(), tracks_.end(),
                                         [&](const Track& track) { return track.id == current_id_; });
  if (!current_alive) {
    // The oldest track seen in this frame, else the oldest remembered one.
    current_id_ = 0;
    for (const bool must_be_seen : {true, false}) {
      for (const Track& track : tracks_) {  // ids increase along the vector
        if (!must_be_seen || track.unseen_frames == 0) {
          current_id_ = track.id;
          break;
        }
      }
      if (current_id_ != 0) break;
    }
  }
  return current();
}

}  // namespace bondline::perception
