#include "render_command.h"

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "exit_status.h"
#include "kousen/image/image_io.h"
#include "kousen/render/aov.h"
#include "kousen/render/renderer.h"
#include "kousen/render/whitted.h"
#include "kousen/scene/error.h"
#include "kousen/scene/scene_loader.h"
#include "kousen/util/atomic_file.h"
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
    for (const Rgb& p : image.pixels) far = std::max(far, p.x);
    if (far > 0)
      for (Rgb& p : image.pixels) p = p / far;
  }
  return image;
}

nlohmann::json statsJson(const RenderResult& r, const RenderJob& job, double seconds) {
  return {{"wall_s", seconds},
          {"rays",
           {{"camera", r.rays.camera},
            {"shadow", r.rays.shadow},
            {"reflection", r.rays.reflection},
            {"refraction", r.rays.refraction},
            {"transparency", r.rays.transparency},
            {"total", r.rays.total()}}},
          {"truncated_ray_trees", r.rays.truncatedTrees},
          {"mrays_per_s", seconds > 0 ? double(r.rays.total()) / seconds * 1e-6 : 0.0},
          {"width", job.width},
          {"height", job.height},
          {"spp", job.spp},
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

    std::vector<std::string> warnings;
    Scene scene = loadScene(o.scene, &warnings);
    for (const auto& w : warnings) std::fprintf(stderr, "kousen: warning: %s\n", w.c_str());
    RenderSettings& s = scene.settings;
    if (o.spp) s.spp = *o.spp;
    if (o.width) s.width = *o.width;
    if (o.height) s.height = *o.height;
    if (o.maxDepth) s.maxDepth = *o.maxDepth;
    if (o.seed) s.seed = *o.seed;

    const RenderJob job{s.width, s.height, s.spp, s.seed, workerCount(o.threads)};
    const Camera camera = scene.camera.make(s.width, s.height);
    std::unique_ptr<Integrator> integrator;
    if (aov)
      integrator = std::make_unique<AovIntegrator>(scene, *aov);
    else
      integrator = std::make_unique<WhittedIntegrator>(scene);

    RenderProgress progress;
    const auto start = std::chrono::steady_clock::now();
    RenderResult result;
    {
      ProgressReporter reporter(progress, uint64_t(job.width) * job.height, !o.quiet);
      result = render(camera, *integrator, job, &progress);
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    const bool eightBit = format == ImageFormat::kPng;
    writeImage(eightBit ? forDisplay(std::move(result.image), aov) : result.image, output,
               aov && aovIsData(*aov) ? Encoding::kData : Encoding::kColour);
    if (!o.statsFile.empty())
      writeTextAtomically(o.statsFile, statsJson(result, job, seconds).dump(2) + "\n");
    if (result.rays.truncatedTrees)
      std::fprintf(stderr,
                   "kousen: warning: %llu camera rays reached the ray-tree budget of %d branches "
                   "(lower max_depth or raise min_weight)\n",
                   (unsigned long long)result.rays.truncatedTrees, WhittedIntegrator::kTreeBudget);
    if (!o.quiet)
      std::fprintf(stderr,
                   "kousen: %s: %dx%d, %d spp, %d threads in %.3f s: %.3f M rays, %.2f Mrays/s\n",
                   output.c_str(), job.width, job.height, job.spp, job.threads, seconds,
                   double(result.rays.total()) * 1e-6,
                   seconds > 0 ? double(result.rays.total()) / seconds * 1e-6 : 0.0);
    return 0;
  });
}

}  // namespace kousen
