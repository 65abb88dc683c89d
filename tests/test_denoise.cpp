// The denoiser on images whose answer is known, and on a rendered scene against a reference.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "kousen/image/compare.h"
#include "kousen/render/denoise.h"
#include "kousen/render/film.h"
#include "test_util.h"

namespace kousen {
namespace {

constexpr int kW = 64, kH = 48;

// An input whose colour is value(x, y) plus Gaussian noise of deviation `sigma` (its variance
// layer says so), with the features albedo(x, y), a normal facing the camera, depth 5.
template <class Value, class Albedo>
DenoiseInput synthetic(Value value, Albedo albedo, float sigma, uint32_t seed = 7) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0, sigma);
  const Image blank(kW, kH);
  DenoiseInput in{blank, blank, blank, blank, std::vector<float>(size_t(kW) * kH, 5.0f)};
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const Rgb v = value(x, y);
      in.colour.at(x, y) = {v.r + noise(rng), v.g + noise(rng), v.b + noise(rng)};
      in.variance.at(x, y) = Rgb{sigma * sigma};
      in.albedo.at(x, y) = albedo(x, y);
      in.normal.at(x, y) = {0, 0, 1};
    }
  return in;
}

TEST(Denoise, AConstantImageStaysConstant) {
  // Noise-free, under features that vary everywhere.
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  DenoiseInput in = synthetic(
      [](int, int) {
        return Rgb{0.3f, 0.5f, 0.7f};
      },
      [&](int, int) {
        return Rgb{u(rng), u(rng), u(rng)};
      },
      0);
  for (float& d : in.depth) d = 1 + 10 * u(rng);
  const Image out = denoise(in);
  for (const Rgb& p : out.pixels) {
    EXPECT_NEAR(p.r, 0.3f, 1e-4f);
    EXPECT_NEAR(p.g, 0.5f, 1e-4f);
    EXPECT_NEAR(p.b, 0.7f, 1e-4f);
  }
}

TEST(Denoise, NoiseOnAFlatRegionShrinksByTheWindowsWorth) {
  const float sigma = 0.05f;
  const DenoiseInput in =
      synthetic([](int, int) { return Rgb{0.5f}; }, [](int, int) { return Rgb{0.6f}; }, sigma);
  const Image out = denoise(in);
  // Away from the borders every pixel averages its 11 × 11 window: the variance falls by the
  // window's effective size, 121 · (E w)² / E w² for the non-local-means weights w (most near 1).
  double squares = 0;
  int n = 0;
  for (int y = 6; y < kH - 6; ++y)
    for (int x = 6; x < kW - 6; ++x, ++n) {
      const Rgb d = out.at(x, y) - Rgb{0.5f};
      squares += (d.r * d.r + d.g * d.g + d.b * d.b) / 3;
    }
  const double reduction = sigma * sigma / (squares / n);
  EXPECT_GT(reduction, 50) << reduction;
  EXPECT_LT(reduction, 140) << reduction;
}

TEST(Denoise, ANoisyStepEdgeWithMatchingFeaturesKeepsItsEdge) {
  // Columns 0–31 at 0.2, 32–63 at 0.8, in the colour and (as a texture would be) the albedo.
  auto step = [](int x, int) { return Rgb{x < 32 ? 0.2f : 0.8f}; };
  const DenoiseInput in = synthetic(
      step, [](int x, int) { return Rgb{x < 32 ? 0.25f : 1.0f}; }, 0.05f);
  const Image out = denoise(in);
  // No pixel blends across the edge: down each column near it the mean is the column's value
  // (to a few times the deviation left of 36 rows), and each pixel within the noise it keeps.
  for (int x = 26; x < 38; ++x) {
    double sum = 0;
    for (int y = 6; y < kH - 6; ++y) {
      sum += out.at(x, y).g;
      EXPECT_NEAR(out.at(x, y).g, step(x, y).g, 0.08f) << x << ", " << y;
    }
    EXPECT_NEAR(sum / (kH - 12), step(x, 0).g, 0.015) << "column " << x;
  }
}

TEST(Denoise, FirefliesGiveNeitherNaNNorNegativeValues) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0, 1);
  DenoiseInput in = synthetic([&](int, int) { return Rgb{u(rng) < 0.01f ? 500.0f : 0.0f}; },
                              [&](int x, int) { return Rgb{x % 3 ? 0.0f : 1.0f}; }, 0.2f);
  for (size_t i = 0; i < in.depth.size(); ++i) in.depth[i] = i % 7 ? 1e-3f : 1e6f;
  for (const Rgb& p : denoise(in).pixels) {
    ASSERT_TRUE(isFinite(p));
    ASSERT_GE(std::min({p.r, p.g, p.b}), 0.0f);
  }
}

TEST(Denoise, ARenderedSceneComesCloserToItsReference) {
  // A checkered floor and a sphere under a lamp out of view, at 8 samples a pixel.
  const Scene scene = test::sceneFromJson(R"({
    "camera": {"eye": [0, 3, 3], "look_at": [0, 0, 0], "fov": 40},
    "image": {"width": 64, "height": 48, "spp": 8},
    "render": {"integrator": "path", "max_depth": 4},
    "objects": [
      {"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0],
       "material": {"texture": {"type": "checker", "scale": 1,
                                "colours": [[0.8, 0.2, 0.1], [0.1, 0.6, 0.8]]}}},
      {"type": "sphere", "center": [0, 0.5, 0], "radius": 0.5, "material": {"diffuse": 0.7}},
      {"type": "sphere", "center": [2, 3, -1], "radius": 0.7,
       "material": {"diffuse": 0, "emission": 10}}]})");
  const PathIntegrator path(scene);
  const Camera camera = scene.camera.make(kW, kH);
  RenderJob job{
      .width = kW, .height = kH, .spp = 8, .threads = 2, .layers = kStatistics | kFeatures};
  Film noisy(kW, kH, job.layers);
  render(camera, path, job, noisy);
  job.spp = 1024, job.layers = 0;
  const Image reference = render(camera, path, job).image;
  const Image before = noisy.resolve(), after = denoise(denoiseInput(noisy));
  // Over the whole image (whose error at 8 samples is much in the checker's and the sphere's
  // antialiased edges, which a denoiser cannot know better), and inside the squares, where the
  // albedo is that of all eight neighbours and what remains is noise.
  EXPECT_LT(compareImages(after, reference).rmse, 0.85 * compareImages(before, reference).rmse);
  double errorBefore = 0, errorAfter = 0;
  int inside = 0;
  for (int y = 1; y < kH - 1; ++y)
    for (int x = 1; x < kW - 1; ++x) {
      bool flat = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          flat &= noisy.features(size_t(y + dy) * kW + x + dx).albedo ==
                  noisy.features(size_t(y) * kW + x).albedo;
      if (!flat) continue;
      ++inside;
      auto squared = [](const Rgb& d) { return double(d.r * d.r + d.g * d.g + d.b * d.b); };
      errorBefore += squared(before.at(x, y) - reference.at(x, y));
      errorAfter += squared(after.at(x, y) - reference.at(x, y));
    }
  EXPECT_GT(inside, kW * kH / 2);
  EXPECT_LT(errorAfter, 0.25 * errorBefore)
      << std::sqrt(errorBefore / inside / 3) << " → " << std::sqrt(errorAfter / inside / 3);
}

}  // namespace
}  // namespace kousen
