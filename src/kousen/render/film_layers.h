#pragma once
// The layers a multi-layer EXR carries beside the beauty image (--layers), named as compositors
// and denoisers expect them, all from the one render's film.

#include <span>
#include <vector>

#include "kousen/image/image.h"
#include "kousen/image/image_io.h"
#include "kousen/render/film.h"
#include "kousen/util/names.h"

namespace kousen {

// albedo: albedo.R, .G, .B; normal: normal.X, .Y, .Z; depth: depth.Z (the means over the
// pixel's camera rays, as the AOVs); variance: variance.R, .G, .B (of the pixel's mean);
// samples: the pixel's sample count. `kousen denoise` needs albedo, normal, depth and variance.
enum class Layer { kAlbedo, kNormal, kDepth, kVariance, kSamples };
template <>
struct Names<Layer> {
  static constexpr std::string_view kWhat = "layer";
  static constexpr std::array<std::pair<std::string_view, Layer>, 5> kAll{
      {{"albedo", Layer::kAlbedo},
       {"normal", Layer::kNormal},
       {"depth", Layer::kDepth},
       {"variance", Layer::kVariance},
       {"samples", Layer::kSamples}}};
};

// What a film must gather (FilmLayers) for these layers.
unsigned filmLayersFor(std::span<const Layer> layers);

// The layers as a bit set (bit k for Layer k: a part file keeps them), and back, in Layer order.
unsigned layerBits(std::span<const Layer> layers);
std::vector<Layer> layersOf(unsigned bits);

// `beauty` as R, G, B and the layers of `film` (which gathered filmLayersFor(layers)), over the
// window [x0, x1) × [y0, y1) of both.
LayeredImage layeredImage(const Image& beauty, const Film& film, std::span<const Layer> layers,
                          int x0, int y0, int x1, int y1);

}  // namespace kousen
