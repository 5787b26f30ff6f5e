#include "detection_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <utility>

#include "bondline/core/units.hpp"
#include "bondline/image_io/png_file.hpp"
#include "plot_writer.hpp"

namespace bondline::runner {
namespace {

double angleDegrees(const Vector3& a, const Vector3& b) {
  return radiansToDegrees(std::atan2(a.cross(b).norm(), a.dot(b)));
}

// The outward normal of the painted surface: the faces' normals weighted by
// the resin on each (one face in practice; a blob over an edge gets the mean).
std::optional<Vector3> paintNormal(const sim::PaintMap& paint) {
  Vector3 sum = Vector3::Zero();
  for (std::size_t face = 0; face < paint.faces().size(); ++face) {
    if (!paint.hasPaint(static_cast<int>(face))) continue;
    double mass = 0.0;
    paint.forEachCell(static_cast<int>(face),
                      [&mass](const sim::FacePoint&, const sim::PaintCell& cell) { mass += cell.mass_kg; });
    sum += mass * paint.faces()[face].normal;
  }
  if (!(sum.norm() > 0.0)) return std::nullopt;
  return sum.normalized();
}

void setPixel(ColorImage& image, int u, int v, const std::uint8_t (&rgb)[3]) {
  if (u < 0 || v < 0 || u >= image.width || v >= image.height) return;
  std::uint8_t* pixel = image.pixel(u, v);
  pixel[0] = rgb[0];
  pixel[1] = rgb[1];
  pixel[2] = rgb[2];
}

}  // namespace

void drawDetection(ColorImage& image, const perception::ImageBlob& blob) {
  static constexpr std::uint8_t kGreen[3] = {0, 255, 0};
  // The ring: every pixel whose centre lies within 1 px of the circle.
  const double radius = std::max(blob.radius_px, 2.0);
  const int first_u = static_cast<int>(std::floor(blob.u - radius - 2.0));
  const int last_u = static_cast<int>(std::ceil(blob.u + radius + 2.0));
  const int first_v = static_cast<int>(std::floor(blob.v - radius - 2.0));
  const int last_v = static_cast<int>(std::ceil(blob.v + radius + 2.0));
  for (int v = first_v; v <= last_v; ++v) {
    for (int u = first_u; u <= last_u; ++u) {
      const double distance = std::hypot(u - blob.u, v - blob.v);
      if (std::abs(distance - radius) <= 1.0) setPixel(image, u, v, kGreen);
    }
  }
  // The centre: a cross 13 px wide, 3 px thick.
  const int centre_u = static_cast<int>(std::lround(blob.u));
  const int centre_v = static_cast<int>(std::lround(blob.v));
  for (int d = -6; d <= 6; ++d) {
    for (int t = -1; t <= 1; ++t) {
      setPixel(image, centre_u + d, centre_v + t, kGreen);
      setPixel(image, centre_u + t, centre_v + d, kGreen);
    }
  }
}

DetectionStatistics::DetectionStatistics(std::string vehicle_id) : vehicle_id_(std::move(vehicle_id)) {}

void DetectionStatistics::observe(const std::vector<perception::PerceptionFrameReport>& reports,
                                  const ColorImage* latest_detected_image, const sim::PaintMap& paint) {
  for (std::size_t i = 0; i < reports.size(); ++i) {
    const perception::PerceptionFrameReport& report = reports[i];
    frames_.push_back(Frame{report.color_stamp_s, report.detected, report.estimate, paint.centroid()});
    if (report.total_ms > 0.0) {
      total_ms_ += report.total_ms;
      ++timed_frames_;
    }
    // Only the latest pair's image is still there to copy.
    if (!report.detected || !report.measured_blob || i + 1 != reports.size() || !latest_detected_image) continue;
    const ColorImage& image = *latest_detected_image;
    const double offset = std::hypot(report.measured_blob->u - 0.5 * image.width,
                                     report.measured_blob->v - 0.5 * image.height);
    // A locked frame beats any before the lock; then the blob nearest the centre.
    const bool locked = report.estimate.locked;
    const bool best_locked = best_image_ && frames_[best_frame_].estimate.locked;
    const bool better = !best_image_ || (locked && !best_locked) || (locked == best_locked && offset < best_offset_px_);
    if (!better) continue;
    best_image_ = image;
    best_blob_ = *report.measured_blob;
    best_offset_px_ = offset;
    best_frame_ = frames_.size() - 1;
  }
}

DetectionReport DetectionStatistics::finish(const sim::PaintMap& paint) const {
  DetectionReport report;
  report.vehicle_id = vehicle_id_;
  report.frames = static_cast<int>(frames_.size());
  report.detected_frames =
      static_cast<int>(std::count_if(frames_.begin(), frames_.end(), [](const Frame& frame) { return frame.detected; }));
  report.truth_m = paint.centroid();
  report.time_per_frame_ms = timed_frames_ > 0 ? total_ms_ / timed_frames_ : 0.0;
  for (const Frame& frame : frames_) {
    if (frame.estimate.valid) report.estimate_m = frame.estimate.position;
  }
  const auto first_locked =
      std::find_if(frames_.begin(), frames_.end(), [](const Frame& frame) { return frame.estimate.locked; });
  if (first_locked == frames_.end()) return report;
  report.locked = true;
  report.lock_time_s = first_locked->time_s;
  const std::optional<Vector3> normal = paintNormal(paint);
  double position_sum = 0.0;
  double normal_sum = 0.0;
  for (auto frame = first_locked; frame != frames_.end(); ++frame) {
    if (!frame->estimate.valid || !frame->truth || !normal) continue;
    position_sum += (frame->estimate.position - *frame->truth).squaredNorm();
    const double angle = angleDegrees(frame->estimate.normal, *normal);
    normal_sum += angle * angle;
    ++report.locked_frames;
  }
  if (report.locked_frames > 0) {
    report.rmse_m = std::sqrt(position_sum / report.locked_frames);
    report.normal_error_deg = std::sqrt(normal_sum / report.locked_frames);
  }
  return report;
}

std::vector<std::string> DetectionStatistics::writeFiles(const std::string& directory, const std::string& title,
                                                         bool plots) const {
  std::vector<std::string> written;
  const std::string csv_name = "detection_" + vehicle_id_ + ".csv";
  {
    std::ofstream csv(directory + "/" + csv_name);
    csv << "t,detected,valid,locked,position_std,est_x,est_y,est_z,truth_x,truth_y,truth_z,error_m\n";
    csv.precision(9);
    for (const Frame& frame : frames_) {
      const perception::PerceptionEstimate& estimate = frame.estimate;
      csv << frame.time_s << ',' << frame.detected << ',' << estimate.valid << ',' << estimate.locked << ','
          << estimate.position_std_m;
      for (int axis = 0; axis < 3; ++axis) {
        csv << ',';
        if (estimate.valid) csv << estimate.position[axis];
        else csv << "NaN";
      }
      for (int axis = 0; axis < 3; ++axis) {
        csv << ',';
        if (frame.truth) csv << (*frame.truth)[axis];
        else csv << "NaN";
      }
      csv << ',';
      if (estimate.valid && frame.truth) csv << (estimate.position - *frame.truth).norm();
      else csv << "NaN";
      csv << '\n';
    }
  }
  written.push_back(csv_name);
  if (best_image_) {
    ColorImage image = *best_image_;
    drawDetection(image, best_blob_);
    const std::string frame_name = "detection_frame_" + vehicle_id_ + ".png";
    if (image_io::writeColorPng(directory + "/" + frame_name, image).ok()) written.push_back(frame_name);
  }
  if (!plots) return written;
  const std::string script_name = "detection_" + vehicle_id_ + ".gp";
  const std::string image_name = "detection_" + vehicle_id_ + ".png";
  {
    std::ofstream script(directory + "/" + script_name);
    const std::string file = "'" + csv_name + "'";
    writeScriptPreamble(script, script_name, image_name, 1400, 1200);
    script << "set multiplot layout 4,1 title '" << title << ": blob estimate of " << vehicle_id_
           << " (world frame; dashed: paint centroid, blue: filtered estimate, dots: frames with a detection)'\n";
    script << "set xlabel 't (s)'\nset key top right\n";
    for (const char* axis : {"x", "y", "z"}) {
      script << "set ylabel '" << axis << " (m)'\nplot " << file << " using 't':'truth_" << axis
             << "' with lines dt 2 lw 2 lc rgb '#000000' title 'truth', " << file << " using 't':'est_" << axis
             << "' with lines lw 2 lc rgb '#0060ad' title 'estimate', " << file
             << " using 't':(column('detected') > 0 ? column('est_" << axis
             << "') : NaN) with points pt 7 ps 0.5 lc rgb '#0060ad' notitle\n";
    }
    script << "set ylabel 'error (mm)'\nplot " << file
           << " using 't':(1000 * column('error_m')) with lines lw 2 lc rgb '#dd181f' title '|estimate - truth|', " << file
           << " using 't':(column('locked') > 0 ? 1000 * column('error_m') : NaN) with points pt 7 ps 0.5 lc rgb "
              "'#009e73' title 'locked'\n";
    script << "unset multiplot\n";
  }
  drawScript(directory, script_name, image_name, written);
  return written;
}

}  // namespace bondline::runner
