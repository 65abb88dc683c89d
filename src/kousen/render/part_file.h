#pragma once
// One part of a render split into disjoint tile sets (kousen render --part I/N): the film's sums
// and counts for the part's pixels, with what the parts of one render must share — the image
// size and samples, the scene's fingerprint, the AOV, the number of parts — so that
// `kousen merge` can check that parts belong together and cover every pixel once.

#include <cstdint>
#include <filesystem>
#include <vector>

#include "kousen/render/film.h"
#include "kousen/render/renderer.h"

namespace kousen {

struct PartHeader {
  int width = 0, height = 0, spp = 0;
  uint64_t fingerprint = 0;  // of the scene's files and the options (not of the part)
  int aov = 0;               // 0: colour; else the AOV's value + 1
  TileSet tiles;
  unsigned layers = 0;  // the film's (FilmLayers)
  float noiseThreshold = 0;
  int minSpp = 0;
  unsigned outputLayers = 0;  // the layers to write (bit k: render/film_layers.h's Layer k)
  bool complete = true;       // false: interrupted; merge refuses it
};

// Writes the part's pixels of `film`, atomically (an interrupted part too, marked incomplete).
void writePart(const std::filesystem::path& path, const PartHeader& header, const Film& film);

// Reads a part's header, checking the file's size against it, and with `film` (of the header's
// size) its pixels into the film; throws InputError for a file that is not a part, is damaged,
// or unfinished.
PartHeader readPart(const std::filesystem::path& path, Film* film = nullptr);

}  // namespace kousen
