#include <gtest/gtest.h>
#include <jpeglib.h>
#include <sys/stat.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "kousen/image/compare.h"
#include "kousen/image/image_io.h"
#include "kousen/util/atomic_file.h"
#include "kousen/util/error.h"
#include "test_util.h"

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

// The table encoder gives the transfer function's own code for every float tried: a dense grid
// of [0, 1] (every 256th float), a few ulps around each code's threshold, and out-of-range
// values (clamped; NaN as 0).
TEST(ImageIo, TableSrgbEncodingEqualsTheFunction) {
  const uint32_t one = std::bit_cast<uint32_t>(1.0f);
  for (uint32_t bits = 0; bits <= one; bits += 256) {
    const float v = std::bit_cast<float>(bits);
    ASSERT_EQ(encodeSrgb8Fast(v), encodeSrgb8(v)) << v;
  }
  for (uint32_t bits = 0; bits < one; bits += 997) {  // past each threshold by a few ulps
    const float v = std::bit_cast<float>(bits);
    if (encodeSrgb8(v) == encodeSrgb8(std::bit_cast<float>(bits + 997))) continue;
    for (uint32_t b = bits; b <= bits + 997; ++b)
      ASSERT_EQ(encodeSrgb8Fast(std::bit_cast<float>(b)), encodeSrgb8(std::bit_cast<float>(b)));
  }
  for (const float v : {-1.0f, -0.0f, 1.0f, 1.5f, 1e30f, std::nanf("")})
    EXPECT_EQ(encodeSrgb8Fast(v), encodeSrgb8(v)) << v;
}

TEST(ImageIo, DataEncodingIsLinear) {
  Image img(1, 1);
  img.at(0, 0) = {0.5f, 0.25f, 1};
  writeImage(img, tempPath("kousen-data.png"), Encoding::kData);
  const Image back = readImage(tempPath("kousen-data.png"));
  EXPECT_EQ(encodeSrgb8(back.at(0, 0).r), 128);  // stored byte was round(0.5 · 255)
}

// A 16 × 8 JPEG of two flat 8 × 8 blocks (red-ish left, blue-ish right), 4:4:4 at quality 100,
// written with libjpeg itself: flat blocks come back within a step or two of their values.
void writeTwoBlockJpeg(const fs::path& path, const uint8_t left[3], const uint8_t right[3]) {
  FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  jpeg_compress_struct cinfo;
  jpeg_error_mgr error;
  cinfo.err = jpeg_std_error(&error);
  jpeg_create_compress(&cinfo);
  jpeg_stdio_dest(&cinfo, f);
  cinfo.image_width = 16, cinfo.image_height = 8, cinfo.input_components = 3;
  cinfo.in_color_space = JCS_RGB;
  jpeg_set_defaults(&cinfo);
  jpeg_set_quality(&cinfo, 100, TRUE);
  for (int c = 0; c < 3; ++c)
    cinfo.comp_info[c].h_samp_factor = cinfo.comp_info[c].v_samp_factor = 1;
  jpeg_start_compress(&cinfo, TRUE);
  std::vector<uint8_t> row(16 * 3);
  for (int x = 0; x < 16; ++x)
    for (int c = 0; c < 3; ++c) row[3 * x + c] = x < 8 ? left[c] : right[c];
  while (cinfo.next_scanline < 8) {
    JSAMPROW rows[1] = {row.data()};
    jpeg_write_scanlines(&cinfo, rows, 1);
  }
  jpeg_finish_compress(&cinfo);
  jpeg_destroy_compress(&cinfo);
  std::fclose(f);
}

TEST(ImageIo, JpegIsDecodedFromSrgb) {
  const uint8_t left[3] = {200, 40, 10}, right[3] = {20, 90, 230};
  const fs::path path = tempPath("kousen-two-blocks.jpg");
  writeTwoBlockJpeg(path, left, right);
  const Image img = readImage(path);
  ASSERT_EQ(img.width, 16);
  ASSERT_EQ(img.height, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x)
      for (int c = 0; c < 3; ++c) {
        const uint8_t v = x < 8 ? left[c] : right[c];
        EXPECT_NEAR(img.at(x, y)[c], decodeSrgb8(v), decodeSrgb8(v + 2) - decodeSrgb8(v))
            << x << ", " << y << ", channel " << c;
      }
  // Cut short, or not a JPEG at all: an input error naming the file.
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  for (const std::string& broken :
       {bytes.substr(0, bytes.size() / 3), bytes.substr(0, bytes.size() - 20),
        std::string("not a jpeg")}) {
    const fs::path bad = tempPath("kousen-broken.jpeg");
    std::ofstream(bad, std::ios::binary) << broken;
    try {
      readImage(bad);
      ADD_FAILURE() << "a broken JPEG was read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("kousen-broken.jpeg"), std::string::npos) << e.what();
    }
  }
}

// TGA, raw and run-length encoded: 2 × 2 pixels, BGR, stored bottom row first.
TEST(ImageIo, TgaRawAndRunLengthDecodeTheSamePixels) {
  auto header = [](uint8_t type) {
    std::string h(18, '\0');
    h[2] = char(type), h[12] = 2, h[14] = 2, h[16] = 24;
    return h;
  };
  // Bottom row: red, green; top row: blue, blue.
  const std::string raw =
      header(2) + std::string("\x00\x00\xff\x00\xff\x00\xff\x00\x00\xff\x00\x00", 12);
  const std::string rle =
      header(10) + std::string("\x01\x00\x00\xff\x00\xff\x00\x81\xff\x00\x00", 11);
  for (const std::string& bytes : {raw, rle}) {
    const fs::path path = tempPath("kousen-image-test.tga");
    std::ofstream(path, std::ios::binary) << bytes;
    const Image img = readImage(path);
    ASSERT_EQ(img.width, 2);
    EXPECT_EQ(img.at(0, 1), Rgb(1, 0, 0));
    EXPECT_EQ(img.at(1, 1), Rgb(0, 1, 0));
    EXPECT_EQ(img.at(0, 0), Rgb(0, 0, 1));
    EXPECT_EQ(img.at(1, 0), Rgb(0, 0, 1));
    // Cut short: an input error, not a partly black image.
    std::ofstream(path, std::ios::binary) << bytes.substr(0, bytes.size() - 2);
    EXPECT_THROW(readImage(path), InputError);
  }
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

// Writing through a symbolic link replaces its target and keeps the link; writing to a path
// that is not a regular file (a pipe here, /dev/null in use) writes into it and leaves it what
// it was, where renaming a finished file over it would have put a file in its place.
TEST(AtomicFile, FollowsLinksAndWritesIntoDevicesAndPipes) {
  const fs::path dir = test::tempDir("atomic-file");
  const fs::path target = dir / "target.txt", link = dir / "link.txt", fifo = dir / "pipe";
  writeTextAtomically(target, "old");
  fs::remove(link);
  fs::create_symlink(target, link);
  writeTextAtomically(link, "new");
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link)));
  std::ifstream in(target);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "new");

  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] {
    std::ifstream pipe(fifo);
    received.assign(std::istreambuf_iterator<char>(pipe), {});
  });
  writeTextAtomically(fifo, "through the pipe");
  reader.join();
  EXPECT_EQ(received, "through the pipe");
  EXPECT_EQ(fs::status(fifo).type(), fs::file_type::fifo);
}

}  // namespace
}  // namespace kousen
