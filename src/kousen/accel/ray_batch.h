#pragma once
// The ray batch and hit record files of ../shared/formats/rays.md, for handing the very same
// rays to Kousen and to another tracer and comparing the answers ray by ray.

#include <cstdint>
#include <filesystem>
#include <vector>

#include "kousen/geometry/mesh_shape.h"

namespace kousen {

struct RayRecord {
  float ox, oy, oz, tmin, dx, dy, dz, tmax;
};

struct HitRecord {
  float t;
  uint32_t prim;
  float u, v;
};

inline constexpr uint32_t kMissPrim = 0xFFFFFFFF;
inline constexpr uint32_t kOccludedPrim = 0xFFFFFFFE;

// Throw InputError naming the file on a bad magic, a count the file cannot hold, or a short
// file; std::runtime_error when writing fails. Writes are atomic.
std::vector<RayRecord> readRays(const std::filesystem::path& path);
void writeRays(const std::filesystem::path& path, const std::vector<RayRecord>& rays);
std::vector<HitRecord> readHits(const std::filesystem::path& path);
void writeHits(const std::filesystem::path& path, const std::vector<HitRecord>& hits);

// Closest hits (or occlusion answers) for every ray, in parallel. Rays with a NaN or infinite
// component, or an empty interval, miss.
std::vector<HitRecord> traceBatch(const MeshShape& mesh, const std::vector<RayRecord>& rays,
                                  bool occlusion, int threads);
// The same into `hits` (resized to the batch): repeated traces reuse one allocation, so that
// timing them measures the tracing, not page faults.
void traceBatch(const MeshShape& mesh, const std::vector<RayRecord>& rays, bool occlusion,
                int threads, std::vector<HitRecord>& hits);

// Two answers agree when both miss (or are clear), both are occluded, or both hit with t equal
// to a relative 1e-4 (rays.md).
bool hitsAgree(const HitRecord& a, const HitRecord& b);

// Batches for benchmarking a mesh, reproducible from the seed:
enum class BatchKind {
  kPrimary,  // a pinhole camera looking at the mesh's bounding box, one ray per pixel
  kDiffuse,  // cosine-distributed bounces from the primary rays' hits
  kRandom,   // origins uniform in the enlarged box, directions uniform on the sphere
  kShadow,   // from the primary rays' hits to a point light above the box (segments)
};
std::vector<RayRecord> makeBatch(const MeshShape& mesh, BatchKind kind, size_t count,
                                 uint64_t seed);

}  // namespace kousen
