#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "kousen/image/compare.h"
#include "kousen/image/image_io.h"
#include "kousen/scene/error.h"

namespace kousen {
namespace {

namespace fs = std::filesystem;

Image gradient() {
  Image img(7, 5);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) img.at(x, y) = {x / 6.0f, y / 4.0f, 3.5f * (x == y)};
  return img;
}

fs::path tempPath(const std::string& name) { return fs::temp_directory_path() / name; }

TEST(ImageIo, FloatFormatsRoundTripExactly) {
  for (const char* name : {"kousen-rt.pfm", "kousen-rt.exr"}) {
    const Image img = gradient();
    writeImage(img, tempPath(name));
    const Image back = readImage(tempPath(name));
    ASSERT_EQ(back.width, img.width);
    ASSERT_EQ(back.height, img.height);
    EXPECT_TRUE(back.pixels == img.pixels) << name;  // row 0 stays the top
  }
}

TEST(ImageCompare, RmseMaxAndCounts) {
  Image a(2, 2), b(2, 2);
  b.pixels[1] = {0.3f, 0, 0};  // one channel off by 0.3; the NaN pixel leaves 9 channels
  b.pixels[2] = {NAN, 0, 0};
  const ImageDifference d = compareImages(a, b);
  EXPECT_NEAR(d.rmse, std::sqrt(0.09 / 9), 1e-7);
  EXPECT_NEAR(d.maxAbs, 0.3, 1e-7);
  EXPECT_EQ(d.differingPixels, 1u);
  EXPECT_EQ(d.nonFinite, 1u);
  EXPECT_EQ(compareImages(a, a).rmse, 0);
  EXPECT_THROW(compareImages(a, Image(2, 3)), std::invalid_argument);
}

TEST(ImageIo, PngIsClampedSrgb) {
  const Image img = gradient();
  writeImage(img, tempPath("kousen-rt.png"));
  const Image back = readImage(tempPath("kousen-rt.png"));
  for (size_t i = 0; i < img.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const float want = std::min(img.pixels[i][c], 1.0f);
      EXPECT_NEAR(back.pixels[i][c], want, 0.01f);
    }
  EXPECT_EQ(encodeSrgb8(0.0f), 0);
  EXPECT_EQ(encodeSrgb8(1.0f), 255);
  EXPECT_EQ(encodeSrgb8(0.5f), 188);  // the sRGB curve, not a plain ×255
  EXPECT_EQ(encodeSrgb8(7.0f), 255);
  EXPECT_EQ(encodeSrgb8(std::nanf("")), 0);
}

TEST(ImageIo, DataEncodingIsLinear) {
  Image img(1, 1);
  img.at(0, 0) = {0.5f, 0.25f, 1};
  writeImage(img, tempPath("kousen-data.png"), Encoding::kData);
  const Image back = readImage(tempPath("kousen-data.png"));
  EXPECT_EQ(encodeSrgb8(back.at(0, 0).x), 128);  // stored byte was round(0.5 · 255)
}

TEST(ImageIo, UnknownExtensionIsAnInputError) {
  EXPECT_THROW(writeImage(gradient(), tempPath("kousen.bmp")), InputError);
}

TEST(ImageIo, FailedWriteLeavesTheOldFileAlone) {
  const fs::path path = tempPath("kousen-keep.png");
  writeImage(gradient(), path);
  const auto before = fs::file_size(path);
  EXPECT_THROW(writeImage(Image(0, 0), path), std::runtime_error);  // libpng refuses 0×0
  EXPECT_EQ(fs::file_size(path), before);
  for (const auto& entry : fs::directory_iterator(fs::temp_directory_path()))
    EXPECT_EQ(entry.path().filename().string().find(".kousen-keep.png.kousen-"), std::string::npos)
        << "temporary file left behind";
}

}  // namespace
}  // namespace kousen
