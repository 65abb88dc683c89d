// Environment light: the Radiance HDR reader, the map's sampling density, and the path tracer
// lit by it against the analytic value.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "kousen/image/image_io.h"
#include "kousen/light/environment.h"
#include "kousen/render/path.h"
#include "kousen/util/error.h"
#include "test_util.h"

namespace kousen {
namespace {

namespace fs = std::filesystem;

// An RGBE pixel: mantissas r, g, b and the shared exponent e (value m · 2^(e − 136)).
std::string rgbe(int r, int g, int b, int e) { return {char(r), char(g), char(b), char(e)}; }

fs::path writeHdr(const std::string& name, int w, int h, const std::string& pixels) {
  return test::writeTemp("environment-tests", name,
                         "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y " + std::to_string(h) + " +X " +
                             std::to_string(w) + "\n" + pixels);
}

TEST(HdrReader, FlatAndRunLengthScanlines) {
  // Flat: two pixels (1, 0.5, 0.25) and black.
  const Image flat =
      readImage(writeHdr("flat.hdr", 2, 1, rgbe(128, 64, 32, 129) + rgbe(0, 0, 0, 0)));
  EXPECT_EQ(flat.at(0, 0), Rgb(1, 0.5f, 0.25f));
  EXPECT_EQ(flat.at(1, 0), Rgb(0.0f));
  // Run-length encoded: a row of 8, each channel as a run (count + 128) or literals.
  std::string row = "\x02\x02" + std::string(1, '\0') + "\x08";
  row += {char(0x88), char(64)};                                  // red: a run of 8 × 64
  row += std::string("\x08\x00\x10\x20\x30\x40\x50\x60\x70", 9);  // green: 8 literals
  row += {char(0x88), char(0)};                                   // blue: 0
  row += {char(0x88), char(136)};                                 // the exponent: 2^0
  const Image rle = readImage(writeHdr("rle.hdr", 8, 1, row));
  EXPECT_EQ(rle.at(0, 0), Rgb(64, 0, 0));
  EXPECT_EQ(rle.at(3, 0), Rgb(64, 48, 0));
  // Lies and truncation are refused.
  EXPECT_THROW(readImage(writeHdr("short.hdr", 2, 2, rgbe(1, 1, 1, 128))), InputError);
  EXPECT_THROW(readImage(writeHdr("huge.hdr", 30000, 30000, rgbe(1, 1, 1, 128))), InputError);
  std::string bad = row;
  bad[4] = char(0x80 + 9);  // a run longer than the row
  EXPECT_THROW(readImage(writeHdr("run.hdr", 8, 1, bad)), InputError);
  EXPECT_THROW(readImage(test::writeTemp("environment-tests", "x.hdr", "not an hdr")), InputError);
}

TEST(HdrReader, ReadsTheSharedEnvironmentMaps) {
  const fs::path file = fs::path(KOUSEN_SHARED_DIR) / "data/env/venice_sunset_1k.hdr";
  if (!fs::exists(file)) GTEST_SKIP() << "needs ../shared/data";
  const Image img = readImage(file);
  EXPECT_EQ(img.width, 1024);
  EXPECT_EQ(img.height, 512);
  // Decoded independently from the file's bytes: row 1, column 5.
  EXPECT_EQ(img.at(5, 1), Rgb(0.234375f, 0.3984375f, 0.73828125f));
}

// A map with a bright patch: its density integrates to 1 over the sphere and is the one
// sample() reports.
TEST(EnvironmentMap, SamplingDensityIsNormalizedAndConsistent) {
  Image img(32, 16);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 32; ++x) img.at(x, y) = Rgb{0.1f + (x == 20 && y == 5 ? 50.0f : 0.0f)};
  const EnvironmentMap env(img, 2);
  // ∫ pdf dω on a grid eight times finer than the texels (midpoints; dω = sin θ dθ dφ).
  const double pi = std::numbers::pi;
  const int nt = 128, np = 256;
  double integral = 0;
  for (int i = 0; i < nt; ++i)
    for (int j = 0; j < np; ++j) {
      const double theta = pi * (i + 0.5) / nt, phi = 2 * pi * (j + 0.5) / np - pi;
      const Vec3 d{float(std::sin(theta) * std::sin(phi)), float(std::cos(theta)),
                   float(-std::sin(theta) * std::cos(phi))};
      integral += env.pdf(d) * std::sin(theta) * (pi / nt) * (2 * pi / np);
    }
  EXPECT_NEAR(integral, 1, 1e-3);
  for (uint32_t i = 0; i < 1000; ++i) {
    Sampler s(1, i);
    const EnvironmentMap::Sample es = env.sample(s.get2D());
    ASSERT_NEAR(length(es.wi), 1, 1e-5f);
    EXPECT_NEAR(es.pdf, env.pdf(es.wi), 1e-3f * es.pdf);
    EXPECT_EQ(es.radiance, env.radiance(es.wi));
  }
  EXPECT_EQ(env.radiance({0, 1, 0}), Rgb(0.2f));  // scaled by 2
}

// A direction's texel, found by its row's and column's boundaries, is the one atan2 and acos
// (in double) put it in, but within a hair of a boundary: every texel of the map has its own
// radiance here, and a million random directions (some exactly at the poles and along the
// image's seam) look theirs up.
TEST(EnvironmentMap, DirectionsFindTheTexelAtan2AndAcosGive) {
  for (const auto& [w, h] :
       {std::pair{16, 8}, std::pair{512, 256}, std::pair{3, 1}, std::pair{1, 1}}) {
    Image img(w, h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) img.at(x, y) = Rgb{float(x), float(y), 1};
    const EnvironmentMap env(img, 1);
    const double pi = std::numbers::pi;
    std::mt19937 rng(w * 31 + h);
    std::normal_distribution<float> g;
    int checked = 0;
    for (int i = 0; i < 1000000 / (w > 100 ? 1 : 10); ++i) {
      Vec3 d{g(rng), g(rng), g(rng)};
      if (i % 100 == 0) d = {0, i % 200 ? 1.0f : -1.0f, 0};  // the poles
      if (i % 100 == 1) d.x = 0;                             // the seam and the centre column
      const double len = std::sqrt(double(d.x) * d.x + double(d.y) * d.y + double(d.z) * d.z);
      const double theta = std::acos(std::clamp(d.y / len, -1.0, 1.0));
      const double phi = std::atan2(double(d.x), -double(d.z));
      const double fy = theta / pi * h, fx = (phi + pi) / (2 * pi) * w;
      const Rgb c = env.radiance(d);
      // Within 1e-5 of a row's or a column's boundary either side will do; at a pole any column.
      const bool nearRow = std::abs(fy - std::round(fy)) < 1e-5 * h;
      const bool nearColumn = std::abs(fx - std::round(fx)) < 1e-5 * w || std::sin(theta) < 1e-6;
      if (!nearRow) {
        ASSERT_EQ(c.g, float(std::min(h - 1, int(fy)))) << d.x << " " << d.y << " " << d.z;
      }
      if (!nearColumn) {
        ASSERT_EQ(c.r, float(std::min(w - 1, int(fx)) % w)) << d.x << " " << d.y << " " << d.z;
      }
      ++checked;
    }
    EXPECT_GT(checked, 50000);
  }
}

// Texels are drawn in proportion to luminance × sin θ at their centre: a χ² test of the texels
// that samples land in (found from the direction here, by atan2 and acos) against those
// probabilities, computed here from the image.
TEST(EnvironmentMap, SamplesFallInTexelsByTheirProbability) {
  const int w = 16, h = 8;
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      img.at(x, y) = Rgb{0.2f + 0.1f * float(x) + (x == 11 && y == 2 ? 20.0f : 0.0f), 0.5f, 0.1f};
  const EnvironmentMap env(img, 1);
  const double pi = std::numbers::pi;
  std::vector<double> expected(size_t(w) * h);
  double total = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      total += expected[size_t(y) * w + x] =
          double(luminance(img.at(x, y))) * std::sin(pi * (y + 0.5) / h);
  const int n = 1 << 17;
  std::vector<int> counts(expected.size());
  for (int i = 0; i < n; ++i) {
    Sampler s(3, uint32_t(i));
    const Vec3 d = env.sample(s.get2D()).wi;
    const double theta = std::acos(std::clamp(double(d.y), -1.0, 1.0));
    const double phi = std::atan2(double(d.x), -double(d.z)) + pi;
    const int y = std::min(h - 1, int(theta / pi * h)),
              x = std::min(w - 1, int(phi / (2 * pi) * w));
    ++counts[size_t(y) * w + x];
  }
  double x2 = 0;
  for (size_t i = 0; i < counts.size(); ++i) {
    const double e = expected[i] / total * n;
    x2 += (counts[i] - e) * (counts[i] - e) / e;
  }
  EXPECT_LT(x2, 195);  // 127 degrees of freedom: exceeded with probability 1e-4 by chance
}

// A Lambertian plane of albedo a under a uniform sky of radiance L: irradiance π·L, radiance
// a·L. With a bright patch in the sky, light sampling alone, BSDF sampling alone and MIS agree.
TEST(EnvironmentMap, LambertianPlaneUnderTheSky) {
  auto plane = [](const std::string& sky) {
    return test::sceneFromJson(R"({
      "camera": {"eye": [0, 1, 0], "view": [0, -1, 0], "up": [0, 0, 1], "fov": 0.5},
      "image": {"width": 8, "height": 8, "spp": 512},
      "render": {"integrator": "path", "max_depth": 1},
      "environment": {"file": ")" +
                               sky + R"(", "scale": 1.5},
      "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": {"diffuse": 0.5}}]})");
  };
  auto mean = [](const Image& img) {
    double s = 0;
    for (const Rgb& p : img.pixels) s += p.r;
    return s / double(img.pixels.size());
  };
  Image uniform(16, 8);
  for (Rgb& p : uniform.pixels) p = Rgb{2.0f};
  const fs::path flat = fs::temp_directory_path() / "kousen-sky-uniform.pfm";
  writeImage(uniform, flat);
  using S = PathIntegrator::Strategy;
  const Scene a = plane(flat.string());
  for (S s : {S::kMis, S::kLightOnly, S::kBsdfOnly})
    EXPECT_NEAR(mean(test::renderWith(a, PathIntegrator(a, s)).image), 0.5 * 2 * 1.5, 0.02)
        << int(s);

  Image patchy = uniform;
  patchy.at(5, 1) = Rgb{400.0f};  // a small sun high in the sky
  const fs::path sun = fs::temp_directory_path() / "kousen-sky-sun.pfm";
  writeImage(patchy, sun);
  const Scene b = plane(sun.string());
  const double mis = mean(test::renderWith(b, PathIntegrator(b, S::kMis)).image);
  EXPECT_GT(mis, 1.6);  // brighter than the uniform sky
  EXPECT_NEAR(mean(test::renderWith(b, PathIntegrator(b, S::kLightOnly)).image), mis, 0.03 * mis);
  EXPECT_NEAR(mean(test::renderWith(b, PathIntegrator(b, S::kBsdfOnly)).image), mis, 0.1 * mis);
}

}  // namespace
}  // namespace kousen

namespace kousen {
namespace {

// pbrt-v4's equal-area square maps: the inner diamond of the square is the light space's +z
// hemisphere. White inside, black outside, resampled to equirectangular: white exactly where
// the direction (brought to light space) has z > 0.
TEST(EqualAreaMap, HemispheresLandWhereTheTransformPutsThem) {
  Image square(64, 64);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      square.at(x, y) = Rgb{
          std::abs((x + 0.5f) / 64 - 0.5f) + std::abs((y + 0.5f) / 64 - 0.5f) < 0.5f ? 1.0f : 0.0f};
  for (const Transform& worldFromLight : {Transform(), Transform::rotate({1, 0, 0}, -90)}) {
    const Image e = resampleToEquirect(square, EnvironmentLayout::kEqualArea, worldFromLight, 32);
    ASSERT_EQ(e.width, 64);
    const Transform lightFromWorld = worldFromLight.inverse();
    int checked = 0;
    for (int row = 0; row < 32; ++row)
      for (int column = 0; column < 64; ++column) {
        const float theta = std::numbers::pi_v<float> * (row + 0.5f) / 32,
                    phi = 2 * std::numbers::pi_v<float> * (column + 0.5f) / 64 -
                          std::numbers::pi_v<float>;
        const Vec3 world{std::sin(theta) * std::sin(phi), std::cos(theta),
                         -std::sin(theta) * std::cos(phi)};
        const float z = normalize(lightFromWorld.vector(world)).z;
        if (std::abs(z) < 0.15f) continue;  // the blurred seam
        EXPECT_NEAR(e.at(column, row).r, z > 0 ? 1 : 0, 1e-3f) << row << ", " << column;
        ++checked;
      }
    EXPECT_GT(checked, 1200);
  }
}

}  // namespace
}  // namespace kousen
