#pragma once

#include <cstdint>
#include <string>

namespace kousen {

struct TraceOptions {
  std::string mesh, rays, hits;
  int threads = 0, reps = 1, buildReps = 1;
  bool occluded = false;
};

// `kousen trace`: builds the mesh's BVH `buildReps` times, traces the batch `reps` times, writes
// the hits of the last run, prints one JSON line. Returns the exit status.
int runTrace(const TraceOptions& options);

struct RaysOptions {
  std::string mesh, output, kind;
  uint64_t count = 1 << 20, seed = 1;
};

// `kousen rays`: writes a primary, diffuse, random or shadow batch for a mesh.
int runRays(const RaysOptions& options);

}  // namespace kousen
