#include "kousen/light/spherical_triangle.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace kousen {

namespace {

// Double precision throughout: the angles of thin spherical triangles come from small
// differences of nearly parallel vectors.
struct D3 {
  double x, y, z;
};
D3 d3(const Vec3& v) { return {v.x, v.y, v.z}; }
double dot(const D3& a, const D3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
D3 operator*(const D3& a, double s) { return {a.x * s, a.y * s, a.z * s}; }
D3 operator+(const D3& a, const D3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
D3 operator-(const D3& a, const D3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
D3 cross(const D3& a, const D3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
std::optional<D3> normalized(const D3& a) {
  const double len = std::sqrt(dot(a, a));
  if (!(len > 0) || !std::isfinite(len)) return std::nullopt;
  return a * (1 / len);
}
// The unit tangent at `from` of the great arc towards `to`.
std::optional<D3> tangent(const D3& from, const D3& to) {
  return normalized(to - from * dot(from, to));
}
std::optional<double> cornerAngle(const D3& at, const D3& p, const D3& q) {
  const auto tp = tangent(at, p), tq = tangent(at, q);
  if (!tp || !tq) return std::nullopt;
  return std::acos(std::clamp(dot(*tp, *tq), -1.0, 1.0));
}

}  // namespace

double sphericalTriangleArea(const Vec3& a, const Vec3& b, const Vec3& c) {
  const D3 A = d3(a), B = d3(b), C = d3(c);
  const double triple = std::abs(dot(A, cross(B, C)));
  return 2 * std::atan2(triple, 1 + dot(A, B) + dot(B, C) + dot(C, A));
}

std::optional<Vec3> sampleSphericalTriangle(const Vec3& a, const Vec3& b, const Vec3& c,
                                            double area, const Vec2& u) {
  const D3 A = d3(a), B = d3(b), C = d3(c);
  const auto alpha = cornerAngle(A, B, C);
  if (!alpha || !(area > 0)) return std::nullopt;
  // The sub-triangle A B C' with C' on the arc AC and area u₀·area: Arvo's closed form for
  // cos of the arc AC' (from the spherical law of cosines with the sub-area's angle sum).
  const double subArea = double(u.x) * area;
  const double s = std::sin(subArea - *alpha), t = std::cos(subArea - *alpha);
  const double cosAlpha = std::cos(*alpha), sinAlpha = std::sin(*alpha);
  const double p = t - cosAlpha, q = s + sinAlpha * dot(A, B);
  const double den = (q * s + p * t) * sinAlpha;
  if (!(std::abs(den) > 0)) return std::nullopt;
  const double cosArc = std::clamp(((q * t - p * s) * cosAlpha - q) / den, -1.0, 1.0);
  const auto towardsC = tangent(A, C);
  if (!towardsC) return std::nullopt;
  const D3 c2 = A * cosArc + *towardsC * std::sqrt(std::max(0.0, 1 - cosArc * cosArc));
  // Along the arc from B to C', uniformly in the sub-triangles' area: cos θ linear in u₁.
  const double z = 1 - double(u.y) * (1 - dot(c2, B));
  const auto towardsC2 = tangent(B, c2);
  if (!towardsC2) return std::nullopt;
  const D3 w = B * z + *towardsC2 * std::sqrt(std::max(0.0, 1 - z * z));
  return Vec3{float(w.x), float(w.y), float(w.z)};
}

}  // namespace kousen
