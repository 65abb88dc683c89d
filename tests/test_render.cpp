#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "kousen/render/aov.h"
#include "kousen/render/film.h"
#include "kousen/render/renderer.h"
#include "test_util.h"

namespace kousen {
namespace {

using test::sceneFromJson;

Image renderAov(const Scene& scene, Aov aov, int threads = 1) {
  const RenderSettings& s = scene.settings;
  AovIntegrator integrator(scene, aov);
  return render(scene.camera.make(s.width, s.height), integrator,
                {.width = s.width,
                 .height = s.height,
                 .spp = s.spp,
                 .seed = s.seed,
                 .threads = threads})
      .image;
}

// The lecture's first picture, measured: a sphere of radius r at distance d on the view axis
// projects onto the screen (distance h) as a disc of radius h·r / √(d² − r²).
TEST(HitMask, CoversTheSpheresAnalyticDiscWithinOnePercent) {
  const float d = 10, r = 2, h = 2, half = 1;  // screen window (−1, 1)², at h = 2
  const Scene scene = sceneFromJson(fmt::format(R"({{
    "camera": {{"eye": [0, 0, {}], "view": [0, 0, -1],
                "screen": {{"left": -1, "right": 1, "bottom": -1, "top": 1, "distance": {}}}}},
    "image": {{"width": 64, "height": 64}},
    "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": {}, "material": {{"diffuse": 1}}}}]
  }})",
                                                d, h, r));
  const Image mask = renderAov(scene, Aov::kHitmask);
  int covered = 0;
  for (const Rgb& p : mask.pixels) {
    ASSERT_TRUE(p == Rgb(1, 0, 0) || p == Rgb(0.0f)) << "hit mask pixels are red or black";
    covered += p.r == 1;
  }
  const double rho = h * r / std::sqrt(d * d - r * r);
  const double expected = M_PI * rho * rho / (2 * half * 2 * half) * 64 * 64;
  EXPECT_NEAR(covered / expected, 1.0, 0.01) << covered << " of expected " << expected;
}

TEST(Aov, DepthIsTheDistanceFromTheEye) {
  const Scene scene = sceneFromJson(R"({
    "camera": {"eye": [0, 0, 5], "view": [0, 0, -1], "fov": 1},
    "image": {"width": 1, "height": 1},
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": {"diffuse": [0.1, 0.2, 0.3]}}]
  })");
  EXPECT_NEAR(renderAov(scene, Aov::kDepth).at(0, 0).r, 4.0f, 1e-4);
  EXPECT_NEAR(renderAov(scene, Aov::kNormal).at(0, 0).b, 1.0f, 1e-5);
  EXPECT_EQ(renderAov(scene, Aov::kAlbedo).at(0, 0), Rgb(0.1f, 0.2f, 0.3f));
}

TEST(Render, SameImageBitForBitOnOneAndTwoThreads) {
  Scene scene = sceneFromJson(R"({
    "camera": {"eye": [0, 1, 6], "look_at": [0, 0.5, 0], "fov": 40},
    "image": {"width": 48, "height": 40, "spp": 5},
    "ambient": 0.1, "background": [0.2, 0.3, 0.5],
    "lights": [{"type": "point", "position": [3, 5, 4], "intensity": 1}],
    "objects": [
      {"type": "sphere", "center": [-0.6, 0.6, 0], "radius": 0.6, "material": {"diffuse": [0.8, 0.2, 0.2], "specular": 0.3}},
      {"type": "sphere", "center": [0.7, 0.5, 0.5], "radius": 0.5, "material": {"diffuse": 0, "transmit": 0.9, "ior": 1.5, "reflect": 0.1}},
      {"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": {"diffuse": 0.6, "reflect": 0.3}}
    ]
  })");
  const RenderResult one = test::renderWhitted(scene, 1), two = test::renderWhitted(scene, 2);
  ASSERT_EQ(one.image.pixels.size(), two.image.pixels.size());
  EXPECT_TRUE(one.image.pixels == two.image.pixels);
  EXPECT_EQ(one.rays.total(), two.rays.total());
  scene.settings.seed = 1;  // and the seed does change the jitter
  EXPECT_FALSE(test::renderWhitted(scene, 2).image.pixels == two.image.pixels);
}

TEST(Render, NonFiniteSamplesNeverReachTheFilm) {
  // An integrator that returns NaN or infinity for one sample in three.
  struct Broken final : Integrator {
    Rgb li(const Ray& ray, Sampler&, RayCounts&, Features*) const override {
      const int k = int(std::abs(ray.d.x) * 1e6f) % 3;
      return k == 0 ? Rgb{std::nanf("")} : k == 1 ? Rgb{kInfinity, 0, 0} : Rgb{0.5f};
    }
  } broken;
  const Camera camera({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, ScreenWindow::fromFov(60, 1), 16, 16);
  Film film(16, 16);
  const RayCounts counts = render(camera, broken, {.width = 16, .height = 16, .spp = 3}, film);
  EXPECT_GT(counts.nonFiniteSamples, 100u);
  for (const Rgb& p : film.resolve().pixels) {
    ASSERT_TRUE(isFinite(p));
    EXPECT_LE(p.r, 0.5f);
  }
  EXPECT_EQ(film.totalSamples(), 16u * 16u * 3u);
}

// Passes grow while they are short, and also, in proportion, while their fixed cost (dealing
// tiles to MPI ranks) is more than 5 % of them.
TEST(Render, PassesGrowUntilTheirFixedCostIsSmall) {
  auto ends = [](double fixedSeconds, int spp) {
    RenderJob job{.width = 4, .height = 4, .spp = spp};
    Film film(4, 4);
    std::vector<uint32_t> seen;
    renderPasses(job, film, nullptr, [&](uint32_t end) {
      seen.push_back(end);
      std::this_thread::sleep_for(std::chrono::milliseconds(300));  // past the 0.25-s floor
      return PassResult{{}, fixedSeconds};
    });
    return seen;
  };
  // 0.3-s passes with no fixed cost keep one sample each (the first five shown); a fixed 0.06 s
  // (20 %) makes each next pass 4 times as long.
  EXPECT_EQ(std::vector<uint32_t>(ends(0.0, 5)), (std::vector<uint32_t>{1, 2, 3, 4, 5}));
  // (about 4: the sleeps may last longer in a sanitizer build).
  const std::vector<uint32_t> grown = ends(0.06, 40);
  ASSERT_GE(grown.size(), 2u);
  EXPECT_LE(grown.size(), 4u);
  EXPECT_GE(grown[1] - grown[0], 3u);
  EXPECT_EQ(grown.back(), 40u);
}

}  // namespace
}  // namespace kousen
