#pragma once

#include <optional>
#include <string>
#include <vector>

namespace kousen {

struct RenderOptions {
  std::string scene;
  std::string format = "auto";  // auto (by extension), kousen, pbrt, mitsuba
  std::string output;           // empty: <scene name>.png in the current folder
  std::optional<int> spp, width, height, maxDepth;
  std::optional<uint64_t> seed;
  int threads = 0;
  std::string aov;  // empty: colour
  std::string statsFile;
  std::string checkpoint, resume;
  double checkpointEvery = 60;         // seconds
  uint64_t maxMemory = 0;              // bytes; 0: half of the physical memory
  std::vector<std::string> limits;     // "name=value" for Limits::set
  std::vector<std::string> overrides;  // "path=value": scene values set by -D
  double time = 0;          // seconds; > 0: render passes until the time is used (--time)
  double previewEvery = 0;  // seconds; > 0: rewrite the output with the image so far
  bool quiet = false;
  std::string part;    // "I/N": render the I-th of N parts into a .kpart (kousen merge)
  std::string pixels;  // "X0,Y0,X1,Y1": render and write only this window (rows from the top)
  std::vector<std::string> layers;  // Layer names: written beside the image into one EXR
  float noiseThreshold = 0;         // > 0: adaptive sampling, --spp the cap
  std::optional<int> minSpp;        // adaptive sampling's first pass (16; at most the spp)
  bool denoise = false;
};

class MpiWorld;

// Loads, renders and writes; returns the exit status (0, 1, or 2 for bad input). Under MPI
// (`world`) every rank runs it: rank 0 deals the tiles out and writes, the others render them.
int runRender(const RenderOptions& options, const MpiWorld* world = nullptr);

}  // namespace kousen
