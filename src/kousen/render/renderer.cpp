#include "kousen/render/renderer.h"

#include <mutex>

#include "kousen/math/hash.h"
#include "kousen/render/pixel_sampler.h"
#include "kousen/util/parallel.h"

namespace kousen {

namespace {
constexpr int kTile = 16;
}

RenderResult render(const Camera& camera, const Integrator& integrator, const RenderJob& job,
                    RenderProgress* progress) {
  RenderResult result{Image(job.width, job.height), {}};
  const int tilesX = (job.width + kTile - 1) / kTile, tilesY = (job.height + kTile - 1) / kTile;
  std::mutex countsMutex;

  auto renderTile = [&](int tile) {
    const int x0 = (tile % tilesX) * kTile, y0 = (tile / tilesX) * kTile;
    const int x1 = std::min(x0 + kTile, job.width), y1 = std::min(y0 + kTile, job.height);
    RayCounts counts;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const uint64_t pixelSeed = hashCombine(hashCombine(job.seed, uint64_t(y)), uint64_t(x));
        Rgb sum{0.0f};
        for (int s = 0; s < job.spp; ++s)
          sum += integrator.li(camera.pixelRay(x, y, pixelSample(s, job.spp, pixelSeed)), counts);
        result.image.at(x, y) = sum / float(job.spp);
      }
    if (progress) progress->pixelsDone += uint64_t(x1 - x0) * uint64_t(y1 - y0);
    std::lock_guard lock(countsMutex);
    result.rays += counts;
  };

  parallelFor(size_t(tilesX) * size_t(tilesY), 1, job.threads, [&](size_t begin, size_t end) {
    for (size_t t = begin; t != end; ++t) renderTile(int(t));
  });
  return result;
}

}  // namespace kousen
