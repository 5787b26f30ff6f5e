#pragma once
// The blob perception off the control tick. A colour-depth pair costs the
// BlobPipeline 2-4 ms (mask, blobs, RANSAC plane, tracker): run inside a
// 500 Hz control tick it would miss one or two periods for every frame. The
// agent hands the readings the perception needs (odometry with the estimate
// that absorbed it, colour and depth frames) to a ComputeWorker, in order,
// and takes the results (frame reports, detections) back on the first tick at
// which the worker says they may be used (compute_worker.hpp: in simulation
// `perception.processing_latency_s` of agent time after the frames came, so a
// run replays exactly).
//
// The BlobPerception itself is touched only by the jobs, one at a time in the
// order they were handed over; the agent reads the copies each job leaves.
// Odometry is batched with the next frame, so that a frame's pose is
// interpolated in exactly the odometry that came before it, as when the
// pipeline ran in the tick; while no frames come (the camera is off) only the
// last frame_pose.history_s of it is kept.
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bondline/agents/compute_worker.hpp"
#include "bondline/agents/perception/blob_perception.hpp"

namespace bondline::perception {

class OffTickPerception {
 public:
  // `worker` must outlive this object.
  OffTickPerception(const PerceptionParameters& parameters, const CameraParameters& camera, std::string vehicle_id,
                    ComputeWorker& worker);

  // The readings of one tick and the agent's estimate after absorbing them.
  void absorb(SensorReadings&& readings, const control::VehicleEstimate& estimate, double time_s);
  // A new search: forgets frames, poses, tracks and the estimate, after the
  // readings already handed over; detections from those are not delivered.
  void reset(double time_s);
  // Takes the results that may be used at `time_s`, oldest first.
  void deliver(double time_s);
  // Nothing in flight and nothing delivered last time: deliver() would do nothing.
  bool idle() const noexcept { return in_flight_.empty() && reports_.empty(); }

  // What the latest deliver() took (usually none or one report).
  const std::vector<PerceptionFrameReport>& reports() const { return reports_; }
  // The colour image of the latest delivered pair, when that pair measured
  // the blob (for saving a frame); null otherwise.
  const ColorImage* latestDetectedImage() const { return latest_image_ ? &*latest_image_ : nullptr; }
  std::vector<DetectionMessage> takeDetections();
  // As of the latest delivered job.
  const PerceptionEstimate& estimate() const { return estimate_; }
  const PerceptionCounters& counters() const { return counters_; }

 private:
  struct Slice {
    double time_s = 0.0;
    PerceptionInput input;
  };
  struct Output {
    std::vector<PerceptionFrameReport> reports;
    std::optional<DetectionMessage> detection;
    std::optional<ColorImage> detected_image;
    PerceptionEstimate estimate;
    PerceptionCounters counters;
  };
  struct InFlight {
    ComputeTicket ticket;
    std::shared_ptr<Output> output;
    std::uint64_t search = 0;  // the search it belongs to (reset() starts the next)
  };

  void start(bool reset_after);
  void pushPending(Slice slice);
  Slice& pendingAt(std::size_t index) { return pending_[(pending_head_ + index) % pending_.size()]; }

  // Shared by this object and the jobs it started: a job may still run when
  // the agent is destroyed (the worker finishes the running one).
  std::shared_ptr<BlobPerception> perception_;
  ComputeWorker& worker_;
  double history_s_;
  // A ring, oldest at pending_head_, whose storage is kept across hand-overs:
  // not a deque, which at this element size allocates a node per odometry
  // sample (a fresh stretch of memory every 4 ms, evicting the physics'
  // working set from the cache). It grows only when full.
  std::vector<Slice> pending_;
  std::size_t pending_head_ = 0;
  std::size_t pending_count_ = 0;
  std::deque<InFlight> in_flight_;
  std::uint64_t search_ = 0;
  std::vector<PerceptionFrameReport> reports_;
  std::optional<ColorImage> latest_image_;
  std::vector<DetectionMessage> detections_;
  PerceptionEstimate estimate_;
  PerceptionCounters counters_;
};

}  // namespace bondline::perception
