// Light sampling of spherical emitters by the cone they subtend: every sample a point of the
// sphere's near side, its density that of the cone (1 / its solid angle) and the one pdf()
// reports for the same point, and the irradiance it estimates the analytic one.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "kousen/accel/linear.h"
#include "kousen/geometry/sphere.h"
#include "kousen/light/emitters.h"
#include "kousen/sampling/sampler.h"

namespace kousen {
namespace {

TEST(Emitters, SpheresAreSampledByTheConeTheySubtend) {
  Material glow;
  glow.diffuse = Rgb{0.0f};
  glow.emission = Rgb{3.0f};
  const Sphere sphere({1, 2, -3}, 0.7f);
  const LinearAggregate aggregate({{&sphere, &glow}});
  const Emitters emitters(aggregate);
  const Primitive* prim = aggregate.primitives()[0];
  std::mt19937 rng(4);
  std::normal_distribution<float> g;
  std::uniform_real_distribution<float> distance(0.72f, 40);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 from = sphere.center() + normalize(Vec3{g(rng), g(rng), g(rng)}) * distance(rng);
    const float d = length(from - sphere.center());
    const float solidAngle = 2 * std::numbers::pi_v<float> * (1 - std::sqrt(1 - 0.49f / (d * d)));
    Sampler s(uint64_t(i), 0);
    const auto ls = emitters.sample(from, s.get2D(), 0.5f);
    ASSERT_TRUE(ls) << "receiver " << i;
    EXPECT_NEAR(length(ls->p - sphere.center()), 0.7f, 2e-5f * d) << "receiver " << i;
    EXPECT_GT(dot(ls->p - sphere.center(), from - ls->p), 0) << "the near side";
    EXPECT_NEAR(length(ls->p - from), std::sqrt(ls->dist2), 1e-5f * d);
    EXPECT_NEAR(ls->pdf, 1 / solidAngle, 2e-3f / solidAngle) << "receiver " << i;
    SurfaceInteraction at;
    at.p = ls->p, at.ng = normalize(ls->p - sphere.center());
    EXPECT_FLOAT_EQ(emitters.pdf(prim, 0, from, at), ls->pdf) << "receiver " << i;
  }
}

// Irradiance at a point under a sphere of radiance L whose centre is d straight above it:
// π·L·(r/d)². Cone sampling gives every sample the same L·cos θ/pdf but for cos θ, so a
// thousand stratified samples are within a fraction of a percent.
TEST(Emitters, ConeSamplesEstimateTheIrradianceUnderASphere) {
  Material glow;
  glow.diffuse = Rgb{0.0f};
  glow.emission = Rgb{2.0f};
  for (const float d : {1.2f, 3.0f, 50.0f}) {
    const Sphere sphere({0, d, 0}, 1);
    const LinearAggregate aggregate({{&sphere, &glow}});
    const Emitters emitters(aggregate);
    double sum = 0;
    const int n = 1024;
    for (int i = 0; i < n; ++i) {
      Sampler s(7, uint32_t(i));
      const auto ls = emitters.sample({0, 0, 0}, s.get2D(), 0.5f);
      ASSERT_TRUE(ls);
      sum += ls->radiance.r * ls->wi.y / ls->pdf;
    }
    const double expected = std::numbers::pi * 2 / (d * d);
    EXPECT_NEAR(sum / n, expected, 3e-3 * expected) << "d = " << d;
  }
}

}  // namespace
}  // namespace kousen
