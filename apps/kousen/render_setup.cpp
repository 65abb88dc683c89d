#include "render_setup.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <limits>

#include "kousen/image/image_io.h"
#include "kousen/scene/scene_loader.h"
#include "kousen/util/error.h"
#include "kousen/util/parallel.h"

namespace kousen {

std::optional<TileSet> partOf(const RenderOptions& o) {
  if (o.part.empty()) return std::nullopt;
  int i = 0, n = 0;
  char slash = 0, rest = 0;
  constexpr int kMaxParts = 1 << 20;
  if (std::sscanf(o.part.c_str(), "%d%c%d%c", &i, &slash, &n, &rest) != 3 || slash != '/' ||
      !(n >= 1 && n <= kMaxParts && i >= 1 && i <= n))
    throw InputError(
        fmt::format("--part {}: expected I/N, the I-th of N parts, 1 ≤ I ≤ N ≤ {} (as 2/8)", o.part,
                    kMaxParts));
  return TileSet{i - 1, n};
}

void applyWindow(const RenderOptions& o, int width, int height, TileSet& tiles) {
  if (o.pixels.empty()) return;
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  char rest = 0;
  if (std::sscanf(o.pixels.c_str(), "%d,%d,%d,%d%c", &x0, &y0, &x1, &y1, &rest) != 4 ||
      !(x0 >= 0 && y0 >= 0 && x0 < x1 && y0 < y1 && x1 <= width && y1 <= height))
    throw InputError(fmt::format(
        "--pixels {}: expected X0,Y0,X1,Y1 with 0 ≤ X0 < X1 ≤ {} and 0 ≤ Y0 < Y1 ≤ {} (the "
        "window's columns and rows, from the top left)",
        o.pixels, width, height));
  tiles.x0 = x0, tiles.y0 = y0, tiles.x1 = x1, tiles.y1 = y1;
}

void checkOutput(const RenderOptions& o, const std::filesystem::path& output,
                 const std::optional<TileSet>& part) {
  const bool kpart = output.extension() == ".kpart";
  if (part && !kpart)
    throw InputError(
        fmt::format("{}: a part (--part) is written to a .kpart file, which kousen "
                    "merge makes the image of",
                    output.string()));
  if (!part && kpart)
    throw InputError(fmt::format("{}: .kpart files are parts: give --part I/N", output.string()));
  if (part && o.time > 0)
    throw InputError("--time with --part: the parts of one render need the same samples");
  if (part && !o.pixels.empty())
    throw InputError("--pixels with --part: render the window, or the parts of the whole image");
  if (part && o.previewEvery > 0)
    throw InputError("--preview-every with --part: a part is no image to preview (merge it)");
  if (part && o.denoise)
    throw InputError(
        "--denoise with --part: denoise the merged image (kousen merge to .exr, then kousen "
        "denoise)");
  if (!part) imageFormatFor(output);  // an unknown extension is refused here
  if (!part && !o.layers.empty() && imageFormatFor(output) != ImageFormat::kExr)
    throw InputError(
        fmt::format("{}: --layers are written into one multi-layer EXR file: name the output .exr",
                    output.string()));
  if (!o.aov.empty() && (!o.layers.empty() || o.denoise || o.noiseThreshold > 0))
    throw InputError(fmt::format("--aov {} renders data, not colour: it takes no {}", o.aov,
                                 !o.layers.empty() ? "--layers (they hold the AOVs already)"
                                 : o.denoise       ? "--denoise"
                                                   : "--noise-threshold"));
  // CLI11's range check lets NaN through.
  if (!(o.noiseThreshold >= 0 && o.noiseThreshold <= 1))
    throw InputError(fmt::format("--noise-threshold {}: expected a number in [0, 1], e.g. 0.05",
                                 o.noiseThreshold));
  if (o.minSpp && !(o.noiseThreshold > 0))
    throw InputError("--min-spp is adaptive sampling's first pass: give --noise-threshold too");
  if (o.spp && o.minSpp && *o.minSpp > *o.spp)
    throw InputError(fmt::format("--min-spp {} is more than --spp {}, the cap", *o.minSpp, *o.spp));
}

Limits renderLimits(const RenderOptions& o) {
  Limits limits;
  limits.memoryBytes =
      o.maxMemory ? o.maxMemory
                  : uint64_t(sysconf(_SC_PHYS_PAGES)) * uint64_t(sysconf(_SC_PAGESIZE)) / 2;
  for (const std::string& l : o.limits) limits.set(l);
  // The command line's settings obey the same limits as the scene's.
  auto check = [](const std::optional<int>& v, const char* option, int limit, const char* name) {
    if (v && *v > limit)
      throw InputError(
          fmt::format("{} {} is past the limit of {}; {}", option, *v, limit, Limits::hint(name)));
  };
  check(o.spp, "--spp", limits.spp, "spp");
  check(o.width, "--width", limits.resolution, "resolution");
  check(o.height, "--height", limits.resolution, "resolution");
  check(o.maxDepth, "--max-depth", limits.depth, "depth");
  return limits;
}

Scene loadForRender(const RenderOptions& o, const Limits& limits, bool warn) {
  Limits sceneLimits = limits;
  const int any = std::numeric_limits<int>::max();
  if (o.width || o.height) sceneLimits.resolution = any;
  if (o.spp) sceneLimits.spp = any;
  if (o.maxDepth) sceneLimits.depth = any;
  std::vector<std::string> warnings;
  Scene scene;
  std::vector<Override> overrides;
  for (const std::string& argument : o.overrides) overrides.push_back(parseOverride(argument));
  withWorkers(o.threads, [&] {
    scene = loadScene(o.scene, &warnings, sceneLimits, sceneFormatNamed(o.format), overrides);
  });
  for (const auto& w : warn ? warnings : std::vector<std::string>{})
    std::fprintf(stderr, "kousen: warning: %s\n", printable(w).c_str());
  RenderSettings& s = scene.settings;
  if (o.spp) s.spp = *o.spp;
  if (o.time > 0 && !o.spp) s.spp = limits.spp;  // --time alone: as many samples as fit
  if (o.width) s.width = *o.width;
  if (o.height) s.height = *o.height;
  if (o.maxDepth) s.maxDepth = *o.maxDepth;
  if (o.seed) s.seed = *o.seed;
  if (s.width > limits.resolution || s.height > limits.resolution)  // one side from the scene
    throw InputError(fmt::format("{}: a {}x{} render is past the limit of {} pixels a side; {}",
                                 o.scene, s.width, s.height, limits.resolution,
                                 Limits::hint("resolution")));
  return scene;
}

void checkMemory(const RenderOptions& o, const Scene& scene, uint64_t budget, unsigned layers) {
  // The film (sums, counts and its other layers) and two images (resolved, and its 8-bit copy);
  // a denoised or multi-layer output about ten more images' worth.
  const RenderSettings& s = scene.settings;
  const uint64_t pixels = uint64_t(s.width) * uint64_t(s.height);
  const uint64_t filmBytes = pixels * (sizeof(Rgb) + sizeof(uint32_t) + 2 * sizeof(Rgb) +
                                       sizeof(float) * uint64_t(Film::extraStride(layers)) +
                                       (layers ? 10 * sizeof(Rgb) : 0));
  if (filmBytes + scene.geometryBytesEstimate > budget)
    throw InputError(fmt::format(
        "{}: a {}x{} render needs about {} MiB for its images and {} MiB for the geometry, more "
        "than the memory limit of {} MiB (--max-memory; the default is half the physical memory)",
        o.scene, s.width, s.height, filmBytes >> 20, scene.geometryBytesEstimate >> 20,
        budget >> 20));
}

}  // namespace kousen
