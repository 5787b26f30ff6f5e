#pragma once
// The camera intrinsics of `bondline detect --intrinsics FILE`: a JSON object
// with exactly the keys fx, fy, cx, cy (pixels) and width, height (pixels of
// the images they describe), e.g.
//   {"width": 640, "height": 480, "fx": 615.0, "fy": 615.0, "cx": 320.0, "cy": 240.0}
// Every bad or missing key is reported, each with its reason, and nothing is
// read from a file with any problem.
#include <string>

#include "bondline/core/result.hpp"
#include "bondline/core/rgbd_image.hpp"

namespace bondline::apps {

enum class IntrinsicsFileCode { ok, cannot_read, invalid };

// On failure the issues name every field at fault ("fx": "must be > 0, got -1");
// the message is "<path>: <what was wrong>" on one line.
Result<CameraIntrinsics, IntrinsicsFileCode> readIntrinsicsFile(const std::string& path);

// The same validation on text already read (`source` names it in messages).
Result<CameraIntrinsics, IntrinsicsFileCode> parseIntrinsics(const std::string& text, const std::string& source);

}  // namespace bondline::apps
