#include "kousen/render/part_file.h"

#include <fmt/format.h>

#include <cstring>
#include <fstream>

#include "kousen/util/atomic_file.h"
#include "kousen/util/error.h"

namespace kousen {

namespace {

// The last character is the version of the layout and of the sample sequence (as in
// checkpoints: parts of one render must come from the same sampler).
// (3: the film's layers, 2026-12-22.)
constexpr char kMagic[8] = {'K', 'O', 'U', 'S', 'E', 'N', 'P', '3'};

struct Header {
  char magic[8];
  uint32_t width, height, spp;
  int32_t aov, part, parts;
  uint64_t fingerprint;
  uint32_t layers, minSpp;
  float noiseThreshold;
  uint32_t outputLayers, complete, reserved;
};

// Calls f(pixel index) for the part's pixels, tile by tile in row-major tile order.
template <class F>
void forEachPixel(const PartHeader& h, F&& f) {
  const int tilesX = TileSet::tilesX(h.width), tilesY = TileSet::tilesY(h.height);
  for (int t = 0; t < tilesX * tilesY; ++t) {
    if (!h.tiles.has(t)) continue;
    const int x0 = (t % tilesX) * TileSet::kTile, y0 = (t / tilesX) * TileSet::kTile;
    for (int y = y0; y < std::min(y0 + TileSet::kTile, h.height); ++y)
      for (int x = x0; x < std::min(x0 + TileSet::kTile, h.width); ++x)
        f(size_t(y) * size_t(h.width) + size_t(x));
  }
}

}  // namespace

void writePart(const std::filesystem::path& path, const PartHeader& header, const Film& film) {
  replaceAtomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    Header h{{},
             uint32_t(header.width),
             uint32_t(header.height),
             uint32_t(header.spp),
             header.aov,
             header.tiles.part,
             header.tiles.parts,
             header.fingerprint,
             header.layers,
             uint32_t(header.minSpp),
             header.noiseThreshold,
             header.outputLayers,
             header.complete ? 1u : 0u,
             0};
    std::memcpy(h.magic, kMagic, 8);
    out.write(reinterpret_cast<const char*>(&h), sizeof h);
    forEachPixel(header, [&](size_t i) {
      out.write(reinterpret_cast<const char*>(&film.sum[i]), sizeof(Rgb));
      out.write(reinterpret_cast<const char*>(&film.samples[i]), sizeof(uint32_t));
      out.write(reinterpret_cast<const char*>(film.extraOf(i)),
                std::streamsize(sizeof(float) * size_t(film.extraStride())));
    });
    out.flush();
    if (!out) throw std::runtime_error(fmt::format("{}: cannot write the part", path.string()));
  });
}

PartHeader readPart(const std::filesystem::path& path, Film* film) {
  checkReadableFile(path, "part");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const uint64_t size = uint64_t(in.tellg());
  in.seekg(0);
  Header h{};
  in.read(reinterpret_cast<char*>(&h), sizeof h);
  if (!in || std::memcmp(h.magic, kMagic, 7) != 0)
    throw InputError(fmt::format("{}: not a Kousen part (kousen render --part)", path.string()));
  if (h.magic[7] != kMagic[7])
    throw InputError(
        fmt::format("{}: this part was made by another version of Kousen", path.string()));
  constexpr uint32_t kMaxSide = 1 << 20;
  if (h.width == 0 || h.height == 0 || h.width > kMaxSide || h.height > kMaxSide || h.parts < 1 ||
      h.part < 0 || h.part >= h.parts || h.spp == 0 || h.layers > (kStatistics | kFeatures) ||
      !(h.noiseThreshold >= 0 && h.noiseThreshold <= 1) ||
      (h.noiseThreshold > 0 && (h.minSpp == 0 || !(h.layers & kStatistics))) || h.complete > 1 ||
      h.outputLayers >= 1u << 16)
    throw InputError(fmt::format("{}: damaged part (header)", path.string()));
  PartHeader header{int(h.width),   int(h.height),
                    int(h.spp),     h.fingerprint,
                    h.aov,          TileSet{h.part, h.parts},
                    h.layers,       h.noiseThreshold,
                    int(h.minSpp),  h.outputLayers,
                    h.complete == 1};
  const uint64_t pixels = header.tiles.pixels(header.width, header.height);
  const uint64_t perPixel =
      sizeof(Rgb) + sizeof(uint32_t) + sizeof(float) * uint64_t(Film::extraStride(h.layers));
  if (size != sizeof h + pixels * perPixel)
    throw InputError(fmt::format("{}: damaged part ({} bytes, expected {})", path.string(), size,
                                 sizeof h + pixels * perPixel));
  if (!film) return header;
  if (film->width != header.width || film->height != header.height || film->layers != header.layers)
    throw std::logic_error("readPart: the film is not the part's size or layers");
  bool unfinished = false;
  forEachPixel(header, [&](size_t i) {
    in.read(reinterpret_cast<char*>(&film->sum[i]), sizeof(Rgb));
    in.read(reinterpret_cast<char*>(&film->samples[i]), sizeof(uint32_t));
    in.read(reinterpret_cast<char*>(film->extraOf(i)),
            std::streamsize(sizeof(float) * size_t(film->extraStride())));
    // An adaptive render's pixels may stop anywhere from its minimum on.
    unfinished |= h.noiseThreshold > 0
                      ? film->samples[i] < std::min(h.minSpp, h.spp) || film->samples[i] > h.spp
                      : film->samples[i] != h.spp;
  });
  if (!in) throw InputError(fmt::format("{}: damaged part", path.string()));
  if (unfinished || !header.complete)
    throw InputError(fmt::format(
        "{}: part {} of {} is unfinished (interrupted?): render it again, or resume its "
        "checkpoint",
        path.string(), h.part + 1, h.parts));
  return header;
}

}  // namespace kousen
