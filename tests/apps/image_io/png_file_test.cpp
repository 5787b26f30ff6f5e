// PNG read/write on libpng: exact round trips of every supported layout,
// files made by another encoder, and every error naming the file and problem.
#include "bondline/image_io/png_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <vector>

#include "bondline/core/random.hpp"
#include "support/scratch_directory.hpp"

namespace bondline::image_io {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

// Encoded by hand (zlib + CRC32, no libpng): a 3x2 palette image (red, green,
// blue / white, blue, green) and a 2x1 16-bit grey image (0x0102, 0xfffe).
const std::vector<std::uint8_t> kPalettePng = {
    0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44, 0x52, 0x00, 0x00, 0x00,
    0x03, 0x00, 0x00, 0x00, 0x02, 0x08, 0x03, 0x00, 0x00, 0x00, 0xaa, 0xaa, 0x96, 0x28, 0x00, 0x00, 0x00, 0x0c, 0x50,
    0x4c, 0x54, 0x45, 0xff, 0x00, 0x00, 0x00, 0xff, 0x00, 0x00, 0x00, 0xff, 0xff, 0xff, 0xff, 0xfb, 0x00, 0x60, 0xf6,
    0x00, 0x00, 0x00, 0x10, 0x49, 0x44, 0x41, 0x54, 0x78, 0x9c, 0x63, 0x60, 0x60, 0x64, 0x62, 0x60, 0x66, 0x62, 0x04,
    0x00, 0x00, 0x26, 0x00, 0x0a, 0x1b, 0x1c, 0x09, 0x79, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42,
    0x60, 0x82};
const std::vector<std::uint8_t> kGrey16Png = {
    0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44, 0x52, 0x00, 0x00,
    0x00, 0x02, 0x00, 0x00, 0x00, 0x01, 0x10, 0x00, 0x00, 0x00, 0x00, 0x81, 0xd9, 0xfc, 0x15, 0x00, 0x00, 0x00,
    0x0d, 0x49, 0x44, 0x41, 0x54, 0x78, 0x9c, 0x63, 0x60, 0x64, 0xfa, 0xff, 0x0f, 0x00, 0x03, 0x0b, 0x02, 0x01,
    0x84, 0x91, 0xe8, 0x13, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};

class PngFileTest : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const { return (directory_ / name).string(); }
  void writeBytes(const std::string& name, const std::vector<std::uint8_t>& bytes) const {
    std::ofstream file(path(name), std::ios::binary);
    file.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }

  // Random samples of the layout, seeded.
  static PngImage randomImage(int width, int height, int channels, int bit_depth, std::uint64_t seed) {
    RandomStream random(seed, "png");
    PngImage image;
    image.width = width;
    image.height = height;
    image.channels = channels;
    image.bit_depth = bit_depth;
    for (std::size_t i = 0; i < image.sampleCount(); ++i) {
      const double u = random.uniform(0.0, 1.0);
      if (bit_depth == 8) {
        image.samples8.push_back(static_cast<std::uint8_t>(u * 255.999));
      } else {
        image.samples16.push_back(static_cast<std::uint16_t>(u * 65535.999));
      }
    }
    return image;
  }

  const testing::ScratchDirectory directory_;
};

TEST_F(PngFileTest, GivenEveryLayoutThenAWriteAndReadRoundTripIsExact) {
  std::uint64_t seed = 1;
  for (const int bit_depth : {8, 16}) {
    for (const int channels : {1, 2, 3, 4}) {
      const PngImage written = randomImage(37, 23, channels, bit_depth, seed++);
      const std::string file = path("image.png");
      const Status<ImageIoCode> write = writePng(file, written);
      ASSERT_TRUE(write.ok()) << write.message();
      const Result<PngImage, ImageIoCode> read = readPng(file);
      ASSERT_TRUE(read.ok()) << read.message();
      EXPECT_EQ(read.value().width, 37);
      EXPECT_EQ(read.value().height, 23);
      EXPECT_EQ(read.value().channels, channels);
      EXPECT_EQ(read.value().bit_depth, bit_depth);
      EXPECT_EQ(read.value().samples8, written.samples8) << channels << " channels, " << bit_depth << " bit";
      EXPECT_EQ(read.value().samples16, written.samples16) << channels << " channels, " << bit_depth << " bit";
    }
  }
}

TEST_F(PngFileTest, GivenFilesOfAnotherEncoderThenPaletteExpandsAndSixteenBitsAreInHostOrder) {
  writeBytes("palette.png", kPalettePng);
  const Result<ColorImage, ImageIoCode> color = readColorPng(path("palette.png"));
  ASSERT_TRUE(color.ok()) << color.message();
  EXPECT_EQ(color.value().width, 3);
  EXPECT_EQ(color.value().height, 2);
  const std::vector<std::uint8_t> expected = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255, 0, 0, 255, 0, 255, 0};
  EXPECT_EQ(color.value().rgb, expected);
  writeBytes("grey16.png", kGrey16Png);
  const Result<PngImage, ImageIoCode> grey = readPng(path("grey16.png"));
  ASSERT_TRUE(grey.ok()) << grey.message();
  EXPECT_EQ(grey.value().bit_depth, 16);
  EXPECT_EQ(grey.value().samples16, (std::vector<std::uint16_t>{0x0102, 0xfffe}));
}

// What a recording's check reads before any frame is decoded, and a reader
// that keeps its buffers from one file to the next.
TEST_F(PngFileTest, GivenAFileThenItsHeaderAloneGivesWhatReadingWouldAndBuffersAreReused) {
  writeBytes("palette.png", kPalettePng);
  const Result<PngInfo, ImageIoCode> palette = readPngInfo(path("palette.png"));
  ASSERT_TRUE(palette.ok()) << palette.message();
  EXPECT_EQ(palette.value().width, 3);
  EXPECT_EQ(palette.value().height, 2);
  EXPECT_EQ(palette.value().channels, 3) << "palette expanded to RGB, as readPng gives it";
  EXPECT_EQ(palette.value().bit_depth, 8);
  EXPECT_TRUE(checkColorFormat(path("palette.png"), palette.value()).ok());
  const Status<ImageIoCode> not_depth = checkDepthFormat(path("palette.png"), palette.value());
  EXPECT_EQ(not_depth.code(), ImageIoCode::unsupported_format);
  EXPECT_EQ(not_depth.message(), path("palette.png") + ": 3 channels; expected 1");
  writeBytes("grey16.png", kGrey16Png);
  const Result<PngInfo, ImageIoCode> grey = readPngInfo(path("grey16.png"));
  ASSERT_TRUE(grey.ok());
  EXPECT_TRUE(checkDepthFormat(path("grey16.png"), grey.value()).ok());
  EXPECT_EQ(checkColorFormat(path("grey16.png"), grey.value()).message(),
            path("grey16.png") + ": 16-bit colour; expected 8-bit");
  EXPECT_EQ(readPngInfo(path("missing.png")).code(), ImageIoCode::cannot_open);

  // Reading into one PngImage: the second, smaller file leaves nothing of the first.
  const PngImage big = randomImage(40, 30, 3, 8, 5);
  ASSERT_TRUE(writePng(path("big.png"), big).ok());
  PngImage reused;
  ASSERT_TRUE(readPng(path("big.png"), reused).ok());
  EXPECT_EQ(reused.samples8, big.samples8);
  const std::uint8_t* const buffer = reused.samples8.data();
  const PngImage small = randomImage(10, 5, 3, 8, 6);
  ASSERT_TRUE(writePng(path("small.png"), small).ok());
  ASSERT_TRUE(readPng(path("small.png"), reused).ok());
  EXPECT_EQ(reused.width, 10);
  EXPECT_EQ(reused.samples8, small.samples8);
  EXPECT_EQ(reused.samples8.data(), buffer) << "the buffer was kept";
  ASSERT_TRUE(readPng(path("grey16.png"), reused).ok());
  EXPECT_TRUE(reused.samples8.empty());
  EXPECT_EQ(reused.samples16, (std::vector<std::uint16_t>{0x0102, 0xfffe}));
}

TEST_F(PngFileTest, GivenADepthImageThenMillimetresRoundTripAndNoDataStaysZero) {
  DepthImage depth;
  depth.width = 4;
  depth.height = 1;
  depth.depth_m = {1.2344F, 0.0F, std::numeric_limits<float>::quiet_NaN(), 70.0F};
  ASSERT_TRUE(writeDepthPng(path("d.png"), depth, 0.001).ok());
  const Result<PngImage, ImageIoCode> raw = readPng(path("d.png"));
  ASSERT_TRUE(raw.ok());
  EXPECT_EQ(raw.value().samples16, (std::vector<std::uint16_t>{1234, 0, 0, 65535})) << "rounded, no data, clamped";
  const Result<DepthImage, ImageIoCode> read = readDepthPng(path("d.png"), 0.001);
  ASSERT_TRUE(read.ok()) << read.message();
  EXPECT_FLOAT_EQ(read.value().depth_m[0], 1.234F);
  EXPECT_EQ(read.value().depth_m[1], 0.0F);
  EXPECT_EQ(read.value().depth_m[2], 0.0F);
}

TEST_F(PngFileTest, GivenAColourImageThenRgbRoundTripsAndAlphaIsDropped) {
  const PngImage rgba = randomImage(5, 4, 4, 8, 9);
  ASSERT_TRUE(writePng(path("rgba.png"), rgba).ok());
  const Result<ColorImage, ImageIoCode> color = readColorPng(path("rgba.png"));
  ASSERT_TRUE(color.ok()) << color.message();
  for (std::size_t pixel = 0; pixel < 20; ++pixel) {
    for (std::size_t channel = 0; channel < 3; ++channel) {
      ASSERT_EQ(color.value().rgb[3 * pixel + channel], rgba.samples8[4 * pixel + channel]);
    }
  }
  ASSERT_TRUE(writeColorPng(path("rgb.png"), color.value()).ok());
  const Result<ColorImage, ImageIoCode> again = readColorPng(path("rgb.png"));
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again.value().rgb, color.value().rgb);
}

TEST_F(PngFileTest, GivenUnreadableFilesThenTheErrorNamesTheFileAndTheProblem) {
  const Result<PngImage, ImageIoCode> missing = readPng(path("missing.png"));
  EXPECT_EQ(missing.code(), ImageIoCode::cannot_open);
  EXPECT_THAT(missing.message(), StartsWith(path("missing.png") + ": cannot open the file"));
  writeBytes("text.png", {'h', 'e', 'l', 'l', 'o'});
  const Result<PngImage, ImageIoCode> text = readPng(path("text.png"));
  EXPECT_EQ(text.code(), ImageIoCode::not_png);
  EXPECT_EQ(text.message(), path("text.png") + ": not a PNG file");
  // A good file cut short in its image data.
  std::vector<std::uint8_t> truncated(kPalettePng.begin(), kPalettePng.begin() + 70);
  writeBytes("cut.png", truncated);
  const Result<PngImage, ImageIoCode> cut = readPng(path("cut.png"));
  EXPECT_EQ(cut.code(), ImageIoCode::corrupt);
  EXPECT_THAT(cut.message(), StartsWith(path("cut.png") + ": corrupt PNG ("));
  // A flipped byte in the header: the CRC check fails.
  std::vector<std::uint8_t> flipped = kPalettePng;
  flipped[20] ^= 0x01;
  writeBytes("crc.png", flipped);
  EXPECT_EQ(readPng(path("crc.png")).code(), ImageIoCode::corrupt);
}

TEST_F(PngFileTest, GivenTheWrongLayoutThenColourAndDepthSayWhatWasExpected) {
  ASSERT_TRUE(writePng(path("grey8.png"), randomImage(4, 4, 1, 8, 2)).ok());
  ASSERT_TRUE(writePng(path("rgb16.png"), randomImage(4, 4, 3, 16, 3)).ok());
  const Result<ColorImage, ImageIoCode> grey_colour = readColorPng(path("grey8.png"));
  EXPECT_EQ(grey_colour.code(), ImageIoCode::unsupported_format);
  EXPECT_EQ(grey_colour.message(), path("grey8.png") + ": 1 channel(s); expected 3 (colour) or 4 (colour with alpha)");
  EXPECT_EQ(readColorPng(path("rgb16.png")).message(), path("rgb16.png") + ": 16-bit colour; expected 8-bit");
  EXPECT_EQ(readDepthPng(path("rgb16.png"), 0.001).message(), path("rgb16.png") + ": 3 channels; expected 1");
  EXPECT_EQ(readDepthPng(path("grey8.png"), 0.001).message(),
            path("grey8.png") + ": 8-bit depth; expected 16-bit unsigned");
}

TEST_F(PngFileTest, GivenAnInconsistentImageOrAnUnwritablePathThenNothingIsWritten) {
  PngImage image = randomImage(4, 4, 3, 8, 4);
  image.samples8.pop_back();
  const Status<ImageIoCode> short_buffer = writePng(path("short.png"), image);
  EXPECT_EQ(short_buffer.code(), ImageIoCode::invalid_image);
  EXPECT_THAT(short_buffer.message(), HasSubstr("47 samples for 48"));
  EXPECT_FALSE(std::filesystem::exists(path("short.png")));
  image = randomImage(4, 4, 5, 8, 5);
  EXPECT_EQ(writePng(path("five.png"), image).code(), ImageIoCode::invalid_image);
  image = randomImage(4, 4, 1, 8, 6);
  image.bit_depth = 12;
  EXPECT_THAT(writePng(path("twelve.png"), image).message(), HasSubstr("12-bit samples; expected 8 or 16"));
  const Status<ImageIoCode> nowhere = writePng(path("no/such/folder/x.png"), randomImage(2, 2, 1, 8, 7));
  EXPECT_EQ(nowhere.code(), ImageIoCode::cannot_write);
  EXPECT_THAT(nowhere.message(), HasSubstr("x.png: cannot create the file"));
  DepthImage depth;
  depth.width = 2;
  depth.height = 2;
  depth.depth_m = {1.0F};
  EXPECT_EQ(writeDepthPng(path("depth.png"), depth, 0.001).code(), ImageIoCode::invalid_image);
  EXPECT_EQ(writeDepthPng(path("depth.png"), DepthImage{}, 0.0).code(), ImageIoCode::invalid_image);
}

}  // namespace
}  // namespace bondline::image_io
