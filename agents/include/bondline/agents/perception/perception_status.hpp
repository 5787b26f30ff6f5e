#pragma once
// What a perception stage can fail with (core/result.hpp holds the shape). A
// failure carries a message, like the planner's: a frame that cannot be used
// says why (which size, which value), and the stage's state is left as it was.
#include "bondline/core/result.hpp"

namespace bondline::perception {

enum class PerceptionCode {
  ok,
  invalid_input,        // sizes disagree, a non-finite number or stamp, bad intrinsics
  insufficient_depth,   // too few depth points inside the blob
  no_plane,             // RANSAC found no plane among the points
  out_of_order,         // a stamp not after the stream's previous one
};

}  // namespace bondline::perception
