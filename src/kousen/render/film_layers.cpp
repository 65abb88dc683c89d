#include "kousen/render/film_layers.h"

#include <functional>
#include <string>

namespace kousen {

unsigned filmLayersFor(std::span<const Layer> layers) {
  unsigned needs = 0;
  for (Layer l : layers)
    needs |= l == Layer::kAlbedo || l == Layer::kNormal || l == Layer::kDepth ? kFeatures
             : l == Layer::kVariance                                          ? kStatistics
                                                                              : 0u;
  return needs;
}

unsigned layerBits(std::span<const Layer> layers) {
  unsigned bits = 0;
  for (Layer l : layers) bits |= 1u << unsigned(l);
  return bits;
}

std::vector<Layer> layersOf(unsigned bits) {
  std::vector<Layer> layers;
  for (const auto& [name, layer] : Names<Layer>::kAll)
    if (bits & (1u << unsigned(layer))) layers.push_back(layer);
  return layers;
}

LayeredImage layeredImage(const Image& beauty, const Film& film, std::span<const Layer> layers,
                          int x0, int y0, int x1, int y1) {
  LayeredImage out{x1 - x0, y1 - y0, {}};
  // One channel: value(pixel index in the film) over the window.
  auto channel = [&](std::string name, const std::function<float(size_t)>& value) {
    std::vector<float> values;
    values.reserve(size_t(out.width) * size_t(out.height));
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) values.push_back(value(size_t(y) * size_t(film.width) + x));
    out.channels.emplace_back(std::move(name), std::move(values));
  };
  auto rgb = [&](const std::string& prefix, const char* names, auto&& value) {
    for (int c = 0; c < 3; ++c)
      channel(prefix + names[c], [&, c](size_t i) { return value(i)[c]; });
  };
  rgb("", "RGB", [&](size_t i) { return beauty.pixels[i]; });
  for (Layer l : layers) switch (l) {
      case Layer::kAlbedo:
        rgb("albedo.", "RGB", [&](size_t i) { return film.features(i).albedo; });
        break;
      case Layer::kNormal:
        rgb("normal.", "XYZ", [&](size_t i) {
          const Vec3 n = film.features(i).normal;
          return Rgb{n.x, n.y, n.z};
        });
        break;
      case Layer::kDepth:
        channel("depth.Z", [&](size_t i) { return film.features(i).depth; });
        break;
      case Layer::kVariance:
        rgb("variance.", "RGB", [&](size_t i) { return film.varianceOfMean(i); });
        break;
      case Layer::kSamples:
        channel("samples", [&](size_t i) { return float(film.samples[i]); });
        break;
    }
  return out;
}

}  // namespace kousen
