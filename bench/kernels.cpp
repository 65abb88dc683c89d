// Per-ray cost of the intersection kernels: `build/bench/kousen_bench_kernels`.

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "kousen/geometry/sphere.h"
#include "kousen/geometry/triangle.h"

namespace kousen {
namespace {

std::vector<Ray> randomRays(size_t n) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<Ray> rays(n);
  for (Ray& r : rays) r = {{u(rng), u(rng), 5}, normalize(Vec3{u(rng) * 0.3f, u(rng) * 0.3f, -1})};
  return rays;
}

void BM_Sphere(benchmark::State& state) {
  const Sphere sphere({0, 0, 0}, 1);
  const auto rays = randomRays(4096);
  for (auto _ : state)
    for (const Ray& r : rays) benchmark::DoNotOptimize(sphere.intersect(r));
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(rays.size()));
}
BENCHMARK(BM_Sphere);

void BM_MollerTrumbore(benchmark::State& state) {
  const Vec3 p0{-1, -1, 0}, p1{1, -1, 0}, p2{0, 1, 0};
  const auto rays = randomRays(4096);
  for (auto _ : state)
    for (const Ray& r : rays) benchmark::DoNotOptimize(intersectTriangle(r, p0, p1, p2));
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(rays.size()));
}
BENCHMARK(BM_MollerTrumbore);

}  // namespace
}  // namespace kousen
