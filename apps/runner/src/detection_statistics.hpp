#pragma once
// Measures a vehicle's blob perception against the simulation's truth, frame
// by frame: the filtered world estimate against the mass-weighted centroid of
// the paint, the normal against the painted faces' normal. Keeps the best
// frame to save with the detection drawn on it. Independent of what the
// agent believes.
#include <optional>
#include <string>
#include <vector>

#include "bondline/agents/perception/blob_perception.hpp"
#include "bondline/runner/scenario_run.hpp"
#include "bondline/sim/paint_map.hpp"

namespace bondline::runner {

class DetectionStatistics {
 public:
  explicit DetectionStatistics(std::string vehicle_id);

  // The reports the agent's perception delivered at one update, with the
  // colour image of the latest pair when it measured the blob.
  void observe(const std::vector<perception::PerceptionFrameReport>& reports, const ColorImage* latest_detected_image,
               const sim::PaintMap& paint);
  DetectionReport finish(const sim::PaintMap& paint) const;

  // Files in `directory`: detection_<id>.csv always, detection_<id>.gp and
  // .png (gnuplot) when plots are on, detection_frame_<id>.png when a frame
  // was detected. Returns the names written.
  std::vector<std::string> writeFiles(const std::string& directory, const std::string& title, bool plots) const;

 private:
  struct Frame {
    double time_s;
    bool detected;
    perception::PerceptionEstimate estimate;
    std::optional<Vector3> truth;
  };

  std::string vehicle_id_;
  std::vector<Frame> frames_;
  double total_ms_ = 0.0;
  int timed_frames_ = 0;
  // The saved frame: the detected one whose blob lies nearest the image centre.
  std::optional<ColorImage> best_image_;
  perception::ImageBlob best_blob_;
  double best_offset_px_ = 0.0;
  std::size_t best_frame_ = 0;
};

// A circle (the blob's radius) and a cross at its centre, drawn into the image.
void drawDetection(ColorImage& image, const perception::ImageBlob& blob);

}  // namespace bondline::runner
