#include "bondline/agents/perception/off_tick_perception.hpp"

#include <algorithm>
#include <utility>

namespace bondline::perception {

OffTickPerception::OffTickPerception(const PerceptionParameters& parameters, const CameraParameters& camera,
                                     std::string vehicle_id, ComputeWorker& worker)
    : perception_(std::make_shared<BlobPerception>(parameters, camera, std::move(vehicle_id))),
      worker_(worker),
      history_s_(parameters.frame_pose.history_s) {}

void OffTickPerception::absorb(SensorReadings&& readings, const control::VehicleEstimate& estimate, double time_s) {
  if (!readings.odometry && !readings.color_image && !readings.depth_image) return;
  const bool frame = readings.color_image || readings.depth_image;
  pushPending(Slice{time_s, PerceptionInput::take(readings, estimate)});
  if (frame) {
    start(false);
    return;
  }
  // No frame yet (the camera is off): odometry older than the pose history
  // would be dropped by the perception before any frame could ask for it, so
  // it is dropped here, and no job (a thread wake-up) runs for odometry alone.
  while (pendingAt(0).time_s < time_s - history_s_) {
    pending_head_ = (pending_head_ + 1) % pending_.size();
    --pending_count_;
  }
}

void OffTickPerception::pushPending(Slice slice) {
  if (pending_count_ == pending_.size()) {
    std::vector<Slice> larger(std::max<std::size_t>(64, 2 * pending_.size()));
    for (std::size_t i = 0; i < pending_count_; ++i) larger[i] = std::move(pendingAt(i));
    pending_ = std::move(larger);
    pending_head_ = 0;
  }
  pending_[(pending_head_ + pending_count_) % pending_.size()] = std::move(slice);
  ++pending_count_;
}

void OffTickPerception::reset(double time_s) {
  if (pending_count_ == 0) pushPending(Slice{time_s, {}});  // nothing to absorb: the job only resets
  start(true);
  ++search_;
}

void OffTickPerception::start(bool reset_after) {
  auto slices = std::make_shared<std::vector<Slice>>();
  slices->reserve(pending_count_);
  for (std::size_t i = 0; i < pending_count_; ++i) slices->push_back(std::move(pendingAt(i)));
  pending_head_ = pending_count_ = 0;  // the storage stays for the next slices
  auto output = std::make_shared<Output>();
  const double stamp_s = slices->back().time_s;
  std::shared_ptr<BlobPerception> perception = perception_;
  InFlight started;
  started.output = output;
  started.search = search_;
  started.ticket = worker_.start(stamp_s, [perception, slices, output, stamp_s, reset_after] {
    for (Slice& slice : *slices) {
      for (PerceptionFrameReport& report : perception->absorb(std::move(slice.input))) {
        output->reports.push_back(std::move(report));
      }
    }
    // The detection carries the tick the frames came in, as when the pipeline ran in it.
    output->detection = perception->takeDetection(stamp_s);
    if (!output->reports.empty() && output->reports.back().detected) {
      output->detected_image = perception->lastColorImage();
    }
    if (reset_after) perception->reset();
    output->estimate = perception->estimate();
    output->counters = perception->counters();
  });
  in_flight_.push_back(std::move(started));
}

void OffTickPerception::deliver(double time_s) {
  if (idle()) return;
  reports_.clear();
  latest_image_.reset();
  // Jobs finish in the order they were started: the first one not ready holds the rest.
  while (!in_flight_.empty() && worker_.ready(in_flight_.front().ticket, time_s)) {
    InFlight done = std::move(in_flight_.front());
    in_flight_.pop_front();
    Output& output = *done.output;
    for (PerceptionFrameReport& report : output.reports) reports_.push_back(std::move(report));
    if (output.detected_image) {
      latest_image_ = std::move(output.detected_image);
    } else if (!output.reports.empty()) {
      latest_image_.reset();
    }
    if (output.detection && done.search == search_) detections_.push_back(std::move(*output.detection));
    estimate_ = output.estimate;
    counters_ = output.counters;
  }
}

std::vector<DetectionMessage> OffTickPerception::takeDetections() {
  std::vector<DetectionMessage> detections;
  detections.swap(detections_);
  return detections;
}

}  // namespace bondline::perception
