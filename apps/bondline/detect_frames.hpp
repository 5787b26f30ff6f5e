#pragma once
// The frames of `bondline detect --frames DIR` or `--frame-list FILE`: which
// colour/depth files form a pair, in which order, and whether every file of
// the recording is one the detector takes, checked from the PNG headers before
// the first frame is processed (so that bad input writes no line at all).
//
// A folder holds its pairs one of two ways (a RealSense recording exported
// frame by frame gives either, depending on the tool):
//   - subfolders color/ and depth/ with the same file names: color/000123.png
//     pairs with depth/000123.png; the frame's name is the file's stem;
//   - <stem>_color.png next to <stem>_depth.png; the frame's name is <stem>.
// The subfolders are used when the folder has both (and then it must hold no
// *_color.png or *_depth.png of its own); names are matched exactly (lower-case
// suffixes, ".png"). Other files are left alone; other PNG files are counted.
// Frames are sorted by name in natural order: runs of digits compare by their
// value (frame_2 before frame_10, 0099 before 100), other characters byte by
// byte; names equal that way fall back to byte order.
//
// A list file has one pair per line: the colour path, then the depth path,
// separated by spaces or tabs (a path with spaces in double quotes); relative
// paths are relative to the list file's folder; blank lines and lines starting
// with '#' are skipped. Frames keep the list's order; a frame's name is the
// colour file's stem without a "_color" suffix.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "bondline/core/result.hpp"

namespace bondline::apps {

enum class FrameInputCode { ok, bad_input };

struct FramePair {
  std::string name;
  std::string color_path;
  std::string depth_path;
};

struct FrameListing {
  std::vector<FramePair> pairs;
  std::size_t ignored_files = 0;  // folder form: PNG files that are not part of a pair's convention
  std::string first_ignored_file;
};

// True when `a` sorts before `b` in the natural order above.
bool naturalLess(std::string_view a, std::string_view b);

Result<FrameListing, FrameInputCode> listFrameFolder(const std::string& folder);
Result<FrameListing, FrameInputCode> readFrameList(const std::string& list_path);

struct FrameSize {
  int width = 0;
  int height = 0;
};

// Every pair's headers: files exist and are PNGs, colour 8-bit RGB(A), depth
// 16-bit single-channel, colour and depth of one size, and every frame of
// `expected` size (when given; else of the first frame's). Returns that size;
// on failure the message lists each problem on its own line (the first 20,
// then how many more), each naming the file and the reason.
Result<FrameSize, FrameInputCode> checkFrameHeaders(const std::vector<FramePair>& pairs, const FrameSize* expected);

}  // namespace bondline::apps
