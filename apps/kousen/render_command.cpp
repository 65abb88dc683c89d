#include "render_command.h"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "exit_status.h"
#include "interrupts.h"
#include "kousen/image/image_io.h"
#include "kousen/math/hash.h"
#include "kousen/render/aov.h"
#include "kousen/render/checkpoint.h"
#include "kousen/render/path.h"
#include "kousen/render/renderer.h"
#include "kousen/render/whitted.h"
#include "kousen/scene/scene_loader.h"
#include "kousen/util/atomic_file.h"
#include "kousen/util/error.h"
#include "kousen/util/parallel.h"
#include "progress.h"

namespace kousen {

namespace {

// 8-bit files cannot hold the raw AOV ranges, so they get a documented mapping.
Image forDisplay(Image image, std::optional<Aov> aov) {
  if (aov == Aov::kNormal) {
    for (Rgb& p : image.pixels)
      if (p != Rgb{0.0f}) p = (p + Rgb{1.0f}) * 0.5f;
  } else if (aov == Aov::kDepth) {
    float far = 0;
    for (const Rgb& p : image.pixels) far = std::max(far, p.r);
    if (far > 0)
      for (Rgb& p : image.pixels) p = p / far;
  }
  return image;
}

// Everything that changes the image: a checkpoint resumes only the render it was made by. Each
// file the scene read counts (the scene file, its includes, meshes, textures), so a mesh edited
// between two runs is another scene.
uint64_t fingerprint(const Scene& scene, const std::optional<Aov>& aov) {
  uint64_t h = 0x6b6f7573656eull;  // "kousen"
  std::vector<char> buffer(1 << 16);
  for (const auto& file : scene.inputFiles) {
    std::ifstream in(file, std::ios::binary);
    uint64_t bytes = 0;
    while (in) {
      in.read(buffer.data(), std::streamsize(buffer.size()));
      const size_t n = size_t(in.gcount());
      size_t i = 0;
      for (; i + 8 <= n; i += 8) {
        uint64_t word;
        std::memcpy(&word, &buffer[i], 8);
        h = hashCombine(h, word);
      }
      for (; i < n; ++i) h = hashCombine(h, uint8_t(buffer[i]));
      bytes += n;
    }
    h = hashCombine(h, bytes);
  }
  const RenderSettings& s = scene.settings;
  for (uint64_t v : {uint64_t(s.width), uint64_t(s.height), uint64_t(s.spp), s.seed,
                     uint64_t(s.maxDepth), uint64_t(aov ? int(*aov) + 1 : 0)})
    h = hashCombine(h, v);
  return h;
}

nlohmann::json statsJson(const RenderResult& r, const RenderJob& job, double seconds,
                         double meanSpp) {
  return {{"wall_s", seconds},
          {"rays",
           {{"camera", r.rays.camera},
            {"shadow", r.rays.shadow},
            {"reflection", r.rays.reflection},
            {"refraction", r.rays.refraction},
            {"transparency", r.rays.transparency},
            {"total", r.rays.total()}}},
          {"truncated_ray_trees", r.rays.truncatedTrees},
          {"non_finite_samples", r.rays.nonFiniteSamples},
          {"mrays_per_s", seconds > 0 ? double(r.rays.total()) / seconds * 1e-6 : 0.0},
          {"width", job.width},
          {"height", job.height},
          {"spp", job.spp},
          {"mean_spp", meanSpp},  // the samples taken: less than spp after --time or an interrupt
          {"threads", job.threads},
          {"seed", job.seed}};
}

}  // namespace

int runRender(const RenderOptions& o) {
  return withExitStatus([&] {
    std::optional<Aov> aov;
    if (!o.aov.empty()) aov = parseAov(o.aov);  // CLI11 already checked the name
    const std::filesystem::path output =
        o.output.empty() ? std::filesystem::path(o.scene).stem().string() + ".png" : o.output;
    const ImageFormat format = imageFormatFor(output);  // fail before a long render, not after

    Limits limits;
    limits.memoryBytes =
        o.maxMemory ? o.maxMemory
                    : uint64_t(sysconf(_SC_PHYS_PAGES)) * uint64_t(sysconf(_SC_PAGESIZE)) / 2;
    for (const std::string& l : o.limits) limits.set(l);
    // The command line's settings obey the same limits as the scene's.
    auto check = [](const std::optional<int>& v, const char* option, int limit, const char* name) {
      if (v && *v > limit)
        throw InputError(fmt::format("{} {} is past the limit of {}; {}", option, *v, limit,
                                     Limits::hint(name)));
    };
    check(o.spp, "--spp", limits.spp, "spp");
    check(o.width, "--width", limits.resolution, "resolution");
    check(o.height, "--height", limits.resolution, "resolution");
    check(o.maxDepth, "--max-depth", limits.depth, "depth");
    const uint64_t budget = limits.memoryBytes;
    std::vector<std::string> warnings;
    // A scene value the command line replaces is not held against a limit.
    Limits sceneLimits = limits;
    const int any = std::numeric_limits<int>::max();
    if (o.width || o.height) sceneLimits.resolution = any;
    if (o.spp) sceneLimits.spp = any;
    if (o.maxDepth) sceneLimits.depth = any;
    Scene scene;  // its BVHs are built with the render's workers
    withWorkers(o.threads, [&] {
      scene = loadScene(o.scene, &warnings, sceneLimits, sceneFormatNamed(o.format));
    });
    for (const auto& w : warnings)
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

    InterruptGuard interrupts;
    RenderJob job{.width = s.width,
                  .height = s.height,
                  .spp = s.spp,
                  .seed = s.seed,
                  .threads = workerCount(o.threads),
                  .filter = s.filter,
                  .motionBlur = scene.hasMotion,
                  .timeLimit = o.time,
                  .cancel = &interrupts.requested()};
    const Camera camera = scene.camera.make(s.width, s.height);
    std::unique_ptr<Integrator> integrator;
    if (aov)
      integrator = std::make_unique<AovIntegrator>(scene, *aov);
    else if (s.integrator == IntegratorKind::kPath)
      integrator = std::make_unique<PathIntegrator>(scene);
    else
      integrator = std::make_unique<WhittedIntegrator>(scene);

    // The film (sums and counts) and two images (resolved, and its 8-bit copy).
    const uint64_t pixels = uint64_t(s.width) * uint64_t(s.height);
    const uint64_t filmBytes = pixels * (sizeof(Rgb) + sizeof(uint32_t) + 2 * sizeof(Rgb));
    if (filmBytes + scene.geometryBytesEstimate > budget)
      throw InputError(fmt::format(
          "{}: a {}x{} render needs about {} MiB for its images and {} MiB for the geometry, more "
          "than the memory limit of {} MiB (--max-memory; the default is half the physical memory)",
          o.scene, s.width, s.height, filmBytes >> 20, scene.geometryBytesEstimate >> 20,
          budget >> 20));
    const std::string checkpointPath = o.checkpoint.empty() ? o.resume : o.checkpoint;
    // Reading every input again costs time only renders that checkpoint need spend.
    const uint64_t print = checkpointPath.empty() ? 0 : fingerprint(scene, aov);
    Film film = o.resume.empty() ? Film(s.width, s.height)
                                 : readCheckpoint(o.resume, print, s.width, s.height);
    auto lastSave = std::chrono::steady_clock::now(), lastPreview = lastSave;
    const bool eightBit = format == ImageFormat::kPng;
    auto writeOutput = [&](Image image) {
      writeImage(eightBit ? forDisplay(std::move(image), aov) : image, output,
                 aov && aovIsData(*aov) ? Encoding::kData : Encoding::kColour);
    };
    auto since = [](auto t) {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    };
    job.afterPass = [&](const Film& f) {
      if (!checkpointPath.empty() && since(lastSave) >= o.checkpointEvery) {
        writeCheckpoint(checkpointPath, f, print);
        lastSave = std::chrono::steady_clock::now();
      }
      if (o.previewEvery > 0 && since(lastPreview) >= o.previewEvery) {
        writeOutput(f.resolve());  // atomically, like the final image
        lastPreview = std::chrono::steady_clock::now();
      }
    };

    RenderProgress progress;
    const auto start = std::chrono::steady_clock::now();
    RenderResult result;
    {
      ProgressReporter reporter(progress, uint64_t(job.width) * job.height * uint64_t(job.spp),
                                !o.quiet, o.time);
      result.rays = render(camera, *integrator, job, film, &progress);
    }
    result.image = film.resolve();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!checkpointPath.empty()) writeCheckpoint(checkpointPath, film, print);

    const double meanSpp = double(film.totalSamples()) / double(pixels);
    writeOutput(result.image);
    if (!o.statsFile.empty())
      writeTextAtomically(o.statsFile, statsJson(result, job, seconds, meanSpp).dump(2) + "\n");
    if (result.rays.nonFiniteSamples)
      std::fprintf(stderr,
                   "kousen: warning: %llu samples were NaN or infinite and count as black\n",
                   (unsigned long long)result.rays.nonFiniteSamples);
    if (result.rays.truncatedTrees)
      std::fprintf(stderr,
                   "kousen: warning: %llu camera rays reached the ray-tree budget of %d branches "
                   "(lower max_depth, raise min_weight, or %s)\n",
                   (unsigned long long)result.rays.truncatedTrees, s.rayTreeBudget,
                   Limits::hint("ray-tree").c_str());
    if (!o.quiet)
      std::fprintf(stderr,
                   "kousen: %s: %dx%d, %.4g spp, %d threads in %.3f s: %.3f M rays, %.2f Mrays/s\n",
                   output.c_str(), job.width, job.height, meanSpp, job.threads, seconds,
                   double(result.rays.total()) * 1e-6,
                   seconds > 0 ? double(result.rays.total()) / seconds * 1e-6 : 0.0);
    if (interrupts.signal()) {
      const double done = double(film.totalSamples()) / (double(job.width) * job.height * job.spp);
      std::fprintf(
          stderr,
          "kousen: interrupted at %.1f%% of the samples: %s holds every finished sample%s\n",
          100 * done, output.c_str(),
          checkpointPath.empty()
              ? ""
              : fmt::format("; resume with --resume {}", checkpointPath).c_str());
      return 128 + interrupts.signal();
    }
    return 0;
  });
}

}  // namespace kousen
