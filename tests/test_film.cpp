// The film's layers (statistics and features), multi-layer EXR files, and adaptive sampling.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "kousen/image/image_io.h"
#include "kousen/render/aov.h"
#include "kousen/render/checkpoint.h"
#include "kousen/render/film.h"
#include "kousen/render/film_layers.h"
#include "kousen/render/part_file.h"
#include "kousen/render/renderer.h"
#include "kousen/util/error.h"
#include "test_util.h"

namespace kousen {
namespace {

// A diffuse sphere under a small spherical lamp, on black: path-traced pixels on the sphere
// are noisy, the background is exactly black in every sample.
const char* kLitSphere = R"({
  "camera": {"eye": [0, 0, 4], "look_at": [0, 0, 0], "fov": 40},
  "image": {"width": 32, "height": 24, "spp": 64},
  "render": {"integrator": "path", "max_depth": 4},
  "objects": [
    {"type": "sphere", "center": [0, 0, 0], "radius": 0.8,
     "material": {"texture": {"type": "checker", "scale": 4, "colours": [[0.8, 0.2, 0.1], [0.1, 0.6, 0.8]]}}},
    {"type": "sphere", "center": [1.2, 1.2, 1], "radius": 0.15,
     "material": {"diffuse": 0, "emission": 40}}]})";

RenderJob jobOf(const Scene& scene, unsigned layers, int threads = 2) {
  const RenderSettings& s = scene.settings;
  return {.width = s.width,
          .height = s.height,
          .spp = s.spp,
          .seed = s.seed,
          .threads = threads,
          .filter = s.filter,
          .layers = layers};
}

Film renderFilm(const Scene& scene, const Integrator& integrator, const RenderJob& job) {
  Film film(job.width, job.height, job.layers);
  render(scene.camera.make(job.width, job.height), integrator, job, film);
  return film;
}

TEST(Film, VarianceOfTheMeanIsTheSamplesUnbiasedVarianceOverTheirCount) {
  Film film(1, 1, kStatistics);
  const float values[] = {1, 2, 4, 7, 3};
  for (float v : values) film.add(0, Rgb{v, 2 * v, 0}, {}, 1), ++film.samples[0];
  // Mean 3.4; squares sum 79; unbiased variance (79 − 5·3.4²)/4 = 5.3; of the mean 5.3/5.
  const Rgb var = film.varianceOfMean(0);
  EXPECT_NEAR(var.r, 1.06f, 1e-5f);
  EXPECT_NEAR(var.g, 4 * 1.06f, 1e-4f);
  EXPECT_EQ(var.b, 0.0f);
  EXPECT_EQ(film.resolve().pixels[0], (Rgb{3.4f, 6.8f, 0}));
}

TEST(Film, LayersAreGatheredWithTheColourAndEqualTheAovRenders) {
  const Scene scene = test::sceneFromJson(kLitSphere);
  const PathIntegrator path(scene);
  const Film plain = renderFilm(scene, path, jobOf(scene, 0));
  const Film layered = renderFilm(scene, path, jobOf(scene, kStatistics | kFeatures));
  // The beauty image does not change when layers are gathered beside it.
  EXPECT_TRUE(plain.sum == layered.sum);
  EXPECT_TRUE(plain.samples == layered.samples);
  // Each feature layer is, bit for bit, what the AOV integrator renders from the same rays.
  for (Aov aov : {Aov::kAlbedo, Aov::kNormal, Aov::kDepth}) {
    const AovIntegrator integrator(scene, aov);
    const Image expected = renderFilm(scene, integrator, jobOf(scene, 0)).resolve();
    int differing = 0, lit = 0;
    for (size_t i = 0; i < expected.pixels.size(); ++i) {
      const Features f = layered.features(i);
      const Rgb got = aov == Aov::kAlbedo   ? f.albedo
                      : aov == Aov::kNormal ? Rgb{f.normal.x, f.normal.y, f.normal.z}
                                            : Rgb{f.depth};
      differing += !(got == expected.pixels[i]);
      lit += maxComponent(got) > 0;
    }
    EXPECT_EQ(differing, 0) << nameOf(aov);
    EXPECT_GT(lit, 50) << nameOf(aov);
  }
}

TEST(Film, MultiLayerExrHoldsTheNamedChannelsExactly) {
  const Scene scene = test::sceneFromJson(kLitSphere);
  const Film film = renderFilm(scene, PathIntegrator(scene), jobOf(scene, kStatistics | kFeatures));
  const std::vector<Layer> layers{Layer::kAlbedo, Layer::kNormal, Layer::kDepth, Layer::kVariance,
                                  Layer::kSamples};
  const Image beauty = film.resolve();
  const auto path = test::tempDir("film") / "layers.exr";
  writeLayeredExr(layeredImage(beauty, film, layers, 0, 0, film.width, film.height), path);
  const LayeredImage back = readLayeredExr(path);
  std::vector<std::string> names;
  for (const auto& [name, values] : back.channels) names.push_back(name);
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"B", "G", "R", "albedo.B", "albedo.G", "albedo.R",
                                             "depth.Z", "normal.X", "normal.Y", "normal.Z",
                                             "samples", "variance.B", "variance.G", "variance.R"}));
  const size_t i = size_t(12) * 32 + 16;  // on the sphere
  EXPECT_EQ((*back.find("R"))[i], beauty.pixels[i].r);
  EXPECT_EQ((*back.find("albedo.G"))[i], film.features(i).albedo.g);
  EXPECT_EQ((*back.find("normal.Z"))[i], film.features(i).normal.z);
  EXPECT_EQ((*back.find("depth.Z"))[i], film.features(i).depth);
  EXPECT_EQ((*back.find("variance.B"))[i], film.varianceOfMean(i).b);
  EXPECT_EQ((*back.find("samples"))[i], 64.0f);
  EXPECT_GT(film.features(i).depth, 3.0f);
  // A window is that part of every channel.
  const LayeredImage window = layeredImage(beauty, film, layers, 8, 4, 20, 10);
  EXPECT_EQ(window.width, 12);
  EXPECT_EQ(window.height, 6);
  EXPECT_EQ((*window.find("depth.Z"))[size_t(2) * 12 + 3],
            film.features(size_t(6) * 32 + 11).depth);
}

// Pixels whose whole neighbourhood is exactly black stop at the first pass; the sphere's pixels
// sample on; and so do black pixels beside the sphere's edge, which their neighbours see.
TEST(Adaptive, AFlatImageStopsAtTheFirstPassAndANoisyRegionSamplesOn) {
  const Scene scene = test::sceneFromJson(kLitSphere);
  RenderJob job = jobOf(scene, kStatistics);
  job.spp = 256, job.noiseThreshold = 0.05f, job.minSpp = 16;
  const Film film = renderFilm(scene, PathIntegrator(scene), job);
  auto black = [&](int x, int y) {  // the background: every sample exactly black
    return x < 0 || y < 0 || x >= job.width || y >= job.height ||
           film.sum[size_t(y) * job.width + x] == Rgb{0.0f};
  };
  int flat = 0, edge = 0, more = 0, sphere = 0;
  for (int y = 0; y < job.height; ++y)
    for (int x = 0; x < job.width; ++x) {
      const size_t i = size_t(y) * job.width + x;
      ASSERT_GE(film.samples[i], 16u);
      ASSERT_LE(film.samples[i], 256u);
      ASSERT_EQ(film.samples[i] % 16, 0u);  // pixels stop only at multiples of the first pass
      if (black(x, y)) {
        bool allBlack = true;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) allBlack &= black(x + dx, y + dy);
        if (allBlack) {
          EXPECT_EQ(film.samples[i], 16u) << x << ", " << y;
          ++flat;
        } else {
          edge += film.samples[i] > 16;
        }
      } else if (std::hypot(x - 15.5, y - 11.5) < 5) {  // well inside the sphere's disc
        ++sphere;
        more += film.samples[i] > 16;
      }
    }
  EXPECT_GT(flat, 200);
  EXPECT_GT(edge, 0);
  EXPECT_GT(sphere, 40);
  EXPECT_GT(more, sphere / 2);
}

TEST(Adaptive, TheImageIsTheSameOnAnyThreadCountAndThroughAResume) {
  const Scene scene = test::sceneFromJson(kLitSphere);
  const PathIntegrator path(scene);
  RenderJob job = jobOf(scene, kStatistics, 1);
  job.spp = 128, job.noiseThreshold = 0.05f, job.minSpp = 8;
  const Film one = renderFilm(scene, path, job);
  job.threads = 2;
  const Film two = renderFilm(scene, path, job);
  EXPECT_TRUE(one.sum == two.sum);
  EXPECT_TRUE(one.samples == two.samples);
  EXPECT_TRUE(one.extra == two.extra);
  // Stopped part-way (at 20 samples, not a multiple of the first pass), saved, read back and
  // continued: the same film, sample counts and all.
  const Camera camera = scene.camera.make(job.width, job.height);
  Film partial(job.width, job.height, job.layers);
  renderTiles(camera, path, job, partial, tilesOf(job), 8);  // the first pass, then on
  renderTiles(camera, path, job, partial, tilesOf(job), 20);
  const auto file = test::tempDir("film") / "adaptive.ckpt";
  writeCheckpoint(file, partial, 42);
  EXPECT_THROW(readCheckpoint(file, 42, job.width, job.height, 0), InputError);  // other layers
  Film resumed = readCheckpoint(file, 42, job.width, job.height, job.layers);
  render(camera, path, job, resumed);
  EXPECT_TRUE(resumed.sum == one.sum);
  EXPECT_TRUE(resumed.samples == one.samples);
  uint64_t total = 0;
  for (uint32_t n : one.samples) total += n;
  EXPECT_LT(total, uint64_t(job.width) * job.height * 128 / 2);  // it did stop early
}

// A part stopped by a signal is written (its samples are not lost) but marked, and merge's reader
// refuses it; its layers to write travel with it.
TEST(Film, AnInterruptedPartIsRefusedAndTheLayersToWriteTravel) {
  Film film(20, 18, kStatistics);
  for (uint32_t& n : film.samples) n = 4;
  PartHeader header{20,          18,
                    4,           99,
                    0,           TileSet{0, 1},
                    kStatistics, 0.05f,
                    2,           layerBits(std::vector<Layer>{Layer::kSamples, Layer::kVariance}),
                    false};
  const auto path = test::tempDir("film") / "stopped.kpart";
  writePart(path, header, film);
  EXPECT_FALSE(readPart(path).complete);
  Film back(20, 18, kStatistics);
  EXPECT_THROW(readPart(path, &back), InputError);
  header.complete = true;
  writePart(path, header, film);
  const PartHeader read = readPart(path, &back);
  EXPECT_EQ(layersOf(read.outputLayers), (std::vector<Layer>{Layer::kVariance, Layer::kSamples}));
  EXPECT_TRUE(back.samples == film.samples);
}

}  // namespace
}  // namespace kousen
