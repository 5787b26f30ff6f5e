#pragma once
// Parameters of the blob detection framework (paper section 6, Figure 6):
// synchroniser, colour segmentation and blob detection, 3-D blob (RANSAC
// plane), pose tracker and the world-frame Kalman filter. Each stage takes its
// own struct; defaults are the reference figures (docs/REFERENCE_PARAMETERS.md,
// "Blob detection") where the authors give one, tightened where theirs are
// too loose for centimetre work. Units are in the names or the comments.
#include <string_view>

namespace bondline {

class ParameterReader;

// OpenCV's 8-bit HSV convention: hue 0-180 (degrees / 2), saturation and
// value 0-255.
struct HsvColor {
  double hue = 0.0;
  double saturation = 0.0;
  double value = 0.0;
};

// `contours` (default): external contours of the colour mask and their
// moments, which give the blob's true area and its ellipse. Measured against
// OpenCV's SimpleBlobDetector: the same accuracy, 40 % cheaper, and it keeps a
// blob with a highlight at its centre, which SimpleBlobDetector drops
// (docs/BENCHMARKS.md, Perception).
enum class BlobDetectionMethod { contours, simple_blob_detector };

struct BlobDetectorParameters {
  // Safety orange, sRGB (255, 103, 0), is hue 12, saturation 255, value 255.
  // The range keeps it from bright (value saturated, hue drifting to yellow)
  // to dim light (value 50 is a fifth of full illumination); concrete and
  // steel grey have saturation well below 150.
  HsvColor hsv_low{5.0, 150.0, 50.0};
  HsvColor hsv_high{22.0, 255.0, 255.0};  // hue_low > hue_high: the range wraps through 180/0 (red)
  double min_area_px = 80.0;        // px^2: a 0.125 m blob at 10 m still has ~190
  double max_area_px = 200000.0;    // px^2
  double min_inertia_ratio = 0.15;  // minor/major second moment: a disc seen 67 deg off-axis
  int max_blobs = 4;                // largest kept; each costs a plane fit
  BlobDetectionMethod method = BlobDetectionMethod::contours;
};

struct BlobPlaneParameters {
  // RANSAC distance threshold. The reference's 0.1 m accepts every point of a
  // 0.125 m blob for planes tilted by up to ~40 deg, so any hypothesis wins;
  // 1 cm separates surfaces 5 deg apart at the blob's scale and holds two
  // thirds of the points at 1 m (depth noise ~1 cm there). Farther, where the
  // noise outgrows it, it only picks the hypothesis: the refit then takes
  // every point within 3.5 robust sigmas of it (blob_3d.hpp).
  double ransac_threshold_m = 0.01;
  int ransac_iterations = 100;     // the reference's
  // RANSAC runs on an even subsample of at most this many. PCL's inlier
  // count costs 15-25 ns a point here, so 100 hypotheses over 128 points take
  // ~0.2 ms; accuracy was the same from 64 to 1000 points (the refit sets it).
  int ransac_max_points = 128;
  int fit_max_points = 20000;      // the least-squares refit runs on at most this many (pixel stride)
  // The plane is fitted to the blob's ellipse scaled by this: the paint lies
  // on the surface around it, and the normal's error falls with the square
  // of the region's radius. 1 = the blob only.
  double region_scale = 1.5;
  int min_points = 30;             // fewer points with depth: no 3-D blob
};

struct PoseTrackerParameters {
  double gate_m = 0.3;             // a detection farther than this from a track starts a new one
  int max_unseen_frames = 50;      // the reference's: a track is dropped after this many frames unseen
};

struct BlobKalmanParameters {
  double rate_hz = 50.0;           // prediction step 1/rate (eq. 23)
  // m/s^(3/2): root of the white-acceleration spectral density, per axis. The
  // blob does not move in the world; the velocity state only absorbs odometry
  // drift, so the process noise is small: with 1 cm measurements at 30 Hz the
  // estimate's standard deviation is ~5 mm, and ~14 mm after 10 frames lost.
  double acceleration_noise = 0.05;
  double measurement_noise_m = 0.01;  // std of one world-frame position (eq. 24): detection, odometry, calibration
  double initial_velocity_std = 0.5;  // m/s at initialisation
  double reset_silence_s = 2.0;    // the reference's: no measurement for this long resets the filter
};

struct SynchronizerParameters {
  double max_interval_s = 0.015;   // colour and depth further apart are never paired
  int queue_size = 5;              // per stream; the oldest is dropped when full
  // Lower bound on the time between two frames of one stream (ROS's inter-
  // message lower bound). 0 = unknown: a pair waits for the next frame of the
  // earlier stream to be sure; > 0 lets it go out at once when no later frame
  // can match better.
  double min_frame_period_s = 0.0;
};

// When the on-board perception (BlobPerception) calls its world estimate
// converged enough to act on: this many frames in a row measured the tracked
// blob and the filter's position standard deviation is at most the bound. With
// the default Kalman noise the deviation settles near 4 mm after ~10 frames at
// 30 Hz; a dropout of a few frames raises it above 6 mm and the lock is lost
// until the blob is measured again.
struct BlobLockParameters {
  int min_consecutive_detections = 10;
  double max_position_std_m = 0.006;
};

// Frames are stamped at exposure; the vehicle's pose at that instant is
// interpolated in the odometry received over the last `history_s`. A frame
// further than `max_extrapolation_s` outside that history has no pose and is
// skipped (counted): a pose from another instant would move the blob by the
// vehicle's motion in between.
struct FramePoseParameters {
  double history_s = 1.0;
  double max_extrapolation_s = 0.02;
};

struct PerceptionParameters {
  // The perception runs off the control tick (off_tick_perception.hpp). In
  // simulation its results are used this long after the frames came in: one
  // frame period at 30 Hz, several times what a pair costs on a desktop core
  // (2-4 ms), about what it costs on a vehicle's companion computer.
  double processing_latency_s = 0.03;
  BlobDetectorParameters detector;
  BlobPlaneParameters plane;
  PoseTrackerParameters tracker;
  BlobKalmanParameters kalman;
  SynchronizerParameters synchronizer;
  BlobLockParameters lock;
  FramePoseParameters frame_pose;
};

// Reads a `perception` mapping with the sections detector, plane, tracker,
// kalman, synchronizer, lock and frame_pose (all optional). Problems go to the reader's error list.
PerceptionParameters readPerceptionParameters(ParameterReader& reader);

// Parses YAML text holding such a mapping at the top level; throws
// ConfigError listing every problem.
PerceptionParameters loadPerceptionParametersText(std::string_view yaml_text, std::string_view source_name);

const char* toString(BlobDetectionMethod method);

}  // namespace bondline
