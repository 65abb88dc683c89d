// The analytic cylinder, disk and box: hits where the equations put them, normals outward under
// any transform (mirrors included), coverage of their projected areas, no self-hits from spawned
// rays, pbrt's texture coordinates, and area samples on the surface with the right area (and the
// irradiance a disk light gives, against its closed form).

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "kousen/accel/linear.h"
#include "kousen/geometry/box.h"
#include "kousen/geometry/cylinder.h"
#include "kousen/geometry/disk.h"
#include "kousen/geometry/spawn.h"
#include "kousen/light/emitters.h"
#include "kousen/sampling/sampler.h"

namespace kousen {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

TEST(Cylinder, HitsWhereTheQuadraticSays) {
  const Placed<Cylinder> c({1, -1, 2}, Transform());
  // From outside along -x: the wall at x = 1, at t = 4 for an origin at x = 5.
  auto hit = c.intersect({{5, 0, 0}, {-1, 0, 0}});
  ASSERT_TRUE(hit);
  EXPECT_FLOAT_EQ(hit->t, 4);
  SurfaceInteraction si = c.surface({{5, 0, 0}, {-1, 0, 0}}, *hit, true);
  EXPECT_EQ(si.ng, (Vec3{1, 0, 0}));
  EXPECT_FLOAT_EQ(si.uv.x, 0);         // φ = 0
  EXPECT_FLOAT_EQ(si.uv.y, 1.0f / 3);  // z = 0 of [-1, 2]
  // From inside, the far wall, normal still away from the axis.
  hit = c.intersect({{0, 0, 0}, {0, 2, 0}});
  ASSERT_TRUE(hit);
  EXPECT_FLOAT_EQ(hit->t, 0.5f);
  EXPECT_EQ(c.surface({{0, 0, 0}, {0, 2, 0}}, *hit, false).ng, (Vec3{0, 1, 0}));
  // Open ends: along the axis, and past zMax, nothing.
  EXPECT_FALSE(c.intersect({{0, 0, -5}, {0, 0, 1}}));
  EXPECT_FALSE(c.intersect({{5, 0, 2.5f}, {-1, 0, 0}}));
  // The near wall is below zMin, the far wall within: the far one.
  hit = c.intersect({{3, 0, -3.5f}, {-1, 0, 1}});
  ASSERT_TRUE(hit);
  EXPECT_FLOAT_EQ(hit->t, 4);  // x = -1, z = 0.5
}

TEST(Cylinder, PhiMaxCutsTheWall) {
  const Placed<Cylinder> half({1, 0, 1, kPi}, Transform());  // y ≥ 0 only
  EXPECT_TRUE(half.intersect({{0, 5, 0.5f}, {0, -1, 0}}));
  const auto hit = half.intersect({{0, -5, 0.5f}, {0, 1, 0}});  // misses y = -1, hits y = +1
  ASSERT_TRUE(hit);
  EXPECT_FLOAT_EQ(hit->t, 6);
  const SurfaceInteraction si = half.surface({{0, -5, 0.5f}, {0, 1, 0}}, *hit, true);
  EXPECT_NEAR(si.uv.x, 0.5f, 1e-6f);  // φ = π/2 of π
}

TEST(Disk, HitsInsideTheAnnulusAndSector) {
  const Placed<Disk> d({0.5f, 2, 1, 1.5f * kPi}, Transform());
  auto hit = d.intersect({{1.5f, 0, 3}, {0, 0, -1}});
  ASSERT_TRUE(hit);
  EXPECT_FLOAT_EQ(hit->t, 2.5f);
  const SurfaceInteraction si = d.surface({{1.5f, 0, 3}, {0, 0, -1}}, *hit, true);
  EXPECT_EQ(si.ng, (Vec3{0, 0, 1}));
  EXPECT_FLOAT_EQ(si.p.z, 0.5f);
  EXPECT_FLOAT_EQ(si.uv.y, 0.5f);  // halfway from the rim (2) to the hole (1)
  EXPECT_FALSE(d.intersect({{0.5f, 0, 3}, {0, 0, -1}}));  // in the hole
  EXPECT_FALSE(d.intersect({{2.5f, 0, 3}, {0, 0, -1}}));  // past the rim
  EXPECT_FALSE(d.intersect({{1, -1, 3}, {0, 0, -1}}));    // φ = 7π/4, past 3π/2
  EXPECT_FALSE(d.intersect({{1.5f, 0, 3}, {1, 0, 0}}));   // parallel
}

TEST(Box, HitsFacesFromOutsideAndInside) {
  const Placed<Box> b({{{-1, -2, -3}, {1, 2, 3}}}, Transform());
  auto hit = b.intersect({{0, 0, 10}, {0, 0, -1}});
  ASSERT_TRUE(hit);
  EXPECT_FLOAT_EQ(hit->t, 7);
  EXPECT_EQ(hit->index, 5u);  // +z face
  SurfaceInteraction si = b.surface({{0, 0, 10}, {0, 0, -1}}, *hit, true);
  EXPECT_EQ(si.ng, (Vec3{0, 0, 1}));
  EXPECT_FLOAT_EQ(si.uv.x, 0.5f);
  EXPECT_FLOAT_EQ(si.uv.y, 0.5f);
  hit = b.intersect({{0, 0, 0}, {-1, 0, 0}});  // from inside: the -x face
  ASSERT_TRUE(hit);
  EXPECT_FLOAT_EQ(hit->t, 1);
  EXPECT_EQ(b.surface({{0, 0, 0}, {-1, 0, 0}}, *hit, false).ng, (Vec3{-1, 0, 0}));
  EXPECT_FALSE(b.intersect({{5, 5, 5}, {1, 0, 0}}));
}

// Rays towards a shape from random directions: every hit point on the transformed surface,
// every normal pointing out of it, for a rotation, a non-uniform scale and a mirror.
TEST(Quadrics, TransformedSurfacesAndNormalsOutward) {
  const Transform transforms[] = {
      Transform::rotate({1, 2, 3}, 40).then(Transform::translate({1, -2, 0.5f})),
      Transform::scale({2, 0.5f, 1}).then(Transform::rotate({0, 1, 0}, 30)),
      Transform::scale({-1, 1, 1}).then(Transform::translate({0, 3, 0}))};
  std::mt19937 rng(7);
  std::normal_distribution<float> g;
  for (const Transform& toWorld : transforms) {
    const Transform toLocal = toWorld.inverse();
    const Placed<Cylinder> cyl({1, -1, 1}, toWorld);
    const Placed<Box> box({{{-1, -1, -1}, {1, 1, 1}}}, toWorld);
    const Placed<Disk> disk({0, 1, 0}, toWorld);
    const Vec3 center = toWorld.point({0, 0, 0});
    int hits = 0;
    for (int i = 0; i < 3000; ++i) {
      const Vec3 from = center + normalize(Vec3{g(rng), g(rng), g(rng)}) * 6;
      const Vec3 target = toWorld.point(Vec3{g(rng), g(rng), g(rng)} * 0.5f);
      const Ray ray{from, target - from};
      if (auto h = cyl.intersect(ray)) {
        const SurfaceInteraction si = cyl.surface(ray, *h, false);
        const Vec3 p = toLocal.point(si.p);
        EXPECT_NEAR(std::hypot(p.x, p.y), 1, 1e-5f);
        // Out: a step along the normal leaves the cylinder's inside.
        const Vec3 q = toLocal.point(si.p + si.ng * 1e-3f);
        EXPECT_GT(std::hypot(q.x, q.y), 1);
        ++hits;
      }
      if (auto h = box.intersect(ray)) {
        const SurfaceInteraction si = box.surface(ray, *h, false);
        EXPECT_LT(dot(si.ng, ray.d), 0);  // rays from outside see the outside
        const Vec3 q = toLocal.point(si.p + si.ng * 1e-3f);
        EXPECT_GT(maxComponent(abs(q)), 1);
        ++hits;
      }
      if (auto h = disk.intersect(ray)) {
        const SurfaceInteraction si = disk.surface(ray, *h, false);
        EXPECT_NEAR(toLocal.point(si.p).z, 0, 1e-5f);
        // The normal is the transformed +z side's.
        EXPECT_GT(toLocal.point(si.p + si.ng * 1e-3f).z, 0);
        ++hits;
      }
    }
    EXPECT_GT(hits, 2000);
  }
}

// Parallel rays over a square: the fraction that hits is the projected area's share.
TEST(Quadrics, CoverTheirProjectedAreas) {
  auto coverage = [](const Shape& s, float half) {
    const int n = 400;
    int hits = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const Vec3 o{(2 * (i + 0.5f) / n - 1) * half, (2 * (j + 0.5f) / n - 1) * half, 10};
        hits += bool(s.intersect({o, {0, 0, -1}}));
      }
    return float(hits) / (n * n) * 4 * half * half;
  };
  // An annulus seen face on; half of it with φmax = π.
  EXPECT_NEAR(coverage(Placed<Disk>({0, 1, 0.5f}, Transform()), 1), 0.75f * kPi, 0.01f);
  EXPECT_NEAR(coverage(Placed<Disk>({0, 1, 0.5f, kPi}, Transform()), 1), 0.375f * kPi, 0.01f);
  // A cylinder of radius 0.5, length 2, lying along x: a 2 × 1 rectangle.
  EXPECT_NEAR(coverage(Placed<Cylinder>({0.5f, -1, 1}, Transform::rotate({0, 1, 0}, 90)), 1.5f), 2,
              0.02f);
  // A unit cube turned 45° about z: its square seen corner-on covers 2·(√2/2)²·... = 2 per unit².
  EXPECT_NEAR(coverage(Placed<Box>({{{-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f}}},
                                   Transform::rotate({0, 0, 1}, 45)),
                       1),
              1, 0.01f);
}

// A ray spawned from a hit, in any direction, never finds the point it left: only the far side.
TEST(Quadrics, SpawnedRaysDoNotHitTheirOrigin) {
  const Transform toWorld = Transform::rotate({1, 1, 0}, 33)
                                .then(Transform::scale({3, 1, 0.5f}))
                                .then(Transform::translate({5000, 0, 7}));
  const Placed<Cylinder> cyl({3, -2, 2}, toWorld);
  const Placed<Box> box({{{-2, -1, -3}, {2, 1, 3}}}, toWorld);
  const Placed<Disk> disk({0.25f, 3, 0}, toWorld);
  const Shape* shapes[] = {&cyl, &box, &disk};
  std::mt19937 rng(11);
  std::normal_distribution<float> g;
  for (const Shape* s : shapes)
    for (int i = 0; i < 4000; ++i) {
      const Vec3 from = toWorld.point({0, 0, 0}) + normalize(Vec3{g(rng), g(rng), g(rng)}) * 20;
      const Ray ray{from, toWorld.point(Vec3{g(rng), g(rng), g(rng)}) - from};
      const auto h = s->intersect(ray);
      if (!h) continue;
      const SurfaceInteraction si = s->surface(ray, *h, false);
      const Vec3 w = normalize(Vec3{g(rng), g(rng), g(rng)});
      const Ray next = spawnRay(si, w);
      if (const auto again = s->intersect(next)) {
        EXPECT_GT(again->t * length(next.d), 1e-3f) << "a self-hit";
      }
    }
}

// Area samples lie on the surface, face along its normal, and carry its area — scaled by the
// transform, or 0 where the transform stretches a cylinder unevenly (it is then not sampled).
TEST(Quadrics, AreaSamplesCarryTheTransformedArea) {
  const Placed<Disk> disk({0, 2, 1}, Transform::scale({3, 3, 1}));
  EXPECT_NEAR(disk.sampleArea(0, {0.3f, 0.6f}).area, 9 * kPi * 3, 1e-3f);
  const Placed<Cylinder> cyl({1, 0, 2},
                             Transform::scale(Vec3{2}).then(Transform::rotate({1, 0, 0}, 20)));
  EXPECT_NEAR(cyl.sampleArea(0, {0.3f, 0.6f}).area, 2 * kPi * 2 * 4, 1e-3f);
  const Placed<Cylinder> squashed({1, 0, 2}, Transform::scale({1, 2, 1}));
  EXPECT_EQ(squashed.sampleArea(0, {0.3f, 0.6f}).area, 0);
  const Placed<Box> box({{{0, 0, 0}, {1, 2, 3}}}, Transform::scale({2, 1, 1}));
  float total = 0;
  for (uint32_t f = 0; f < 6; ++f) {
    const AreaSample a = box.sampleArea(f, {0.25f, 0.75f});
    total += a.area;
    const Vec3 local = Transform::scale({0.5f, 1, 1}).point(a.p);
    EXPECT_NEAR(std::min({std::abs(local.x), std::abs(local.x - 1), std::abs(local.y),
                          std::abs(local.y - 2), std::abs(local.z), std::abs(local.z - 3)}),
                0, 1e-6f);
  }
  EXPECT_NEAR(total, 2 * (2 * 2 + 2 * 3 + 2 * 3), 1e-4f);  // a 2 × 2 × 3 box
}

// On the axis of a disk light of radiance L and radius r, at distance h, facing it:
// E = π·L·r² / (h² + r²). Light sampling by area estimates it.
TEST(Quadrics, DiskLightGivesTheClosedFormIrradiance) {
  Material glow;
  glow.diffuse = Rgb{0.0f};
  glow.emission = Rgb{2.0f};
  const float r = 1.5f, h = 2;
  // Facing down (-z) at height h: a disk turned over by a mirror in z.
  const Placed<Disk> disk({0, r, 0},
                          Transform::scale({1, 1, -1}).then(Transform::translate({0, 0, h})));
  const LinearAggregate aggregate({{&disk, &glow}});
  const Emitters emitters(aggregate);
  double sum = 0;
  const int n = 1 << 14;
  for (int i = 0; i < n; ++i) {
    Sampler s(uint64_t(i), 0);
    const auto ls = emitters.sample({0, 0, 0}, s.get2D(), 0.5f);
    if (ls) sum += double(ls->radiance.r) * ls->wi.z / ls->pdf;
  }
  EXPECT_NEAR(sum / n, kPi * 2 * r * r / (h * h + r * r), 0.01);
}

}  // namespace
}  // namespace kousen
