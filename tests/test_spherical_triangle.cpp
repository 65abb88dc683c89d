// Solid-angle sampling of triangles: every direction hits the triangle, and directions are
// uniform in solid angle — counted in the 16 sub-triangles of a midpoint subdivision, whose
// exact solid angles give the expected counts (a χ² test with exact expectations).

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "kousen/light/spherical_triangle.h"

namespace kousen {
namespace {

Vec3 unit(const Vec3& v) { return normalize(v); }

double solidAngle(const Vec3& from, const std::array<Vec3, 3>& t) {
  return sphericalTriangleArea(unit(t[0] - from), unit(t[1] - from), unit(t[2] - from));
}

// Barycentric coordinates (b1, b2) of where the ray from `o` along `w` meets the triangle's
// plane, or nothing when it misses the triangle.
std::optional<std::pair<double, double>> hitBarycentrics(const Vec3& o, const Vec3& w,
                                                         const std::array<Vec3, 3>& t) {
  const Vec3 e1 = t[1] - t[0], e2 = t[2] - t[0], s = o - t[0];
  const Vec3 p = cross(w, e2), q = cross(s, e1);
  const double det = dot(e1, p);
  const double b1 = dot(s, p) / det, b2 = dot(w, q) / det;
  const double eps = 1e-4;
  if (b1 < -eps || b2 < -eps || b1 + b2 > 1 + eps) return std::nullopt;
  return std::pair{std::clamp(b1, 0.0, 1.0), std::clamp(b2, 0.0, 1.0)};
}

// χ² of N samples over the n² sub-triangles of the grid subdivision of `t` seen from `from`.
double chiSquare(const Vec3& from, const std::array<Vec3, 3>& t, int n, int samples, int* misses) {
  const double omega = solidAngle(from, t);
  // Sub-triangle (i, j, upper): corners in barycentric grid units.
  auto point = [&](double i, double j) {
    return t[0] + (t[1] - t[0]) * float(i / n) + (t[2] - t[0]) * float(j / n);
  };
  std::vector<std::array<Vec3, 3>> cells;
  std::vector<std::array<int, 3>> keys;
  for (int i = 0; i < n; ++i)
    for (int j = 0; i + j < n; ++j) {
      cells.push_back({point(i, j), point(i + 1, j), point(i, j + 1)});
      keys.push_back({i, j, 0});
      if (i + j + 1 < n) {
        cells.push_back({point(i + 1, j), point(i + 1, j + 1), point(i, j + 1)});
        keys.push_back({i, j, 1});
      }
    }
  std::vector<double> observed(cells.size(), 0), expected(cells.size(), 0);
  for (size_t k = 0; k < cells.size(); ++k)
    expected[k] = solidAngle(from, cells[k]) / omega * samples;
  const Vec3 a = unit(t[0] - from), b = unit(t[1] - from), c = unit(t[2] - from);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0, 1);
  *misses = 0;
  for (int s = 0; s < samples; ++s) {
    const float u0 = u(rng), u1 = u(rng);
    const auto w = sampleSphericalTriangle(a, b, c, omega, {u0, u1});
    const auto bc = w ? hitBarycentrics(from, *w, t) : std::nullopt;
    if (!bc) {
      ++*misses;
      continue;
    }
    const double gi = bc->first * n, gj = bc->second * n;
    const int i = std::min(n - 1, int(gi)), j = std::min(n - 1 - i, int(gj));
    const bool upper = (gi - i) + (gj - j) > 1 && i + j + 1 < n;
    for (size_t k = 0; k < keys.size(); ++k)
      if (keys[k][0] == i && keys[k][1] == j && keys[k][2] == int(upper)) ++observed[k];
  }
  double x2 = 0;
  for (size_t k = 0; k < cells.size(); ++k)
    x2 += (observed[k] - expected[k]) * (observed[k] - expected[k]) / expected[k];
  return x2;
}

TEST(SphericalTriangle, AreaMatchesTheOctant) {
  // One octant of the sphere: 4π/8.
  EXPECT_NEAR(sphericalTriangleArea({1, 0, 0}, {0, 1, 0}, {0, 0, 1}), std::numbers::pi / 2, 1e-9);
  // A tiny far triangle: area / d².
  const double far =
      sphericalTriangleArea(unit({0, 0, 1000}), unit({1, 0, 1000}), unit({0, 1, 1000}));
  EXPECT_NEAR(far, 0.5 / 1e6, 1e-9);
}

TEST(SphericalTriangle, SamplesAreUniformInSolidAngle) {
  // 16 sub-triangles: 15 degrees of freedom, χ² > 43 has probability below 1e-4.
  const std::array<Vec3, 3> quadHalf = {Vec3{-1, 2, -1}, Vec3{1, 2, -1}, Vec3{1, 2, 1}};
  for (const Vec3& from :
       {Vec3{0, 0, 0}, Vec3{0.9f, 1.9f, 0.5f}, Vec3{5, 0.1f, 3}, Vec3{0.3f, 1.99f, -0.5f}}) {
    int misses = 0;
    const double x2 = chiSquare(from, quadHalf, 4, 200000, &misses);
    EXPECT_LT(x2, 43) << "from " << from.x << ", " << from.y << ", " << from.z;
    EXPECT_LE(misses, 2);  // directions at an edge within rounding of the hit test
  }
  // A thin sliver.
  const std::array<Vec3, 3> sliver = {Vec3{0, 0, 1}, Vec3{3, 0, 1}, Vec3{3, 0.01f, 1}};
  int misses = 0;
  EXPECT_LT(chiSquare({0.1f, 0, 0}, sliver, 4, 200000, &misses), 43);
  EXPECT_LE(misses, 2);
}

}  // namespace
}  // namespace kousen
