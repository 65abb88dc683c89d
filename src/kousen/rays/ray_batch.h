#pragma once
// Tracing a ray batch through a mesh's tree, and making batches to benchmark a mesh with.

#include <cstdint>
#include <vector>

#include "kousen/accel/mesh_shape.h"
#include "kousen/rays/ray_file.h"
#include "kousen/util/names.h"

namespace kousen {

// Closest hits (or occlusion answers) for every ray, in parallel. Rays with a NaN or infinite
// component, or an empty interval, miss.
std::vector<HitRecord> traceBatch(const MeshShape& mesh, const std::vector<RayRecord>& rays,
                                  bool occlusion, int threads);
// The same into `hits` (resized to the batch): repeated traces reuse one allocation, so that
// timing them measures the tracing, not page faults.
void traceBatch(const MeshShape& mesh, const std::vector<RayRecord>& rays, bool occlusion,
                int threads, std::vector<HitRecord>& hits);

// Batches for benchmarking a mesh, reproducible from the seed:
enum class BatchKind {
  kPrimary,  // a pinhole camera looking at the mesh's bounding box, one ray per pixel
  kDiffuse,  // cosine-distributed bounces from the primary rays' hits
  kRandom,   // origins uniform in the enlarged box, directions uniform on the sphere
  kShadow,   // from the primary rays' hits to a point light above the box (segments)
};
template <>
struct Names<BatchKind> {
  static constexpr std::string_view kWhat = "ray batch kind";
  static constexpr std::array<std::pair<std::string_view, BatchKind>, 4> kAll{
      {{"primary", BatchKind::kPrimary},
       {"diffuse", BatchKind::kDiffuse},
       {"random", BatchKind::kRandom},
       {"shadow", BatchKind::kShadow}}};
};
std::vector<RayRecord> makeBatch(const MeshShape& mesh, BatchKind kind, size_t count,
                                 uint64_t seed);

}  // namespace kousen
