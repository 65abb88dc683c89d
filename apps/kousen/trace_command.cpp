#include "trace_command.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>

#include "exit_status.h"
#include "kousen/rays/ray_batch.h"
#include "kousen/scene/mesh_file.h"
#include "kousen/util/parallel.h"

namespace kousen {

namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int runTrace(const TraceOptions& o) {
  return withExitStatus([&] {
    const MeshFile file = readMeshFile(o.mesh);
    const std::vector<RayRecord> rays = readRays(o.rays);
    const int threads = workerCount(o.threads);
    // The build uses the same workers as the trace: the two are compared with Embree's at the
    // same thread count. The first build also pays for starting the workers and for the
    // smaller allocations' first use, so it is reported on its own as well as in the median.
    std::optional<MeshShape> built;
    std::vector<double> buildTimes;
    for (int rep = 0; rep < std::max(1, o.buildReps); ++rep) {
      built.reset();
      const auto start = std::chrono::steady_clock::now();
      withWorkers(threads, [&] { built.emplace(file.mesh); });
      buildTimes.push_back(secondsSince(start));
    }
    const MeshShape& mesh = *built;
    const double firstBuild = buildTimes.front();
    std::sort(buildTimes.begin(), buildTimes.end());
    std::vector<double> times;
    std::vector<HitRecord> hits;
    // All repetitions in one set of workers, as Embree's harness does: an arena made for each
    // batch would bring its workers in afresh every time, and that was timed with the batch.
    withWorkers(threads, [&] {
      for (int rep = 0; rep < o.reps; ++rep) {
        const auto start = std::chrono::steady_clock::now();
        traceBatch(mesh, rays, o.occluded, 0, hits);
        times.push_back(secondsSince(start));
      }
    });
    std::sort(times.begin(), times.end());
    const double median = times[times.size() / 2];
    if (!o.hits.empty()) writeHits(o.hits, hits);
    const size_t hitCount = size_t(std::count_if(
        hits.begin(), hits.end(), [](const HitRecord& h) { return h.prim != kMissPrim; }));
    const nlohmann::json line = {
        {"build_ms", buildTimes[buildTimes.size() / 2] * 1e3},
        {"build_first_ms", firstBuild * 1e3},
        {"build_reps", o.buildReps},
        {"rays", rays.size()},
        {"reps", o.reps},
        {"median_s", median},
        {"mrays_per_s", median > 0 ? double(rays.size()) / median * 1e-6 : 0.0},
        {"hits", hitCount},
        {"bvh_bytes", mesh.memoryBytes()},
        {"sah_cost", mesh.sahCost()},
        {"triangles", file.mesh->triangleCount()},
        {"threads", threads},
        {"occluded", o.occluded}};
    std::printf("%s\n", line.dump().c_str());
    return 0;
  });
}

int runRays(const RaysOptions& o) {
  return withExitStatus([&] {
    const BatchKind kind = *valueNamed<BatchKind>(o.kind);  // CLI11 checked the name
    const MeshShape mesh(readMeshFile(o.mesh).mesh);
    const std::vector<RayRecord> rays = makeBatch(mesh, kind, o.count, o.seed);
    writeRays(o.output, rays);
    std::fprintf(stderr, "kousen: wrote %zu %s rays to %s\n", rays.size(), o.kind.c_str(),
                 o.output.c_str());
    return 0;
  });
}

}  // namespace kousen
