#include "render_command.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "exit_status.h"
#include "interrupts.h"
#include "kousen/image/image_io.h"
#include "kousen/math/hash.h"
#include "kousen/render/aov.h"
#include "kousen/render/checkpoint.h"
#include "kousen/render/denoise.h"
#include "kousen/render/film_layers.h"
#include "kousen/render/part_file.h"
#include "kousen/render/renderer.h"
#include "kousen/util/atomic_file.h"
#include "kousen/util/error.h"
#include "kousen/util/parallel.h"
#if KOUSEN_HAVE_MPI
#include "kousen/distributed/tile_dealer.h"
#endif
#include "progress.h"
#include "render_output.h"
#include "render_setup.h"

namespace kousen {

namespace {

// Everything that changes the image: a checkpoint resumes only the render it was made by. Each
// file the scene read counts (the scene file, its includes, meshes, textures), so a mesh edited
// between two runs is another scene, and so is a scene with other -D values. `files` gets a line
// "hash path" for each file (the ranks of an MPI render compare them).
uint64_t fingerprint(const Scene& scene, const std::optional<Aov>& aov, const RenderJob& job,
                     const std::vector<std::string>& overrides, std::string* files) {
  uint64_t h = 0x6b6f7573656eull;  // "kousen"
  std::vector<char> buffer(1 << 16);
  for (const auto& file : scene.inputFiles) {
    std::ifstream in(file, std::ios::binary);
    uint64_t bytes = 0;
    const uint64_t before = h;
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
    if (files) *files += fmt::format("{:016x} {}\n", h - before, file.string());
  }
  const RenderSettings& s = scene.settings;
  for (uint64_t v : {uint64_t(s.width), uint64_t(s.height), uint64_t(s.spp), s.seed,
                     uint64_t(s.maxDepth), uint64_t(aov ? int(*aov) + 1 : 0), uint64_t(job.layers),
                     uint64_t(std::bit_cast<uint32_t>(job.noiseThreshold)), uint64_t(job.minSpp)})
    h = hashCombine(h, v);
  for (const std::string& o : overrides)  // -D values change the scene as an edit would
    for (char c : o + '\n') h = hashCombine(h, uint8_t(c));
  return h;
}

// How many samples the pixels took: with adaptive sampling a distribution, not one number.
nlohmann::json samplesJson(const Film& film, const RenderJob& job) {
  std::vector<uint32_t> counts;
  for (int y = 0; y < job.height; ++y)
    for (int x = 0; x < job.width; ++x)
      if (job.tiles.hasPixel(x, y, job.width))
        counts.push_back(film.samples[size_t(y) * size_t(job.width) + size_t(x)]);
  if (counts.empty()) return {};
  std::sort(counts.begin(), counts.end());
  auto at = [&](double q) {
    return counts[std::min(counts.size() - 1, size_t(q * counts.size()))];
  };
  // Pixels by powers of two: "16" counts those with 16 to 31 samples.
  nlohmann::json histogram = nlohmann::json::object();
  for (uint32_t n : counts) {
    const std::string bin = std::to_string(n ? std::bit_floor(n) : 0);
    histogram[bin] = histogram.value(bin, 0) + 1;
  }
  return {{"min", counts.front()}, {"p10", at(0.1)},       {"median", at(0.5)},
          {"p90", at(0.9)},        {"max", counts.back()}, {"by_power_of_two", histogram}};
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

// When to save the film between passes: a checkpoint every --checkpoint-every seconds, a
// preview of the image so far every --preview-every seconds.
class Autosave {
 public:
  Autosave(const RenderOptions& o, std::string checkpoint, uint64_t fingerprint,
           std::function<void(const Film&)> writeOutput)
      : options_(o),
        checkpoint_(std::move(checkpoint)),
        fingerprint_(fingerprint),
        writeOutput_(std::move(writeOutput)) {}

  void afterPass(const Film& film) {
    if (!checkpoint_.empty() && since(lastSave_) >= options_.checkpointEvery) {
      writeCheckpoint(checkpoint_, film, fingerprint_);
      lastSave_ = Clock::now();
    }
    if (options_.previewEvery > 0 && since(lastPreview_) >= options_.previewEvery) {
      writeOutput_(film);  // atomically, like the final image
      lastPreview_ = Clock::now();
    }
  }

 private:
  using Clock = std::chrono::steady_clock;
  static double since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  }
  const RenderOptions& options_;
  std::string checkpoint_;
  uint64_t fingerprint_;
  std::function<void(const Film&)> writeOutput_;
  Clock::time_point lastSave_ = Clock::now(), lastPreview_ = lastSave_;
};

// The warnings a finished render owes the user, and its one-line summary.
void report(const RenderOptions& o, const RenderResult& result, const RenderJob& job,
            const std::filesystem::path& output, double seconds, double meanSpp,
            int rayTreeBudget) {
  if (result.rays.nonFiniteSamples)
    std::fprintf(stderr, "kousen: warning: %llu samples were NaN or infinite and count as black\n",
                 (unsigned long long)result.rays.nonFiniteSamples);
  if (result.rays.truncatedTrees)
    std::fprintf(stderr,
                 "kousen: warning: %llu camera rays reached the ray-tree budget of %d branches "
                 "(lower max_depth, raise min_weight, or %s)\n",
                 (unsigned long long)result.rays.truncatedTrees, rayTreeBudget,
                 Limits::hint("ray-tree").c_str());
  if (!o.quiet)
    std::fprintf(stderr,
                 "kousen: %s: %dx%d, %.4g spp, %d threads in %.3f s: %.3f M rays, %.2f Mrays/s\n",
                 output.c_str(), job.width, job.height, meanSpp, job.threads, seconds,
                 double(result.rays.total()) * 1e-6,
                 seconds > 0 ? double(result.rays.total()) / seconds * 1e-6 : 0.0);
}

#if KOUSEN_HAVE_MPI
// Every rank must render the same scene: rank 0 compares each file's hash with its own and
// names the first rank and file that differ.
void checkRanksAgree(const MpiWorld& world, const std::string& files) {
  const std::vector<std::string> all = world.gather(files);
  auto lines = [](const std::string& text) {
    std::vector<std::string> out;
    for (size_t at = 0, end; at < text.size(); at = end + 1)
      out.push_back(text.substr(at, (end = text.find('\n', at)) - at));
    return out;
  };
  const std::vector<std::string> mine = lines(files);
  for (size_t r = 1; r < all.size(); ++r) {
    const std::vector<std::string> theirs = lines(all[r]);
    for (size_t i = 0; i < std::max(mine.size(), theirs.size()); ++i) {
      if (i < mine.size() && i < theirs.size() && mine[i] == theirs[i]) continue;
      if (i >= theirs.size())
        throw InputError(
            fmt::format("rank {} renders another scene than rank 0: it does not read rank 0's {}",
                        r, mine[i].substr(17)));
      throw InputError(fmt::format(
          "rank {} renders another scene than rank 0: its {} {}", r, theirs[i].substr(17),
          i < mine.size() ? "differs from rank 0's" : "is read there and not on rank 0"));
    }
  }
}
#endif

}  // namespace

int runRender(const RenderOptions& options, const MpiWorld* world) {
  RenderOptions o = options;
#if KOUSEN_HAVE_MPI
  const bool worker = world && world->rank() > 0;
  // Ranks sharing a node share its cores.
  if (world && o.threads == 0) o.threads = std::max(1, workerCount(0) / world->localSize());
  const std::string who =
      world && world->size() > 1 ? fmt::format("rank {} ({}): ", world->rank(), world->host()) : "";
#else
  const bool worker = false;  // without MPI there is no other rank (and `world` is null)
  const std::string who;
#endif
  return withExitStatus(who, [&] {
    std::optional<Aov> aov;
    if (!o.aov.empty()) aov = valueNamed<Aov>(o.aov);  // CLI11 already checked the name
    std::vector<Layer> layers;
    for (const std::string& name : o.layers) layers.push_back(*valueNamed<Layer>(name));
    const std::optional<TileSet> part = partOf(o);
    // By default beside the working folder, named after the scene (and the part).
    const std::string stem = std::filesystem::path(o.scene).stem().string();
    const std::filesystem::path output = !o.output.empty() ? o.output
                                         : part
                                             ? fmt::format("{}-part-{}.kpart", stem, part->part + 1)
                                             : stem + ".png";
    if (!worker) checkOutput(o, output, part);  // fail before a long render, not after
    const Limits limits = renderLimits(o);
    Scene scene = loadForRender(o, limits, /*warn=*/!worker);
    const RenderSettings& s = scene.settings;

    InterruptGuard interrupts;
    RenderJob job = jobFor(scene);
    job.threads = workerCount(o.threads);
    job.timeLimit = o.time;
    job.cancel = &interrupts.requested();
    job.tiles = part.value_or(TileSet{});
    applyWindow(o, s.width, s.height, job.tiles);
    job.noiseThreshold = o.noiseThreshold;
    job.minSpp = o.noiseThreshold > 0 ? std::min(o.minSpp.value_or(16), s.spp) : 0;
    job.layers = filmLayersFor(layers) | (o.noiseThreshold > 0 ? kStatistics : 0u) |
                 (o.denoise ? kStatistics | kFeatures : 0u);
    const TileSet& w = job.tiles;
    const bool windowed = !o.pixels.empty();
    const Camera camera = scene.camera.make(s.width, s.height);
    const std::unique_ptr<Integrator> integrator = integratorFor(scene, aov);
    checkMemory(o, scene, limits.memoryBytes, job.layers);

    const std::string checkpointPath = o.checkpoint.empty() ? o.resume : o.checkpoint;
    // Reading every input again costs time only renders that checkpoint, make parts or spread
    // over ranks spend.
    std::string files;
    const uint64_t scenePrint = checkpointPath.empty() && !part && !world
                                    ? 0
                                    : fingerprint(scene, aov, job, o.overrides, &files);
#if KOUSEN_HAVE_MPI
    if (world) {
      // And the options: every rank must render the same tiles of the same image.
      const TileSet& t = job.tiles;
      uint64_t options = scenePrint;
      for (int v : {t.part, t.parts, t.x0, t.y0, t.x1, t.y1})
        options = hashCombine(options, uint64_t(v));
      files += fmt::format(
          "{:016x} set of options (size, samples, seed, depth, AOV, layers, noise threshold, -D, "
          "--part, --pixels)\n",
          options);
      checkRanksAgree(*world, files);
      if (worker) {
        serveTiles(camera, *integrator, job, [&] { return interrupts.signal(); });
        return interrupts.signal() ? 128 + interrupts.signal() : 0;
      }
    }
#endif
    // A part's checkpoint resumes only that part.
    const uint64_t print =
        part ? hashCombine(hashCombine(scenePrint, uint64_t(part->part)), uint64_t(part->parts))
             : scenePrint;
    Film film = o.resume.empty() ? Film(s.width, s.height, job.layers)
                                 : readCheckpoint(o.resume, print, s.width, s.height, job.layers);
    double denoiseSeconds = 0;
    // Previews are written as they are; the final image denoised when asked.
    auto write = [&](const Film& f, bool final) {
      Image image = f.resolve();
      const int x1 = std::min(w.x1, s.width), y1 = std::min(w.y1, s.height);
      if (final && o.denoise) {  // the window alone: the pixels outside it are not rendered
        const auto start = std::chrono::steady_clock::now();
        const Image clean =
            denoise(denoiseInput(f, {w.x0, w.y0, x1, y1}, job.threads), {.threads = job.threads});
        for (int y = w.y0; y < y1; ++y)
          for (int x = w.x0; x < x1; ++x) image.at(x, y) = clean.at(x - w.x0, y - w.y0);
        denoiseSeconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      }
      if (!layers.empty())
        writeLayeredExr(layeredImage(image, f, layers, w.x0, w.y0, x1, y1), output);
      else
        writeRenderedImage(windowed ? image.cropped(w.x0, w.y0, x1, y1) : std::move(image), output,
                           aov);
    };
    int interruptedRank = -1, rankSignal = 0;  // another rank's signal that stopped the render
    auto writeResult = [&] {
      if (part)
        writePart(output,
                  {s.width, s.height, s.spp, scenePrint, aov ? int(*aov) + 1 : 0, *part, job.layers,
                   job.noiseThreshold, job.minSpp, layerBits(layers),
                   // A part stopped by a signal, here or on another rank, is not one to merge.
                   !interrupts.signal() && !rankSignal},
                  film);
      else
        write(film, true);
    };
    Autosave autosave(o, checkpointPath, print, [&](const Film& f) { write(f, false); });
    job.afterPass = [&](const Film& f) { autosave.afterPass(f); };

    RenderProgress progress;
#if KOUSEN_HAVE_MPI
    bool ranksLost = false;  // tiles at other ranks never came back
#endif
    nlohmann::json distributed;  // what dealing tiles to ranks cost (--stats)
    const auto start = std::chrono::steady_clock::now();
    RenderResult result;
    {
      ProgressReporter reporter(
          progress, job.tiles.pixels(job.width, job.height) * uint64_t(job.spp), !o.quiet, o.time);
#if KOUSEN_HAVE_MPI
      if (world) {
        std::atomic<bool> stop{false};
        job.cancel = &stop;
        TileDealer dealer(*world, camera, *integrator, job, film, &progress, stop,
                          interrupts.requested());
        result.rays =
            renderPasses(job, film, &progress, [&](uint32_t end) { return dealer.pass(end); });
        job.cancel = &interrupts.requested();
        interruptedRank = dealer.interruptedRank();
        rankSignal = dealer.interruptSignal();
        ranksLost = !dealer.finish();
        const TileDealer::Overhead& cost = dealer.overhead();
        distributed = {{"ranks", world->size()},
                       {"tiles_dealt", cost.tiles},
                       {"messages", cost.messages},
                       {"rank0_messaging_s", cost.rank0Seconds},
                       {"other_ranks_messaging_s", cost.othersSeconds},
                       {"rank0_idle_s", cost.rank0IdleSeconds},
                       {"other_ranks_idle_s", cost.othersIdleSeconds}};
      } else
#endif
        result.rays = render(camera, *integrator, job, film, &progress);
    }
    result.image = film.resolve();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!checkpointPath.empty()) writeCheckpoint(checkpointPath, film, print);

    const uint64_t pixels = job.tiles.pixels(s.width, s.height);
    const double meanSpp = pixels ? double(film.totalSamples()) / double(pixels) : 0;
    writeResult();
    if (!o.statsFile.empty()) {
      nlohmann::json stats = statsJson(result, job, seconds, meanSpp);
      stats["samples_per_pixel"] = samplesJson(film, job);
      if (job.noiseThreshold > 0)
        stats["adaptive"] = {{"noise_threshold", job.noiseThreshold}, {"min_spp", job.minSpp}};
      if (o.denoise) stats["denoise_s"] = denoiseSeconds;
      if (!distributed.is_null()) stats["distributed"] = distributed;
      writeTextAtomically(o.statsFile, stats.dump(2) + "\n");
    }
    report(o, result, job, output, seconds, meanSpp, s.rayTreeBudget);
    if (o.denoise && !o.quiet && !part)
      std::fprintf(stderr, "kousen: denoised in %.3f s\n", denoiseSeconds);
    const int signal = interrupts.signal() ? interrupts.signal() : rankSignal;
    if (signal) {
      if (!interrupts.signal())
        std::fprintf(stderr, "kousen: rank %d was interrupted (signal %d): the render stops\n",
                     interruptedRank, rankSignal);
      const double done = double(film.totalSamples()) / (double(pixels) * job.spp);
      std::fprintf(
          stderr,
          "kousen: interrupted at %.1f%% of the samples: %s holds every finished sample%s\n",
          100 * done, output.c_str(),
          checkpointPath.empty()
              ? ""
              : fmt::format("; resume with --resume {}", checkpointPath).c_str());
    }
#if KOUSEN_HAVE_MPI
    if (ranksLost) {
      std::fprintf(stderr,
                   "kousen: some ranks did not return their tiles after the stop (a rank died?); "
                   "the image%s holds every tile that came back\n",
                   checkpointPath.empty() ? "" : " and the checkpoint");
      world->abort(signal ? 128 + signal : 1);
    }
#endif
    return signal ? 128 + signal : 0;
  });
}

}  // namespace kousen
