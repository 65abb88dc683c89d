// The kousen command line: `kousen render SCENE ...`.

#include <CLI/CLI.hpp>
#include <cstdio>

#include "compare_command.h"
#include "convert_command.h"
#include "denoise_command.h"
#include "kousen/rays/ray_batch.h"
#if KOUSEN_HAVE_MPI
#include "kousen/distributed/mpi_world.h"
#endif
#include "kousen/render/aov.h"
#include "kousen/render/film_layers.h"
#include "kousen/scene/scene_loader.h"
#include "merge_command.h"
#include "render_command.h"
#include "trace_command.h"

namespace {

// The words an option takes: the enum's name table.
template <class E>
std::vector<std::string> choices() {
  const auto names = kousen::namesOf<E>();
  return {names.begin(), names.end()};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Kousen: a CPU ray tracer. See docs/scene-format.md for the scene format."};
  app.set_version_flag("--version", std::string("kousen ") + KOUSEN_VERSION);
  app.require_subcommand(1);

  kousen::RenderOptions o;
  CLI::App* render = app.add_subcommand("render", "Render a JSON scene to an image");
  render->add_option("scene", o.scene, "Scene file (Kousen JSON, pbrt-v4 .pbrt, Mitsuba 3 .xml)")
      ->required();
  render
      ->add_option("--format", o.format, "Scene format: auto (by extension), kousen, pbrt, mitsuba")
      ->check(CLI::IsMember(choices<kousen::SceneFormat>()));
  render->add_option("-o,--output", o.output,
                     "Output image: .png (8-bit sRGB), .exr or .pfm (linear float); "
                     "default <scene name>.png");
  // Upper bounds are the limits (--limit), checked once the scene is known.
  render->add_option("--spp", o.spp, "Samples per pixel")->check(CLI::PositiveNumber);
  render->add_option("--width", o.width, "Image width in pixels")->check(CLI::PositiveNumber);
  render->add_option("--height", o.height, "Image height in pixels")->check(CLI::PositiveNumber);
  render->add_option("--threads", o.threads, "Worker threads (0: all cores)")
      ->check(CLI::Range(0, 4096));
  render->add_option("--seed", o.seed, "Seed of the sample pattern");
  render->add_option("--max-depth", o.maxDepth, "Maximum depth of the ray tree")
      ->check(CLI::NonNegativeNumber);
  render->add_option("--aov", o.aov, "Write an AOV instead of colour")
      ->check(CLI::IsMember(choices<kousen::Aov>()));
  render->add_option("--stats", o.statsFile, "Write render statistics as JSON to this file");
  render->add_option("--checkpoint", o.checkpoint,
                     "Save the samples so far to this file now and then, and when interrupted");
  render->add_option("--checkpoint-every", o.checkpointEvery, "Seconds between checkpoints")
      ->check(CLI::Range(0.0, 1e9));
  render->add_option("--resume", o.resume,
                     "Continue the render saved in this checkpoint (same scene and options)");
  render
      ->add_option_function<std::string>(
          "--max-memory",
          [&o](const std::string& v) {
            // A number of bytes with an optional binary suffix: 512M, 4G.
            size_t used = 0;
            double n = 0;
            try {
              n = std::stod(v, &used);
            } catch (const std::exception&) {
              throw CLI::ValidationError("--max-memory", "expected bytes, e.g. 512M or 4G");
            }
            const std::string suffix = v.substr(used);
            const double scale = suffix.empty()  ? 1
                                 : suffix == "K" ? 1024.0
                                 : suffix == "M" ? 1024.0 * 1024
                                 : suffix == "G" ? 1024.0 * 1024 * 1024
                                 : suffix == "T" ? 1024.0 * 1024 * 1024 * 1024
                                                 : -1;
            if (!(n > 0) || scale < 0)
              throw CLI::ValidationError("--max-memory", "expected bytes, e.g. 512M or 4G");
            o.maxMemory = uint64_t(n * scale);
          },
          "Refuse renders estimated to need more memory (default: half the physical memory)")
      ->type_name("BYTES");
  render
      ->add_option("--limit", o.limits,
                   "Raise (or lower) a limit: resolution=32768, spp=1048576, depth=1000, "
                   "ray-tree=16384 are the defaults; repeatable")
      ->type_name("NAME=N")
      ->allow_extra_args(false);  // one value per --limit: the scene after it stays the scene
  render
      ->add_option("-D,--set", o.overrides,
                   "Set a scene value by its JSON path, the value read as JSON: -D camera.fov=30, "
                   "-D objects[2].material.roughness=0.1; or a Mitsuba scene's $parameter: "
                   "-D spp=64; repeatable")
      ->type_name("PATH=VALUE")
      ->allow_extra_args(false);
  render
      ->add_option("--time", o.time,
                   "Render passes until this many seconds are used (up to --spp, or the spp "
                   "limit without it)")
      ->check(CLI::Range(0.0, 1e9));
  render
      ->add_option("--preview-every", o.previewEvery,
                   "Rewrite the output with the image so far every this many seconds")
      ->check(CLI::Range(0.0, 1e9));
  render->add_flag("-q,--quiet", o.quiet, "No progress and no summary line");
  render->add_option("--pixels", o.pixels,
                     "Render and write only the window X0,Y0,X1,Y1 (columns and rows from the top "
                     "left, X1 and Y1 excluded), as pbrt's pixel bounds");
  render
      ->add_option("--layers", o.layers,
                   "Write these layers beside the image into the output EXR, from the same render: "
                   "albedo, normal, depth, variance, samples (comma-separated)")
      ->delimiter(',')
      ->check(CLI::IsMember(choices<kousen::Layer>()))
      ->allow_extra_args(false);
  render
      ->add_option("--noise-threshold", o.noiseThreshold,
                   "Adaptive sampling: a pixel stops once the relative error of its mean is below "
                   "this (e.g. 0.01); --spp is the cap")
      ->check(CLI::Range(0.0f, 1.0f));
  render
      ->add_option("--min-spp", o.minSpp,
                   "Adaptive sampling: the samples every pixel takes first, and between its tests "
                   "(default 16)")
      ->check(CLI::Range(2, 1 << 20));
  render->add_flag("--denoise", o.denoise,
                   "Denoise the image (feature-guided first-order regression, docs/denoising.md)");
  render->add_option("--part", o.part,
                     "Render the I-th of N disjoint sets of tiles (I/N, 1 <= I <= N) into a .kpart "
                     "file for kousen merge");

  kousen::TraceOptions t;
  CLI::App* trace = app.add_subcommand(
      "trace", "Trace a ray batch against a mesh (../shared/formats/rays.md) and time it");
  trace->add_option("mesh", t.mesh, "Mesh file (.obj, .ply, .gltf, .glb) or a folder of them")
      ->required();
  trace->add_option("rays", t.rays, "Ray batch (.rays)")->required();
  trace->add_option("-o,--output", t.hits, "Write the answers (.hits)");
  trace->add_option("--threads", t.threads, "Worker threads (0: all cores)")
      ->check(CLI::Range(0, 4096));
  trace->add_option("--reps", t.reps, "Trace the batch this many times; the median is reported")
      ->check(CLI::Range(1, 1000));
  trace
      ->add_option("--build-reps", t.buildReps,
                   "Build the BVH this many times; the median is reported (and the first)")
      ->check(CLI::Range(1, 1000));
  trace->add_flag("--occluded", t.occluded, "Any-hit (shadow) queries instead of closest hits");

  kousen::RaysOptions r;
  CLI::App* rays = app.add_subcommand("rays", "Make a ray batch for a mesh");
  rays->add_option("mesh", r.mesh, "Mesh file (.obj, .ply, .gltf, .glb) or a folder of them")
      ->required();
  rays->add_option("--kind", r.kind, "Which rays")
      ->required()
      ->check(CLI::IsMember(choices<kousen::BatchKind>()));
  rays->add_option("-n,--count", r.count, "How many")
      ->check(CLI::Range(uint64_t(1), uint64_t(1) << 28));
  rays->add_option("--seed", r.seed, "Seed");
  rays->add_option("-o,--output", r.output, "Output batch (.rays)")->required();

  kousen::ConvertOptions v;
  CLI::App* convert = app.add_subcommand(
      "convert",
      "Write a pbrt-v4 or Mitsuba 3 scene as the equivalent Kousen JSON (docs/import.md)");
  convert->add_option("scene", v.scene, "Scene file (.pbrt, .xml)")->required();
  convert->add_option("output", v.output, "Kousen scene to write (.json)")->required();
  convert->add_option("--format", v.format, "Scene format: auto (by extension), pbrt, mitsuba")
      ->check(CLI::IsMember(choices<kousen::SceneFormat>()));

  kousen::CompareOptions c;
  CLI::App* compare =
      app.add_subcommand("compare", "Compare an image with a reference (RMSE, largest difference)");
  compare->add_option("image", c.image, "Image (.png, .exr, .pfm)")->required();
  compare->add_option("reference", c.reference, "Reference image of the same size")->required();

  kousen::MergeOptions m;
  CLI::App* merge = app.add_subcommand(
      "merge", "Make the image of a render's parts (kousen render --part I/N), checked to fit");
  merge->add_option("parts", m.parts, "Every part of the render (.kpart)")->required();
  merge->add_option("-o,--output", m.output, "Output image: .png, .exr or .pfm")->required();

  kousen::DenoiseCommandOptions d;
  CLI::App* denoise = app.add_subcommand(
      "denoise", "Denoise a multi-layer EXR (kousen render --layers albedo,normal,depth,variance)");
  denoise->add_option("image", d.input, "Multi-layer EXR")->required();
  denoise
      ->add_option("-o,--output", d.output,
                   "Output image: .exr (with the input's layers), .png "
                   "or .pfm")
      ->required();
  denoise->add_option("--threads", d.threads, "Worker threads (0: all cores)")
      ->check(CLI::Range(0, 4096));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int status = app.exit(e);
    return status == 0 ? 0 : 2;
  }
  if (trace->parsed()) return kousen::runTrace(t);
  if (rays->parsed()) return kousen::runRays(r);
  if (compare->parsed()) return kousen::runCompare(c);
  if (merge->parsed()) return kousen::runMerge(m);
  if (denoise->parsed()) return kousen::runDenoise(d);
  if (convert->parsed()) return kousen::runConvert(v);
#if KOUSEN_HAVE_MPI
  // Under mpirun (or srun) every rank runs the render: MPI_Init only then.
  if (const auto world = kousen::MpiWorld::ifLaunched(argc, argv)) {
    const int status = kousen::runRender(o, world.get());
    // An error on one rank leaves the others waiting for it: end them all.
    if ((status == 1 || status == 2) && world->size() > 1) world->abort(status);
    return status;
  }
#endif
  return kousen::runRender(o);
}
