#pragma once
// Keeps the identity of the blob being worked on across frames (paper
// section 6): detections are associated with tracks by nearest Euclidean
// distance within a gate (the reference has no gate: a far detection would
// have taken over the track), a track survives a number of frames unseen, and
// the output is always the current track: when a second blob appears the
// first is kept; only when the current track is dropped does another take over.
#include <optional>
#include <vector>

#include "bondline/agents/perception/blob_3d.hpp"
#include "bondline/agents/perception/perception_status.hpp"
#include "bondline/agents/perception/perception_parameters.hpp"

namespace bondline::perception {

struct Track {
  int id = 0;
  Blob3d blob;             // the latest detection associated with it
  int unseen_frames = 0;   // consecutive frames without a detection; 0 = seen in the latest
  int seen_frames = 0;
};

struct TrackedBlob {
  int track_id = 0;
  Blob3d blob;
  int unseen_frames = 0;   // > 0: the last known pose, not a new measurement
  bool seen() const { return unseen_frames == 0; }
};

class PoseTracker {
 public:
  explicit PoseTracker(const PoseTrackerParameters& parameters);

  // One call per frame with all of its detections (positions in one frame,
  // usually the camera's). A track unseen for more than max_unseen_frames
  // consecutive frames is dropped. A non-finite position rejects the whole
  // frame and leaves the tracks unchanged.
  Result<std::optional<TrackedBlob>, PerceptionCode> update(const std::vector<Blob3d>& detections);

  std::optional<TrackedBlob> current() const;
  const std::vector<Track>& tracks() const { return tracks_; }
  void reset();

 private:
  PoseTrackerParameters parameters_;
  std::vector<Track> tracks_;
  int next_id_ = 1;
  int current_id_ = 0;  // 0: none
};

}  // namespace bondline::perception
