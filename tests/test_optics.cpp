#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "kousen/material/optics.h"

namespace kousen {
namespace {

Vec3 randomUnit(std::mt19937& rng) {
  std::normal_distribution<float> g;
  return normalize(Vec3{g(rng), g(rng), g(rng)});
}

TEST(Refraction, ObeysSnellsLawOnRandomDirections) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> iors(1.0f, 2.5f);
  int refracted = 0;
  for (int i = 0; i < 10000; ++i) {
    Vec3 n = randomUnit(rng), d = randomUnit(rng);
    if (dot(d, n) > 0) n = -n;  // N faces the incoming ray
    const float n1 = iors(rng), n2 = iors(rng);
    const auto d2 = refract(d, n, n1 / n2);
    const float sin1 = length(cross(d, n));
    if (!d2) {
      EXPECT_GT(n1 / n2 * sin1, 1 - 1e-5f);  // only past the critical angle
      continue;
    }
    ++refracted;
    EXPECT_NEAR(length(*d2), 1, 1e-4);                         // unit, as D was
    EXPECT_NEAR(n1 * sin1, n2 * length(cross(*d2, n)), 2e-4);  // n1 sin θ1 = n2 sin θ2
    EXPECT_NEAR(dot(*d2, cross(d, n)), 0, 1e-4);               // in the plane of incidence
    EXPECT_LT(dot(*d2, n), 0);                                 // through the surface
    if (sin1 > 1e-3f) {  // and on across the normal, not mirrored about it
      EXPECT_GT(dot(*d2 - dot(*d2, n) * n, d - dot(d, n) * n), 0);
    }
  }
  EXPECT_GT(refracted, 5000);
}

TEST(Refraction, TotalInternalReflectionPastTheCriticalAngle) {
  const Vec3 n{0, 1, 0};
  const float r = 1.5f;  // glass to air
  const float critical = std::asin(1 / r);
  auto dirAt = [](float theta) { return Vec3{std::sin(theta), -std::cos(theta), 0}; };
  EXPECT_TRUE(refract(dirAt(critical - 1e-3f), n, r));
  EXPECT_FALSE(refract(dirAt(critical + 1e-3f), n, r));
}

TEST(Refraction, NormalIncidenceGoesStraightThrough) {
  const auto d2 = refract({0, -1, 0}, {0, 1, 0}, 1 / 1.5f);
  ASSERT_TRUE(d2);
  EXPECT_NEAR(d2->y, -1, 1e-6);
  EXPECT_NEAR(d2->x, 0, 1e-6);
}

TEST(Reflection, MirrorsAboutTheNormal) {
  const Vec3 r = reflect(normalize(Vec3{1, -1, 0}), {0, 1, 0});
  EXPECT_NEAR(r.x, std::sqrt(0.5f), 1e-6);
  EXPECT_NEAR(r.y, std::sqrt(0.5f), 1e-6);
}

// The conductor Fresnel term: at normal incidence ((η−1)² + k²)/((η+1)² + k²), 1 at grazing,
// a dielectric's ((n−1)/(n+1))² when k = 0, and never outside [0, 1] (no metal adds light).
TEST(Optics, ConductorFresnelLimits) {
  for (const auto& [eta, k] : {std::pair{0.2f, 3.9f}, std::pair{1.5f, 0.0f}, std::pair{0.47f, 2.4f},
                               std::pair{2.9f, 3.1f}}) {
    const float normal = ((eta - 1) * (eta - 1) + k * k) / ((eta + 1) * (eta + 1) + k * k);
    EXPECT_NEAR(fresnelConductor(1, eta, k), normal, 1e-5f) << eta << " " << k;
    EXPECT_NEAR(fresnelConductor(0, eta, k), 1, 1e-5f);
    for (int i = 0; i <= 100; ++i) {
      const float f = fresnelConductor(i / 100.0f, eta, k);
      EXPECT_GE(f, 0);
      EXPECT_LE(f, 1);
    }
  }
}

}  // namespace
}  // namespace kousen
