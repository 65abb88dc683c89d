#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "kousen/geometry/sphere.h"

namespace kousen {
namespace {

// The lecture's formula, in double: the reference the float implementation must match.
std::optional<double> lectureRoot(const Vec3& E, const Vec3& D, const Vec3& Pc, double r) {
  const double ex = double(E.x) - Pc.x, ey = double(E.y) - Pc.y, ez = double(E.z) - Pc.z;
  const double A = double(D.x) * D.x + double(D.y) * D.y + double(D.z) * D.z;
  const double B = D.x * ex + D.y * ey + D.z * ez;
  const double C = ex * ex + ey * ey + ez * ez - r * r;
  const double disc = B * B - A * C;
  if (disc < 0) return std::nullopt;
  const double t0 = (-B - std::sqrt(disc)) / A, t1 = (-B + std::sqrt(disc)) / A;
  if (t0 > 0) return t0;
  if (t1 > 0) return t1;
  return std::nullopt;
}

TEST(Sphere, HitFromOutsideAtTheNearRoot) {
  Sphere s({0, 0, -5}, 1);
  auto h = s.intersect({{0, 0, 0}, {0, 0, -1}});
  ASSERT_TRUE(h);
  EXPECT_FLOAT_EQ(h->t, 4.0f);
  const auto si = s.surface({{0, 0, 0}, {0, 0, -1}}, *h, true);
  EXPECT_NEAR(si.p.z, -4.0f, 1e-6);
  EXPECT_NEAR(si.ng.z, 1.0f, 1e-6);  // N = P − Pc points back at the eye
}

TEST(Sphere, NonUnitDirectionMeasuresTInItsLength) {
  Sphere s({0, 0, -5}, 1);
  auto h = s.intersect({{0, 0, 0}, {0, 0, -2}});
  ASSERT_TRUE(h);
  EXPECT_FLOAT_EQ(h->t, 2.0f);
}

TEST(Sphere, FromInsideTakesTheFarRoot) {
  Sphere s({1, 2, 3}, 2);
  auto h = s.intersect({{1, 2, 3}, {1, 0, 0}});
  ASSERT_TRUE(h);
  EXPECT_FLOAT_EQ(h->t, 2.0f);
}

TEST(Sphere, TangentRayTouchesOnce) {
  Sphere s({0, 1, -5}, 1);
  auto h = s.intersect({{0, 0, 0}, {0, 0, -1}});
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->t, 5.0f, 1e-3);
}

TEST(Sphere, BehindAndBesideAreMisses) {
  Sphere s({0, 0, 5}, 1);
  EXPECT_FALSE(s.intersect({{0, 0, 0}, {0, 0, -1}}));  // behind the eye
  Sphere t({0, 2.01f, -5}, 1);
  EXPECT_FALSE(t.intersect({{0, 0, 0}, {0, 0, -1}}));  // just past the silhouette
}

TEST(Sphere, RespectsTMax) {
  Sphere s({0, 0, -5}, 1);
  EXPECT_FALSE(s.intersect({{0, 0, 0}, {0, 0, -1}, 3.9f}));
  EXPECT_TRUE(s.intersect({{0, 0, 0}, {0, 0, -1}, 4.1f}));
}

TEST(Sphere, AgreesWithTheLectureFormulaOnRandomRays) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-3, 3);
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 c{u(rng), u(rng), u(rng)};
    const float r = 0.2f + std::abs(u(rng));
    const Vec3 o{u(rng), u(rng), u(rng)}, d{u(rng), u(rng), u(rng)};
    const auto ref = lectureRoot(o, d, c, r);
    const auto got = Sphere(c, r).intersect({o, d});
    // Near-tangent rays may legitimately go either way in float.
    const Vec3 f = o - c;
    const double lineDist = length(f - d * (dot(f, d) / dot(d, d)));
    if (std::abs(lineDist - r) < 1e-4 * r) continue;
    ASSERT_EQ(bool(ref), bool(got)) << "ray " << i;
    if (ref) {
      ++hits;
      EXPECT_NEAR(got->t, *ref, 1e-4 * std::max(1.0, *ref)) << "ray " << i;
    }
  }
  EXPECT_GT(hits, 3000);
}

}  // namespace
}  // namespace kousen
