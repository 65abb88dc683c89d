// The reference tracer for bench/embree_compare.sh: the same mesh file (read by Kousen's own
// readers, so both see the same triangles in the same order) and the same .rays batch, traced
// by Intel Embree 3 (rtcIntersect1 / rtcOccluded1, default build quality), answering in the
// same .hits format and printing the same JSON line as `kousen trace`. Embree is a benchmark
// reference only; nothing in Kousen's renderer uses it. With EMBREE_VERBOSE set, Embree prints
// its configuration and its BVH's statistics (SAH cost, node and leaf counts) to stdout.
// --kousen traces the batch with Kousen too, alternating with Embree (below), and prints a
// second line for it; --robust builds Embree's scene in its watertight mode; --isa NAME picks
// Embree's kernels (isa=avx2 is faster here than its AVX-512 default).

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "kousen/rays/ray_batch.h"
#include "kousen/scene/mesh_file.h"

using namespace kousen;

namespace {

std::atomic<int64_t> liveBytes{0}, peakBytes{0};

bool trackMemory(void*, ssize_t bytes, bool) {
  const int64_t now = liveBytes += bytes;
  int64_t peak = peakBytes;
  while (now > peak && !peakBytes.compare_exchange_weak(peak, now)) {
  }
  return true;
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The JSON line of one tracer, with the keys of `kousen trace`'s.
nlohmann::json summary(std::vector<double> buildTimes, std::vector<double> times,
                       const std::vector<HitRecord>& hits, int threads, bool occluded) {
  const double firstBuild = buildTimes.front();
  std::sort(buildTimes.begin(), buildTimes.end());
  std::sort(times.begin(), times.end());
  const double median = times[times.size() / 2];
  return {{"build_ms", buildTimes[buildTimes.size() / 2] * 1e3},
          {"build_first_ms", firstBuild * 1e3},
          {"build_reps", buildTimes.size()},
          {"rays", hits.size()},
          {"reps", times.size()},
          {"median_s", median},
          {"mrays_per_s", double(hits.size()) / median * 1e-6},
          {"hits", std::count_if(hits.begin(), hits.end(),
                                 [](const HitRecord& h) { return h.prim != kMissPrim; })},
          {"threads", threads},
          {"occluded", occluded}};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(
        stderr,
        "usage: embree_trace MESH RAYS [-o HITS] [--threads N] [--reps R] "
        "[--build-reps B] [--occluded] [--robust] [--isa NAME] [--kousen [--kousen-hits HITS]]\n");
    return 2;
  }
  std::string hitsPath, kousenHitsPath;
  int threads = 0, reps = 1, buildReps = 1;
  bool occluded = false, robust = false, withKousen = false;
  std::string isa;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-o" && i + 1 < argc)
      hitsPath = argv[++i];
    else if (a == "--kousen-hits" && i + 1 < argc)
      kousenHitsPath = argv[++i];
    else if (a == "--threads" && i + 1 < argc)
      threads = std::atoi(argv[++i]);
    else if (a == "--reps" && i + 1 < argc)
      reps = std::max(1, std::atoi(argv[++i]));
    else if (a == "--build-reps" && i + 1 < argc)
      buildReps = std::max(1, std::atoi(argv[++i]));
    else if (a == "--occluded")
      occluded = true;
    else if (a == "--robust")  // Embree's watertight mode, for what Kousen's guarantees cost
      robust = true;
    else if (a == "--isa" && i + 1 < argc)
      isa = argv[++i];
    else if (a == "--kousen")
      withKousen = true;
    else
      return std::fprintf(stderr, "unknown option %s\n", a.c_str()), 2;
  }
  const MeshFile file = readMeshFile(argv[1]);
  const TriangleMesh& mesh = *file.mesh;
  const std::vector<RayRecord> rays = readRays(argv[2]);
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  threads = arena.max_concurrency();

  const std::string config = "threads=" + std::to_string(threads) +
                             (isa.empty() ? "" : ",isa=" + isa) +
                             (getenv("EMBREE_VERBOSE") ? ",verbose=2" : "");
  RTCDevice device = rtcNewDevice(config.c_str());
  rtcSetDeviceMemoryMonitorFunction(device, trackMemory, nullptr);
  RTCScene scene = nullptr;
  int64_t bvhBytes = 0;
  const auto buildEmbree = [&] {
    if (scene) rtcReleaseScene(scene);
    const int64_t before = liveBytes;
    scene = rtcNewScene(device);
    if (robust) rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                          RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                          mesh.positions.size()));
    for (size_t i = 0; i < mesh.positions.size(); ++i)
      std::memcpy(v + 3 * i, &mesh.positions[i], 12);
    auto* idx = static_cast<uint32_t*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(uint32_t), mesh.triangleCount()));
    std::memcpy(idx, mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t));
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    arena.execute([&] { rtcCommitScene(scene); });
    // The vertex and index copies are the mesh, not the BVH: count what the build added.
    bvhBytes = liveBytes - before - int64_t(mesh.positions.size() * 12 + mesh.indices.size() * 4);
  };
  std::vector<HitRecord> hits(rays.size());
  const auto traceEmbree = [&] {
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size(), 1024),
                        [&](const tbb::blocked_range<size_t>& r) {
                          RTCIntersectContext ctx;
                          rtcInitIntersectContext(&ctx);
                          for (size_t i = r.begin(); i != r.end(); ++i) {
                            const RayRecord& q = rays[i];
                            RTCRayHit rh;
                            rh.ray = {q.ox, q.oy, q.oz,   q.tmin,      q.dx, q.dy,
                                      q.dz, 0,    q.tmax, 0xFFFFFFFFu, 0,    0};
                            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                            HitRecord& h = hits[i];
                            h = {INFINITY, kMissPrim, 0, 0};
                            if (occluded) {
                              rtcOccluded1(scene, &ctx, &rh.ray);
                              if (rh.ray.tfar == -INFINITY) h = {0, kOccludedPrim, 0, 0};
                            } else {
                              rtcIntersect1(scene, &ctx, &rh);
                              if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID)
                                h = {rh.ray.tfar, rh.hit.primID, rh.hit.u, rh.hit.v};
                            }
                          }
                        });
    });
  };
  // With --kousen, Kousen's tracer runs in this process too, as `kousen trace` runs it (the same
  // calls) and in the same workers as Embree (one task arena), each build and each repetition
  // alternating with Embree's, the first of each pair swapped every time. On these shared
  // machines timings drift by 10-20 % within minutes, so two processes run one after the other
  // can be far apart; two tracers alternating every few milliseconds see the same machine.
  std::optional<MeshShape> kousen;
  std::vector<HitRecord> kousenHits;
  const auto buildKousen = [&] {
    kousen.reset();
    arena.execute([&] { kousen.emplace(file.mesh); });
  };
  const auto traceKousen = [&] {
    arena.execute([&] { traceBatch(*kousen, rays, occluded, 0, kousenHits); });
  };
  // Each of `steps` run `count` times, alternating; returns each one's times.
  const auto alternate = [](int count, const std::vector<std::function<void()>>& steps) {
    std::vector<std::vector<double>> times(steps.size());
    for (int rep = 0; rep < count; ++rep)
      for (size_t k = 0; k < steps.size(); ++k) {
        const size_t s = (rep & 1) ? steps.size() - 1 - k : k;
        const auto start = std::chrono::steady_clock::now();
        steps[s]();
        times[s].push_back(secondsSince(start));
      }
    return times;
  };
  std::vector<std::function<void()>> builds{buildEmbree}, traces{traceEmbree};
  if (withKousen) builds.push_back(buildKousen), traces.push_back(traceKousen);
  // Built buildReps times like Kousen's (median and first reported); the last one is traced.
  const auto buildTimes = alternate(buildReps, builds);
  const auto times = alternate(reps, traces);
  if (!hitsPath.empty()) writeHits(hitsPath, hits);
  nlohmann::json line = summary(buildTimes[0], times[0], hits, threads, occluded);
  line["tracer"] = robust ? "embree-robust" : "embree";
  line["bvh_bytes"] = bvhBytes;
  line["peak_bytes"] = int64_t(peakBytes);
  line["triangles"] = mesh.triangleCount();
  std::printf("%s\n", line.dump().c_str());
  if (withKousen) {
    if (!kousenHitsPath.empty()) writeHits(kousenHitsPath, kousenHits);
    line = summary(buildTimes[1], times[1], kousenHits, threads, occluded);
    line["tracer"] = "kousen";
    line["bvh_bytes"] = kousen->memoryBytes();
    line["sah_cost"] = kousen->sahCost();
    line["triangles"] = mesh.triangleCount();
    std::printf("%s\n", line.dump().c_str());
  }
  rtcReleaseScene(scene);
  rtcReleaseDevice(device);
  return 0;
}
