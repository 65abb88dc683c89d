#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <vector>

#include "kousen/camera/camera.h"
#include "kousen/image/image.h"
#include "kousen/render/film.h"
#include "kousen/render/integrator.h"
#include "kousen/sampling/filter.h"

namespace kousen {

// Which pixels a render takes: those of part `part` of `parts` disjoint sets of the image's
// 16 × 16 tiles, dealt out in row-major order like cards (tile t to part t mod parts) so that
// neighbouring tiles, and so the expensive regions, are shared out fairly; and of those, the
// ones in the window [x0, x1) × [y0, y1) (pbrt's pixel bounds; rows from the top).
struct TileSet {
  int part = 0, parts = 1;
  int x0 = 0, y0 = 0, x1 = std::numeric_limits<int>::max(), y1 = std::numeric_limits<int>::max();
  static constexpr int kTile = 16;
  static int tilesX(int width) { return (width + kTile - 1) / kTile; }
  static int tilesY(int height) { return (height + kTile - 1) / kTile; }
  bool has(int tile) const { return tile % parts == part; }
  // Whether pixel (x, y) of a `width`-wide image is taken.
  bool hasPixel(int x, int y, int width) const {
    return x >= x0 && x < x1 && y >= y0 && y < y1 && has((y / kTile) * tilesX(width) + x / kTile);
  }
  uint64_t pixels(int width, int height) const;
};

struct RenderJob {
  int width, height, spp;
  uint64_t seed = 0;
  int threads = 0;  // 0: all workers of the current arena (every hardware thread at top level)
  PixelFilter filter = {};
  bool motionBlur = false;  // give each camera ray a random time in the shutter, [0, 1)
  // Progressive rendering: > 0 stops after the first pass that ends past this many seconds.
  double timeLimit = 0;
  // Set (from a signal handler, say) to stop: tiles under way finish their sample, no new ones
  // start. The film then holds every finished sample.
  const std::atomic<bool>* cancel = nullptr;
  // Called between passes (no tile is running then), e.g. to save a checkpoint.
  std::function<void(const Film&)> afterPass = {};
  TileSet tiles = {};  // the tiles to render (kousen render --part); the others stay empty
  // What the film gathers besides colour (FilmLayers); adaptive sampling needs kStatistics.
  unsigned layers = 0;
  // Adaptive sampling (--noise-threshold): > 0 stops a pixel once it has at least minSpp
  // samples and its relative error is below this (pixelConverged); spp is then the cap.
  float noiseThreshold = 0;
  int minSpp = 16;
};

// Shared with a reporter thread: how many samples are finished (with adaptive sampling, after
// each pass also those its stopped pixels did not need, so that the count still ends at
// pixels × spp).
struct RenderProgress {
  std::atomic<uint64_t> samplesDone{0};
};

// The pixels [x0, x1) × [y0, y1) of tile `tile` that `job` takes (empty when none).
struct PixelRect {
  int x0, y0, x1, y1;
  size_t size() const { return x1 > x0 && y1 > y0 ? size_t(x1 - x0) * size_t(y1 - y0) : 0; }
};
PixelRect tileRect(const RenderJob& job, int tile);

// The tiles of `job` that hold pixels it takes, in row-major order.
std::vector<int> tilesOf(const RenderJob& job);

// Whether pixel (x, y) of `film` (with kStatistics), in `tile` (tileRect), may stop at the n
// samples it has: its relative error (Film::relativeError) is below `threshold`, and so is that
// of each pixel of its 3 × 3 neighbourhood within the tile after the first pass, scaled by
// √(minSpp / n) to this pixel's count. The neighbours guard against a pixel whose first samples
// happened to agree: the edge of a light 99 % covered, whose 16 samples all fell inside, has a
// neighbour that saw both sides. Every pixel of the tile has its first pass when this is asked
// (renderTiles), and the neighbourhood stays within the tile, which is rendered, dealt to ranks
// and split into parts whole: the answer is the same on any thread count, rank count or part,
// and after a resume.
bool pixelConverged(const Film& film, const PixelRect& tile, int x, int y, float threshold,
                    uint32_t minSpp);

// Adds samples to the pixels of each of `tiles` until each pixel has `end` (or the job is
// cancelled), the tiles in parallel on job.threads workers. Sample s of a pixel is placed by
// its Sampler (pixel seed, s) and added to the pixel's sum in index order, so a pixel's value
// depends only on the job, the scene and how many samples it has, not on which thread, pass or
// process took them. With job.noiseThreshold, no pixel goes past job.minSpp in a call that
// found it below (its neighbours must all have their first pass before any is asked), and a
// pixel stops early at the first multiple of job.minSpp where pixelConverged says so (an
// interrupted or resumed pixel asks again at its next multiple: the same answers as a render
// that ran through).
RayCounts renderTiles(const Camera& camera, const Integrator& integrator, const RenderJob& job,
                      Film& film, std::span<const int> tiles, uint32_t end,
                      RenderProgress* progress = nullptr);

// What a pass cost besides its samples: seconds that do not grow with the samples a pass takes
// (dealing tiles to MPI ranks: rank 0 receiving, packing and sending every tile once a pass).
struct PassResult {
  RayCounts rays;
  double fixedSeconds = 0;
};

// Carries out one pass: every tile of the job up to `end` samples a pixel. Locally that is
// renderTiles over tilesOf(job); spread over MPI ranks it is distributed/tile_dealer.h.
using PassFunction = std::function<PassResult(uint32_t end)>;

// Adds samples to `film` (already holding some, when resuming) until every pixel has job.spp,
// in passes, each taking every pixel up to the next few samples: long enough that the barrier
// between passes, and a pass's fixed cost, cost little (a fixed cost past 5 % of the pass grows
// the next in proportion), short enough (about a second, when the fixed cost allows) for
// checkpoints, previews and the time budget to act between them.
RayCounts renderPasses(const RenderJob& job, Film& film, RenderProgress* progress,
                       const PassFunction& pass);

// renderPasses with the passes carried out in this process.
RayCounts render(const Camera& camera, const Integrator& integrator, const RenderJob& job,
                 Film& film, RenderProgress* progress = nullptr);

struct RenderResult {
  Image image;
  RayCounts rays;
};

// A whole render from nothing, resolved.
RenderResult render(const Camera& camera, const Integrator& integrator, const RenderJob& job);

}  // namespace kousen
