#pragma once
// What a render needs before it starts, each decided once: the limits the options and the scene
// must obey, the scene with the command line's settings over its own, the integrator, and
// whether the images and the geometry fit in memory (the integrator: render/scene_render.h).

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>

#include "kousen/render/aov.h"
#include "kousen/render/integrator.h"
#include "kousen/render/renderer.h"
#include "kousen/render/scene_render.h"
#include "kousen/scene/limits.h"
#include "kousen/scene/scene.h"
#include "render_command.h"

namespace kousen {

// --part I/N (1 ≤ I ≤ N) as the tiles to render, or none for the whole image.
std::optional<TileSet> partOf(const RenderOptions& o);

// --pixels X0,Y0,X1,Y1 into `tiles` (its window), checked against the image's size.
void applyWindow(const RenderOptions& o, int width, int height, TileSet& tiles);

// The output's format is known, and fits: a .kpart for a part, an image otherwise; options a
// part cannot honour (--time, --preview-every, --denoise) are refused, and so are --layers
// outside an EXR and an AOV render with layers, denoising or adaptive sampling.
void checkOutput(const RenderOptions& o, const std::filesystem::path& output,
                 const std::optional<TileSet>& part);

// The defaults with the user's --limit and --max-memory (half the physical memory by default);
// a command-line setting past one is refused here, before anything is read.
Limits renderLimits(const RenderOptions& o);

// The scene (its BVHs built with the render's workers), its warnings printed, with --spp,
// --width, --height, --max-depth and --seed over the scene's values. A scene value the command
// line replaces is not held against a limit. Without `warn` the warnings are not printed (the
// other ranks of an MPI render: rank 0 prints them).
Scene loadForRender(const RenderOptions& o, const Limits& limits, bool warn = true);

// Refuses (InputError) a render whose film (with `layers`, FilmLayers), images and geometry would
// pass the memory limit.
void checkMemory(const RenderOptions& o, const Scene& scene, uint64_t budget, unsigned layers);

}  // namespace kousen
