#pragma once
// A PNG of one value everywhere, of any channel count and bit depth: the
// detect commands' bad-input cases (wrong depth, wrong channels, wrong size).
#include <cstdint>

#include "bondline/image_io/png_file.hpp"

namespace bondline::testing {

inline image_io::PngImage uniformPng(int width, int height, int channels, int bit_depth, int value) {
  image_io::PngImage image;
  image.width = width;
  image.height = height;
  image.channels = channels;
  image.bit_depth = bit_depth;
  if (bit_depth == 8) {
    image.samples8.assign(image.sampleCount(), static_cast<std::uint8_t>(value));
  } else {
    image.samples16.assign(image.sampleCount(), static_cast<std::uint16_t>(value));
  }
  return image;
}

}  // namespace bondline::testing
