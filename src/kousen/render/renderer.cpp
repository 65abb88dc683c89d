#include "kousen/render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include "kousen/math/hash.h"
#include "kousen/util/parallel.h"

namespace kousen {

uint64_t TileSet::pixels(int width, int height) const {
  uint64_t n = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) n += hasPixel(x, y, width);
  return n;
}

PixelRect tileRect(const RenderJob& job, int tile) {
  constexpr int kTile = TileSet::kTile;
  const TileSet& w = job.tiles;
  if (!w.has(tile)) return {0, 0, 0, 0};
  const int tilesX = TileSet::tilesX(job.width);
  return {std::max((tile % tilesX) * kTile, w.x0), std::max((tile / tilesX) * kTile, w.y0),
          std::min({(tile % tilesX) * kTile + kTile, job.width, w.x1}),
          std::min({(tile / tilesX) * kTile + kTile, job.height, w.y1})};
}

std::vector<int> tilesOf(const RenderJob& job) {
  std::vector<int> tiles;
  const int n = TileSet::tilesX(job.width) * TileSet::tilesY(job.height);
  for (int t = 0; t < n; ++t)
    if (tileRect(job, t).size()) tiles.push_back(t);
  return tiles;
}

bool pixelConverged(const Film& film, const PixelRect& tile, int x, int y, float threshold,
                    uint32_t minSpp) {
  const size_t i = size_t(y) * size_t(film.width) + size_t(x);
  if (!(film.relativeError(i) < threshold)) return false;
  const float scale = std::sqrt(float(minSpp) / float(film.samples[i]));
  for (int ny = std::max(y - 1, tile.y0); ny <= std::min(y + 1, tile.y1 - 1); ++ny)
    for (int nx = std::max(x - 1, tile.x0); nx <= std::min(x + 1, tile.x1 - 1); ++nx)
      if (!(film.firstPassError(size_t(ny) * size_t(film.width) + size_t(nx)) * scale < threshold))
        return false;
  return true;
}

RayCounts renderTiles(const Camera& camera, const Integrator& integrator, const RenderJob& job,
                      Film& film, std::span<const int> tiles, uint32_t end,
                      RenderProgress* progress) {
  RayCounts total;
  std::mutex countsMutex;
  auto cancelled = [&] { return job.cancel && job.cancel->load(std::memory_order_relaxed); };
  const bool wantsFeatures = film.layers & kFeatures;
  const bool adaptive = job.noiseThreshold > 0;
  if (adaptive && !(film.layers & kStatistics))
    throw std::logic_error("renderTiles: adaptive sampling needs a film with kStatistics");
  const uint32_t minSpp = uint32_t(std::max(1, job.minSpp));
  auto renderTile = [&](int tile) {
    const PixelRect r = tileRect(job, tile);
    RayCounts counts;
    uint64_t added = 0;
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x) {
        const size_t i = size_t(y) * size_t(job.width) + size_t(x);
        const uint64_t pixelSeed = hashCombine(hashCombine(job.seed, uint64_t(y)), uint64_t(x));
        // From the pixel's own count: a resumed film may be ragged. Adaptively, a pixel below
        // the first pass stops there: its neighbours' first errors are read only in later calls.
        const uint32_t stop = adaptive && film.samples[i] < minSpp ? std::min(end, minSpp) : end;
        for (; film.samples[i] < stop && !cancelled(); ++added) {
          if (adaptive && film.samples[i] % minSpp == 0 && film.samples[i] &&
              pixelConverged(film, r, x, y, job.noiseThreshold, minSpp))
            break;
          // The position in the pixel, the lens (if any), then the integrator. Sobol points are
          // stratified in every 2^a × 2^b grid: an edge parallel to the image axes (the
          // Cornell box's) is resolved far better than by jitter in a √spp × √spp grid.
          // One sample a pixel goes through its centre: it draws no position.
          Sampler sampler(mix64(pixelSeed), film.samples[i]);
          const PixelFilter::Sample f =
              job.filter.sample(job.spp == 1 ? Vec2{0.5f, 0.5f} : sampler.get2D());
          const Vec2 offset{f.offset.x + 0.5f, f.offset.y + 0.5f};
          const Vec2 lens = camera.hasLens() ? sampler.get2D() : Vec2{0.5f, 0.5f};
          Ray ray = camera.pixelRay(x, y, offset, lens);
          if (job.motionBlur) ray.time = sampler.get1D();
          Features features;
          const Rgb value =
              integrator.li(ray, sampler, counts, wantsFeatures ? &features : nullptr) * f.weight;
          // A NaN or infinite sample would spoil the pixel for good: it counts as black.
          const bool finite = isFinite(value);
          if (!finite) ++counts.nonFiniteSamples;
          film.add(i, finite ? value : Rgb{0.0f}, features, f.weight);
          if (++film.samples[i] == minSpp && adaptive)
            film.firstPassError(i) = film.relativeError(i);
        }
      }
    if (progress) progress->samplesDone += added;
    std::lock_guard lock(countsMutex);
    total += counts;
  };
  parallelFor(tiles.size(), 1, job.threads, [&](size_t begin, size_t stop) {
    for (size_t t = begin; t != stop && !cancelled(); ++t) renderTile(tiles[t]);
  });
  return total;
}

RayCounts renderPasses(const RenderJob& job, Film& film, RenderProgress* progress,
                       const PassFunction& pass) {
  auto cancelled = [&] { return job.cancel && job.cancel->load(std::memory_order_relaxed); };
  uint32_t first = uint32_t(job.spp);
  uint64_t pixels = 0;
  for (int y = 0; y < job.height; ++y)
    for (int x = 0; x < job.width; ++x)
      if (job.tiles.hasPixel(x, y, job.width)) {
        first = std::min(first, film.samples[size_t(y) * size_t(job.width) + size_t(x)]);
        ++pixels;
      }
  if (progress) progress->samplesDone = film.totalSamples();

  RayCounts total;
  uint32_t step = 1;
  const auto renderStart = std::chrono::steady_clock::now();
  // Adaptive sampling's first pass ends at its count, for every pixel, before any pixel goes on.
  const uint32_t firstPass = job.noiseThreshold > 0 ? uint32_t(std::max(1, job.minSpp)) : 0;
  for (uint32_t s = first; s < uint32_t(job.spp) && !cancelled();) {
    uint32_t end = std::min(uint32_t(job.spp), s + step);
    if (s < firstPass) end = std::min(end, firstPass);
    const auto passStart = std::chrono::steady_clock::now();
    const PassResult done = pass(end);
    total += done.rays;
    // Pixels that adaptive sampling stopped are done with the pass too: the progress shown
    // counts their samples as taken, and so still ends at pixels × spp.
    if (progress && job.noiseThreshold > 0 && !cancelled())
      progress->samplesDone = std::max(progress->samplesDone.load(), pixels * end);
    if (job.afterPass) job.afterPass(film);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - passStart).count();
    // At 4K over 256 MPI ranks, moving the 32,400 tiles once takes rank 0 about 0.2 s a pass,
    // longer than a one-sample pass takes: the passes grow, in proportion, until that is small.
    const double fixedShare = seconds > 0 ? done.fixedSeconds / seconds : 0;
    if (fixedShare > 0.05)
      step = uint32_t(std::min(std::ceil(double(step) * std::clamp(fixedShare / 0.05, 2.0, 64.0)),
                               double(job.spp)));
    else if (seconds < 0.25)
      step *= 2;
    else if (seconds > 1.0 && fixedShare < 0.02 && step > 1)
      step /= 2;
    s = end;
    if (job.timeLimit > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - renderStart).count() >=
            job.timeLimit)
      break;
  }
  return total;
}

RayCounts render(const Camera& camera, const Integrator& integrator, const RenderJob& job,
                 Film& film, RenderProgress* progress) {
  const std::vector<int> tiles = tilesOf(job);
  return renderPasses(job, film, progress, [&](uint32_t end) {
    return PassResult{renderTiles(camera, integrator, job, film, tiles, end, progress)};
  });
}

RenderResult render(const Camera& camera, const Integrator& integrator, const RenderJob& job) {
  Film film(job.width, job.height, job.layers);
  const RayCounts rays = render(camera, integrator, job, film);
  return {film.resolve(), rays};
}

}  // namespace kousen
