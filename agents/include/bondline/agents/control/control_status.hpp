#pragma once
// What a controller can reject (core/result.hpp holds the shape). A rejected
// input leaves the controller's state untouched and the result carries its
// previous output, so the caller can keep flying on it.
#include "bondline/core/result.hpp"

namespace bondline::control {

enum class ControlCode { ok, non_finite_input, non_positive_dt };

const char* toString(ControlCode code);

}  // namespace bondline::control
