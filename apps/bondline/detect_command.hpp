#pragma once
// `bondline detect`: the blob detector end of issue 5 on RGB-D frames stored
// as PNG files: one frame (--color, --depth), or a recording (--frames DIR,
// --frame-list FILE; detect_frames.hpp, detect_sequence.hpp).
//
// colour: an 8-bit PNG (RGB, or RGBA: alpha ignored); depth: a 16-bit
// single-channel PNG of the same size, aligned to the colour image, depth =
// value x depth-scale metres along the optical axis, 0 = no data (RealSense:
// depth scale 0.001 by default). One frame prints one JSON object; a
// recording one JSON line per frame and a summary line. Exit 2 with the
// problem on stderr for bad input.
#include <string>

namespace bondline::apps {

// Numbers are kept as typed and checked here, so that a bad value is
// reported with its flag and exit status 2 like every other bad input.
struct DetectOptions {
  std::string color_path;
  std::string depth_path;
  std::string frames_folder;  // a recording: a folder of pairs
  std::string frame_list;     // a recording: a list file of pairs
  std::string intrinsics_path;
  std::string output_path;    // empty: stdout
  std::string read_ahead = "16";  // a recording: frames decoded before they are detected back to back
  std::string fx;
  std::string fy;
  std::string cx;
  std::string cy;
  std::string depth_scale = "0.001";
  std::string hsv_low;   // "h,s,v"; empty: the default paint colour's range
  std::string hsv_high;
};

// Shown under `bondline detect --help`.
extern const char* const kDetectHelpFooter;

// Returns 0 after printing the JSON (also when no blob is found), 2 for bad input.
int runDetectCommand(const DetectOptions& options);

}  // namespace bondline::apps
